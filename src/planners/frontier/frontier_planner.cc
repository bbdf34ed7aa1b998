#include "dep/planners/frontier/frontier_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <queue>
#include <set>

#include "../param_fields.h"
#include "dep/core/config_error.h"
#include "dep/geometry/dda.h"
#include "dep/map/occupancy_map.h"
#include "dep/planners/motion_checks.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/free_space_search.h"

namespace dep {
namespace {

void visit(FrontierParams& p, const detail::ParamFields& f) {
  f.integer("min_cluster_voxels", p.min_cluster_voxels);
  f.real("view_distance_m", p.view_distance_m);
  f.real("visited_radius_m", p.visited_radius_m);
  f.real("reached_radius_m", p.reached_radius_m);
  f.flag("look_around", p.look_around);
  f.real("look_around_spacing_m", p.look_around_spacing_m);
  f.integer("max_candidates", p.max_candidates);
  detail::visitMotionAndThreat(f, p.motion, p.threat);
}

// True if every voxel the segment from `from` to `to` passes, before `to`'s own, is known free:
// a camera at `from` would have seen `to`.
bool lineOfSight(const OccupancyMap& map, const Vec3& from, const Vec3& to) {
  const VoxelIndex target = map.lattice().indexOf(to);
  bool clear = true;
  traverseSegment(map.lattice(), from, to, [&](const VoxelIndex& v) {
    if (v == target) return false;
    if (map.state(v) != VoxelState::kFree) clear = false;
    return clear;
  });
  return clear;
}

const VoxelIndex kFaces[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

}  // namespace

void FrontierParams::validate(const std::string& prefix) const {
  const std::string f = prefix + ".";
  detail::requireIntInRange(min_cluster_voxels, 1, 100000, f + "min_cluster_voxels");
  requireInRange(view_distance_m, 0.0, 10.0, f + "view_distance_m");
  requireInRange(visited_radius_m, 0.0, 10.0, f + "visited_radius_m");
  requireInRange(reached_radius_m, 0.0, 10.0, f + "reached_radius_m");
  requireInRange(look_around_spacing_m, 0.0, 100.0, f + "look_around_spacing_m");
  detail::requireIntInRange(max_candidates, 1, 1000, f + "max_candidates");
  motion.validate(f + "motion");
  threat.validate(f + "threat");
}

FrontierParams FrontierParams::fromParams(const ParamSet& params) {
  return detail::readParams<FrontierParams>(params, "frontier", visit);
}

ParamSet FrontierParams::toParams() const { return detail::writeParams(*this, visit); }

FrontierPlanner::FrontierPlanner(const FrontierParams& params) : params_(params) {
  params_.validate("frontier");
}

void FrontierPlanner::setup(const PlanningContext& context) {
  if (context.map == nullptr || context.collision == nullptr) {
    throw std::invalid_argument("FrontierPlanner::setup: the context needs a map and a checker");
  }
  context_ = context;
  // The flown motion cuts corners by up to the motion model's tolerance; it is checked with the
  // bare box (the margin-grown one plans the paths), as DEP does.
  tight_ = bareBoxChecker(context);
  ready_ = true;
}

void FrontierPlanner::clear() {
  ready_ = false;
  tight_.reset();
  clusters_.clear();
  dropped_.clear();
  goal_voxels_.clear();
  last_turn_.reset();
  last_goal_.reset();
  last_path_.clear();
}

PlannerSpecs FrontierPlanner::specs() const {
  PlannerSpecs s;
  s.handles_dynamic_obstacles = true;
  s.draws_random = false;
  return s;
}

void FrontierPlanner::plannerData(PlannerData& data) const {
  data = {};
  for (std::size_t i = 0; i < clusters_.size(); ++i) {
    data.nodes.push_back({clusters_[i].centroid_m, static_cast<double>(clusters_[i].voxels)});
    data.candidates.push_back(i);
  }
  data.last_path = last_path_;
}

PlanningResult FrontierPlanner::plan(const PlanningRequest& request,
                                     const TerminationCondition& stop) {
  PlanningResult result;
  if (!ready_) {
    result.status = PlanningStatus::kInvalidStart;
    result.message = "frontier: setup() was not called";
    return result;
  }
  const OccupancyMap& map = *context_.map;
  const CollisionChecker& checker = *context_.collision;
  const Vec3 here = request.current.position_m;

  // 1. Frontier voxels: known free with an unknown face neighbour.
  const VoxelBlockRange& range = map.range();
  const VoxelLattice& lattice = map.lattice();
  const std::int64_t n = range.count();
  if (dropped_.size() != static_cast<std::size_t>(n))
    dropped_.assign(static_cast<std::size_t>(n), 0);
  std::vector<std::uint8_t> frontier(static_cast<std::size_t>(n), 0);
  std::vector<std::int64_t> frontier_list;
  for (std::int64_t k = 0; k < n; ++k) {
    const VoxelIndex v = range.fromLinear(k);
    if (map.state(v) != VoxelState::kFree) continue;
    for (const VoxelIndex& d : kFaces) {
      const VoxelIndex w = v + d;
      if (range.contains(w) && map.state(w) == VoxelState::kUnknown) {
        frontier[static_cast<std::size_t>(k)] = 1;
        frontier_list.push_back(k);
        break;
      }
    }
  }

  // A frontier voxel at height difference dz and horizontal distance d is in the level camera's
  // view when |dz| <= d * slope (half the vertical field of view, less 5 degrees of margin).
  const double slope =
      std::tan(std::max(0.0, 0.5 * context_.sensor.vfov_deg - 5.0) * std::numbers::pi / 180.0);
  auto inView = [slope](const Vec3& from, const Vec3& to) {
    const Vec3 d = to - from;
    return std::abs(d.z()) <= slope * std::hypot(d.x(), d.y());
  };
  // The goal just reached: its look-around had in view, in free line of sight, every known voxel
  // within visited_radius_m that passes inView; those that are (or later turn) frontier cannot
  // be resolved from there and are dropped for good. Known voxels, not only the frontier ones of
  // the moment: a surface voxel whose state flickers between occupied and free would otherwise
  // make a "new" frontier at every visit (cafe seed 1 went back and forth between two goals 1.8 m
  // apart for the last 200 s).
  if (last_goal_ && (here - *last_goal_).norm() <= params_.reached_radius_m) {
    const Vec3 g = *last_goal_;
    int dropped = 0;
    const double r = params_.visited_radius_m;
    const VoxelIndex lo = lattice.indexOf(g - Vec3::Constant(r));
    const VoxelIndex hi = lattice.indexOf(g + Vec3::Constant(r));
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const VoxelIndex v(x, y, z);
          if (!range.contains(v) || map.state(v) == VoxelState::kUnknown) continue;
          const std::int64_t k = range.linear(v);
          if (dropped_[static_cast<std::size_t>(k)] != 0) continue;
          const Vec3 c = lattice.center(v);
          if ((c - g).squaredNorm() <= r * r && inView(g, c) && lineOfSight(map, g, c)) {
            dropped_[static_cast<std::size_t>(k)] = 1;
            dropped += frontier[static_cast<std::size_t>(k)] != 0 ? 1 : 0;
          }
        }
      }
    }
    // The voxels the goal was chosen for go too, line of sight or not: a look-around next to
    // them did not resolve them, and each visit must settle something, or the robot could
    // circle between a few viewpoints for ever.
    for (const std::int64_t k : goal_voxels_) {
      if (dropped_[static_cast<std::size_t>(k)] == 0) {
        dropped_[static_cast<std::size_t>(k)] = 1;
        dropped += frontier[static_cast<std::size_t>(k)] != 0 ? 1 : 0;
      }
    }
    context_.log.debug("frontier: goal reached; " + std::to_string(dropped) +
                       " frontier voxels it had in view are left unresolved and dropped");
    last_goal_.reset();
  }
  for (const std::int64_t k : frontier_list) {
    if (dropped_[static_cast<std::size_t>(k)] != 0) frontier[static_cast<std::size_t>(k)] = 0;
  }
  if (stop()) {
    result.status = PlanningStatus::kTimeout;
    return result;
  }

  // 2. 26-connected clusters, in order of their first voxel's index.
  std::vector<std::int32_t> cluster_of(static_cast<std::size_t>(n), -1);
  clusters_.clear();
  std::vector<std::int64_t> members;
  std::vector<std::int64_t> queue;
  for (std::int64_t k = 0; k < n; ++k) {
    if (frontier[static_cast<std::size_t>(k)] == 0 ||
        cluster_of[static_cast<std::size_t>(k)] >= 0) {
      continue;
    }
    const auto id = static_cast<std::int32_t>(clusters_.size());
    queue.assign(1, k);
    cluster_of[static_cast<std::size_t>(k)] = id;
    members.clear();
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::int64_t m = queue[q];
      members.push_back(m);
      const VoxelIndex v = range.fromLinear(m);
      for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const VoxelIndex w = v + VoxelIndex(dx, dy, dz);
            if (!range.contains(w)) continue;
            const std::int64_t j = range.linear(w);
            if (frontier[static_cast<std::size_t>(j)] == 0 ||
                cluster_of[static_cast<std::size_t>(j)] >= 0) {
              continue;
            }
            cluster_of[static_cast<std::size_t>(j)] = id;
            queue.push_back(j);
          }
        }
      }
    }
    Cluster c;
    c.voxels = static_cast<int>(members.size());
    for (std::int64_t m : members) c.centroid_m += lattice.center(range.fromLinear(m));
    c.centroid_m /= static_cast<double>(members.size());
    clusters_.push_back(c);
    if (c.voxels < params_.min_cluster_voxels) {
      for (std::int64_t m : members) cluster_of[static_cast<std::size_t>(m)] = -2;
    }
  }

  // 3. Viewpoints: free voxels within view distance (through free space) of a kept cluster's
  // voxel that have it in the camera's vertical view; each gets the nearest such cluster.
  std::vector<std::int32_t> label(static_cast<std::size_t>(n), -1);
  std::vector<float> reach(static_cast<std::size_t>(n), std::numeric_limits<float>::infinity());
  std::vector<std::int64_t> source(static_cast<std::size_t>(n), -1);
  using Item = std::pair<float, std::int64_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (std::int64_t k = 0; k < n; ++k) {
    if (cluster_of[static_cast<std::size_t>(k)] >= 0) {
      reach[static_cast<std::size_t>(k)] = 0.0F;
      source[static_cast<std::size_t>(k)] = k;
      open.push({0.0F, k});
    }
  }
  const double res = lattice.resolution();
  while (!open.empty()) {
    const auto [d, k] = open.top();
    open.pop();
    if (d > reach[static_cast<std::size_t>(k)]) continue;
    const std::int64_t src = source[static_cast<std::size_t>(k)];
    const Vec3 src_c = lattice.center(range.fromLinear(src));
    const VoxelIndex v = range.fromLinear(k);
    const Vec3 vc = lattice.center(v);
    if (inView(vc, src_c) && lineOfSight(map, vc, src_c)) {
      label[static_cast<std::size_t>(k)] = cluster_of[static_cast<std::size_t>(src)];
    }
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int axes = std::abs(dx) + std::abs(dy) + std::abs(dz);
          if (axes == 0) continue;
          const VoxelIndex w = v + VoxelIndex(dx, dy, dz);
          if (!range.contains(w) || map.state(w) != VoxelState::kFree) continue;
          const float nd = d + static_cast<float>(res * std::sqrt(static_cast<double>(axes)));
          const std::int64_t j = range.linear(w);
          if (nd > params_.view_distance_m || nd >= reach[static_cast<std::size_t>(j)]) continue;
          reach[static_cast<std::size_t>(j)] = nd;
          source[static_cast<std::size_t>(j)] = src;
          open.push({nd, j});
        }
      }
    }
  }
  if (stop()) {
    result.status = PlanningStatus::kTimeout;
    return result;
  }

  // 4. The nearest reachable cluster whose path is safe to fly. The first search stops at the
  // nearest cluster's first voxel; only if that path is unsafe does a second search collect the
  // next max_candidates - 1 clusters' first voxels in one go. Dijkstra settles voxels in the
  // same order whatever the stop rule, so these are the goals a search restarted after each
  // rejection would stop at, for two searches instead of up to max_candidates.
  const auto labelOf = [&](const VoxelIndex& v) {
    return label[static_cast<std::size_t>(range.linear(v))];
  };
  std::optional<FreeSpaceSearch> search;
  search.emplace(checker, here, [&](const VoxelIndex& v, double) { return labelOf(v) >= 0; });
  std::vector<VoxelIndex> goals;  // candidate goals, nearest first
  if (search->stoppedAt()) goals.push_back(*search->stoppedAt());
  std::size_t next_goal = 0;
  bool widened = false;
  int tried = 0;
  while (tried < params_.max_candidates) {
    if (next_goal == goals.size()) {
      if (widened || goals.empty()) break;
      widened = true;
      std::set<std::int32_t> listed;
      for (const VoxelIndex& g : goals) listed.insert(labelOf(g));
      search.emplace(checker, here, [&](const VoxelIndex& v, double) {
        const std::int32_t id = labelOf(v);
        if (id < 0 || !listed.insert(id).second) return false;
        goals.push_back(v);
        return static_cast<int>(goals.size()) >= params_.max_candidates;
      });
      if (next_goal == goals.size()) break;
    }
    ++tried;
    const VoxelIndex goal = goals[next_goal++];
    const std::int32_t id = labelOf(goal);
    std::vector<Vec3> points = shortcutPath(checker, search->pathTo(goal));
    if (points.size() < 2) points.push_back(lattice.center(goal));
    std::vector<Pose> poses = travelPoses(request.current, points);
    const Vec3 to = clusters_[static_cast<std::size_t>(id)].centroid_m - poses.back().position_m;
    if (std::hypot(to.x(), to.y()) > 0.1) poses.back().yaw_rad = std::atan2(to.y(), to.x());
    // A full turn at every goal, except one this close to the last turn: that one has seen what
    // a new turn would see, and the robot only faces the cluster.
    const bool turn =
        params_.look_around && (!last_turn_ || (poses.back().position_m - *last_turn_).norm() >=
                                                   params_.look_around_spacing_m);
    if (turn) appendLookAround(poses);
    bool leaves = false;
    const auto profile = safeFlownProfile(context_, *tight_, params_.motion, params_.threat,
                                          request, poses, &leaves);
    if (!profile) {
      context_.log.debug("frontier: path to cluster " + std::to_string(id) + " (" +
                         std::to_string(points.size()) + " points, " +
                         std::to_string(search->distance_m(goal)) + " m) " +
                         (leaves ? "leaves free space" : "is threatened") + "; next cluster");
      if (stop()) break;
      continue;
    }
    result.status = PlanningStatus::kTrajectory;
    result.trajectory.waypoints = poses;
    result.trajectory.expected_time_s = profile->duration_s();
    result.trajectory.score = clusters_[static_cast<std::size_t>(id)].voxels;
    context_.log.debug(
        "frontier: goal (" + std::to_string(poses.back().position_m.x()) + ", " +
        std::to_string(poses.back().position_m.y()) + ", " +
        std::to_string(poses.back().position_m.z()) + ") for cluster " + std::to_string(id) +
        " of " + std::to_string(clusters_[static_cast<std::size_t>(id)].voxels) + " voxels at (" +
        std::to_string(clusters_[static_cast<std::size_t>(id)].centroid_m.x()) + ", " +
        std::to_string(clusters_[static_cast<std::size_t>(id)].centroid_m.y()) + ", " +
        std::to_string(clusters_[static_cast<std::size_t>(id)].centroid_m.z()) + ")");
    result.stats.emplace_back("clusters", static_cast<double>(clusters_.size()));
    result.stats.emplace_back("goal_distance_m", search->distance_m(goal));
    result.stats.emplace_back("searched_voxels", static_cast<double>(search->settledCount()));
    last_goal_ = poses.back().position_m;
    if (turn) last_turn_ = poses.back().position_m;
    // The cluster's voxels near the goal and in its view: what this goal is for.
    goal_voxels_.clear();
    for (std::int64_t k = 0; k < n; ++k) {
      if (cluster_of[static_cast<std::size_t>(k)] != id) continue;
      const Vec3 c = lattice.center(range.fromLinear(k));
      if ((c - *last_goal_).norm() <= params_.view_distance_m + res && inView(*last_goal_, c)) {
        goal_voxels_.push_back(k);
      }
    }
    last_path_ = poses;
    return result;
  }
  if (tried == 0) {
    result.status = request.replan ? PlanningStatus::kNoSafePath : PlanningStatus::kComplete;
    result.message = "frontier: no reachable frontier left";
  } else {
    result.status = stop() ? PlanningStatus::kTimeout : PlanningStatus::kNoSafePath;
    result.message = "frontier: every path to the nearest frontiers is threatened or blocked";
  }
  return result;
}

}  // namespace dep
