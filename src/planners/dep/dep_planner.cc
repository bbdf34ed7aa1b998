#include "dep/planners/dep/dep_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "dep/geometry/dda.h"
#include "dep/geometry/trajectory_time.h"
#include "dep/map/esdf.h"
#include "dep/map/occupancy_map.h"
#include "dep/map/reachable_census.h"
#include "dep/planners/motion_checks.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/free_space_search.h"
#include "dep/planning/obstacle_predictor.h"
#include "dep/planning/profile_check.h"

namespace dep {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double pointSegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Per-axis gaps between two boxes: x and y are 0 where the boxes overlap along them; z is signed
// (minus the overlap), so the vertical way out of a zone grows with how far the boxes overlap.
Vec3 separation(const Aabb& a, const Aabb& b) {
  const auto gap = [&](int k) { return std::max(a.min[k] - b.max[k], b.min[k] - a.max[k]); };
  return {std::max(0.0, gap(0)), std::max(0.0, gap(1)), gap(2)};
}

}  // namespace

DepPlanner::DepPlanner(const DepParams& params) : params_(params) { params_.validate("dep"); }

DepPlanner::~DepPlanner() = default;

PlannerSpecs DepPlanner::specs() const {
  PlannerSpecs s;
  s.uses_esdf = true;
  s.handles_dynamic_obstacles = true;
  s.incremental = true;
  return s;
}

void DepPlanner::setup(const PlanningContext& context) {
  if (context.map == nullptr) throw std::invalid_argument("DepPlanner::setup: no map");
  if (context.collision == nullptr)
    throw std::invalid_argument("DepPlanner::setup: no collision checker");
  if (context.rng == nullptr) throw std::invalid_argument("DepPlanner::setup: no rng");
  clear();
  context_ = context;
  gain_ = std::make_unique<GainEvaluator>(*context.map, context.sensor, params_.gain);
  // The tight box drops the safety margin (a narrow door) but keeps the vertical extra.
  tight_ = bareBoxChecker(context);
  // Goals: the bare box sideways (a goal in a passage only the bare box fits is fine), the
  // margin plus goal_vertical_extra_m above and below.
  const CollisionParams& cp = context.collision->params();
  RobotParams goal_robot = context.robot;
  goal_robot.size_m.z() += 2.0 * cp.safety_margin_m;
  goal_ = std::make_unique<CollisionChecker>(
      *context.map, goal_robot,
      CollisionParams{0.0, std::max(cp.vertical_extra_m, params_.goal_vertical_extra_m)},
      context.esdf);
  if (context.esdf != nullptr && params_.refine) {
    optimizer_ =
        std::make_unique<TrajectoryOptimizer>(*context.collision, *context.esdf, context.robot,
                                              params_.motion, context.sensor, params_.optimizer);
  }
  ready_ = true;
}

void DepPlanner::clear() {
  ready_ = false;
  roadmap_.clear();
  gain_.reset();
  optimizer_.reset();
  tight_.reset();
  goal_.reset();
  edge_state_.clear();
  zeroed_.clear();
  dead_.clear();
  suspects_.clear();
  suspect_.clear();
  coverage_.clear();
  head_.clear();
  head_swept_ = false;
  last_path_m_.clear();
  last_unrefined_.clear();
  last_candidates_.clear();
  iterations_without_new_nodes_ = 0;
  outing_ = {};
  cuts_.clear();
  holds_.clear();
  low_yield_goals_ = 0;
  goal_floor_ = params_.min_goal_gain;
  unsticks_ = 0;
  last_explore_s_ = -1e300;
  flew_since_last_plan_ = true;
  people_seen_ = false;
  trace_.clear();
  trace_reach_.clear();
  trace_sure_.clear();
  known_history_.clear();
  stats_ = {};
}

bool DepPlanner::zeroed(NodeId id) const {
  return roadmap_.contains(id) && zeroed_[static_cast<std::size_t>(id)] != 0;
}

bool DepPlanner::goalAllowed(NodeId id) const {
  return !zeroed_[static_cast<std::size_t>(id)] &&
         (params_.goal_vertical_extra_m <= 0.0 || goal_->isFree(roadmap_.node(id).position_m));
}

bool DepPlanner::dead(NodeId id) const {
  return roadmap_.contains(id) && dead_[static_cast<std::size_t>(id)] != 0;
}

void DepPlanner::mapUpdated(const MapUpdate& update) {
  if (!ready_) return;
  recordPeople();
  const double window = historyWindow();
  if (context_.clock != nullptr && window > 0.0) {
    const double now = context_.clock->now_s();
    known_history_.emplace_back(now, context_.map->knownCount());
    // Keep the newest entry at or before the window's start, and everything after it.
    while (known_history_.size() > 1 && known_history_[1].first <= now - window)
      known_history_.pop_front();
  }
  if (roadmap_.nodeCount() == 0 || update.empty()) return;
  gain_->markNodesAffectedBy(roadmap_, update);
  // An edge was free when it was made; only a voxel turning occupied (or back) can change that.
  // Flag the edges of nodes near every such voxel for a re-check when a search next reaches them.
  if (update.occupancy_flips.empty()) return;
  const VoxelLattice& lattice = context_.map->lattice();
  const Vec3 half = context_.collision->halfExtent_m();
  const double reach = params_.d_max_m + half.norm() + 0.87 * lattice.resolution();
  // Flips come in clumps (a surface seen anew); one query per 1 m cell of them is enough.
  std::vector<VoxelIndex> cells;
  const double cell_m = 1.0;
  for (const VoxelIndex& v : update.occupancy_flips) {
    const Vec3 c = lattice.center(v);
    const VoxelIndex cell((c / cell_m).array().floor().cast<int>());
    if (std::find(cells.begin(), cells.end(), cell) == cells.end()) cells.push_back(cell);
  }
  for (const VoxelIndex& cell : cells) {
    const Vec3 centre = (cell.cast<double>().array() + 0.5).matrix() * cell_m;
    for (const Neighbor& n : roadmap_.index().radius(centre, reach + 0.87 * cell_m)) {
      for (EdgeState& s : edge_state_[static_cast<std::size_t>(n.id)]) s = EdgeState::kDirty;
      char& flagged = suspect_[static_cast<std::size_t>(n.id)];
      if (!flagged) suspects_.push_back(n.id);
      flagged = 1;
    }
  }
}

// --- Roadmap construction (Alg. 1-2) ---

NodeId DepPlanner::addNode(const Vec3& p) {
  const NodeId id = roadmap_.addNode(p);
  edge_state_.emplace_back();
  zeroed_.push_back(0);
  dead_.push_back(0);
  suspect_.push_back(0);
  return id;
}

bool DepPlanner::liveNodeWithin(const Vec3& p, double radius_m) const {
  for (const Neighbor& nb : roadmap_.index().radius(p, radius_m)) {
    if (nb.distance_m < radius_m && !dead_[static_cast<std::size_t>(nb.id)]) return true;
  }
  return false;
}

void DepPlanner::buryNodes() {
  // A node near voxels that turned occupied may no longer fit the bare robot box: a door frame
  // voxel seen as free through its open part, then hit often enough. Such a node and its edges
  // are out of use (until it fits again), and the voxels it covered are open to the gap fill
  // again, so a new node can take its place; otherwise the spot stays without a usable node.
  std::sort(suspects_.begin(), suspects_.end());  // id order, so the run is deterministic
  for (NodeId id : suspects_) {
    const auto i = static_cast<std::size_t>(id);
    suspect_[i] = 0;
    const bool dead = !tight_->isFree(roadmap_.node(id).position_m);
    if (dead && !dead_[i] && !coverage_.empty()) {
      const OccupancyMap& map = *context_.map;
      const Vec3 p = roadmap_.node(id).position_m;
      const Vec3 r = Vec3::Constant(params_.d_min_m);
      const VoxelBlockRange box =
          VoxelBlockRange::covering(map.lattice(), Aabb{p - r, p + r}.intersection(map.gridBox()));
      const VoxelBlockRange& grid = map.range();
      for (int z = box.min.z(); z < box.min.z() + box.dims.z(); ++z)
        for (int y = box.min.y(); y < box.min.y() + box.dims.y(); ++y)
          for (int x = box.min.x(); x < box.min.x() + box.dims.x(); ++x) {
            const VoxelIndex v(x, y, z);
            if (!grid.contains(v)) continue;
            coverage_[static_cast<std::size_t>(grid.linear(v))] = kUncovered;
            if (!head_.empty()) head_[static_cast<std::size_t>(grid.linear(v))] = kUncovered;
          }
    }
    dead_[i] = dead ? 1 : 0;
  }
  suspects_.clear();
}

int DepPlanner::grow(const Vec3& robot_m, const TerminationCondition& stop,
                     std::vector<NodeId>& added) {
  buryNodes();
  const Aabb& bounds = context_.map->bounds();
  const double h = params_.local_half_xy_m;
  Aabb local{Vec3(robot_m.x() - h, robot_m.y() - h, bounds.min.z()),
             Vec3(robot_m.x() + h, robot_m.y() + h, bounds.max.z())};
  local = local.intersection(bounds);
  int n = 0;
  if (!local.empty()) n += sampleStage(local, stop, added);
  n += sampleStage(bounds, stop, added);
  if (params_.gap_fill && !stop()) n += gapFill(local, added);
  if (params_.people.head_layer && !stop()) n += headFill(local, added);
  return n;
}

bool DepPlanner::liveOverHeadNodeWithin(const Vec3& p, double radius_m) const {
  for (const Neighbor& nb : roadmap_.index().radius(p, radius_m)) {
    if (nb.distance_m < radius_m && !dead_[static_cast<std::size_t>(nb.id)] &&
        !belowHeads(roadmap_.node(nb.id).position_m))
      return true;
  }
  return false;
}

int DepPlanner::headFill(const Aabb& local, std::vector<NodeId>& added) {
  // Once people have been seen, over their heads is the cheap way across their routes
  // (exposureCost). Under a low ceiling that layer is thin (0.15 m of centre height in a 2.5 m
  // corridor), and nodes d_min apart cover it from below, so uniform draws and the gap fill leave
  // it all but empty. Here every free voxel that holds the lowest over-head centre height of its
  // column (over each floor: tiers, a stage) gets an over-head node within d_min, even beside
  // nodes of the layer below. The whole grid once, then the columns of the local region.
  if (!people_seen_) return 0;
  const OccupancyMap& map = *context_.map;
  const VoxelBlockRange& grid = map.range();
  if (head_.size() != static_cast<std::size_t>(grid.count()))
    head_.assign(static_cast<std::size_t>(grid.count()), kUncovered);
  const VoxelBlockRange columns =
      head_swept_ ? VoxelBlockRange::covering(map.lattice(), local.intersection(map.gridBox()))
                  : grid;
  head_swept_ = true;
  const std::uint8_t* states = map.stateData();
  const double res = map.resolution();
  const double floor_m = map.bounds().min.z();
  const double lift =
      params_.people.height_m + params_.people.clearance_m + 0.5 * context_.robot.size_m.z();
  constexpr double kCushion = 0.02;  // nodes strictly over heads, whatever the rounding
  Rng& rng = *context_.rng;
  int count = 0;
  for (int y = columns.min.y(); y < columns.min.y() + columns.dims.y(); ++y) {
    for (int x = columns.min.x(); x < columns.min.x() + columns.dims.x(); ++x) {
      // Walk the column upwards, as floorBelow() walks downwards: the floor is the top of the
      // last voxel that is not known free (the bounds' floor below the first one).
      double floor_top = floor_m;
      for (int z = grid.min.z(); z < grid.min.z() + grid.dims.z(); ++z) {
        const VoxelIndex v(x, y, z);  // columns and z lie inside the grid
        const std::int64_t k = grid.linear(v);
        const Aabb box = map.lattice().voxelBox(v);
        if (states[k] != static_cast<std::uint8_t>(VoxelState::kFree)) {
          if (0.5 * (box.min.z() + box.max.z()) > floor_m) floor_top = box.max.z();
          continue;
        }
        std::uint8_t& c = head_[static_cast<std::size_t>(k)];
        const double z0 = floor_top + lift + kCushion;
        if (c == kCovered || z0 < box.min.z() || z0 >= box.max.z()) continue;
        const Vec3 p(box.min.x() + rng.uniform() * res, box.min.y() + rng.uniform() * res, z0);
        if (liveOverHeadNodeWithin(p, params_.d_min_m)) {
          c = kCovered;
          continue;
        }
        // p is over heads by construction: floorBelow(p) walks down through v to floor_top.
        if (!map.bounds().contains(p) || !tight_->isFree(p)) continue;
        added.push_back(addNode(p));
        c = kCovered;
        ++count;
      }
    }
  }
  return count;
}

int DepPlanner::gapFill(const Aabb& local, std::vector<NodeId>& added) {
  // Saturation by consecutive failures leaves holes where a small region was revealed next to a
  // large, already saturated one (a doorway seen late, a corridor corner): a uniform draw rarely
  // lands there. Here every free voxel where the robot box fits gets a node within d_min, so the
  // roadmap covers all known free space. Each voxel is settled once ("covered" lasts until the
  // covering node stops fitting, see buryNodes); voxels where the box did not fit are retried only
  // inside the local region, where the map is changing.
  const OccupancyMap& map = *context_.map;
  const VoxelBlockRange& grid = map.range();
  if (coverage_.size() != static_cast<std::size_t>(grid.count()))
    coverage_.assign(static_cast<std::size_t>(grid.count()), kUncovered);
  const VoxelBlockRange local_range =
      VoxelBlockRange::covering(map.lattice(), local.intersection(map.gridBox()));
  const std::uint8_t* states = map.stateData();
  const double res = map.resolution();
  Rng& rng = *context_.rng;
  int count = 0;
  for (std::int64_t k = 0; k < grid.count(); ++k) {
    std::uint8_t& c = coverage_[static_cast<std::size_t>(k)];
    if (c == kCovered || states[k] != static_cast<std::uint8_t>(VoxelState::kFree)) continue;
    const VoxelIndex v = grid.fromLinear(k);
    if (c == kNoFit && !local_range.contains(v)) continue;
    const Vec3 centre = map.lattice().center(v);
    if (liveNodeWithin(centre, params_.d_min_m)) {
      c = kCovered;
      continue;
    }
    Vec3 p =
        centre + Vec3(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)) * res;
    if (!context_.map->bounds().contains(p) || !tight_->isFree(p)) {
      c = kNoFit;
      continue;
    }
    p = retract(p);
    if (liveNodeWithin(p, params_.d_min_m)) {
      c = kNoFit;  // retracted next to a node; the voxel is retried while it is local
      continue;
    }
    added.push_back(addNode(p));
    c = kCovered;
    ++count;
  }
  return count;
}

int DepPlanner::sampleStage(const Aabb& region, const TerminationCondition& stop,
                            std::vector<NodeId>& added) {
  // Uniform samples in known free space: draw a free voxel of the region uniformly, then a point
  // uniformly inside it. This is the distribution of the paper's "random sample in the region,
  // redrawn until valid", without its endless redraw loop when the region has no free space.
  const OccupancyMap& map = *context_.map;
  const VoxelBlockRange range =
      VoxelBlockRange::covering(map.lattice(), region.intersection(map.gridBox()));
  std::vector<std::int64_t> free_voxels;
  const VoxelBlockRange& grid = map.range();
  const std::uint8_t* states = map.stateData();
  for (int z = range.min.z(); z < range.min.z() + range.dims.z(); ++z) {
    for (int y = range.min.y(); y < range.min.y() + range.dims.y(); ++y) {
      const VoxelIndex row(range.min.x(), y, z);
      if (!grid.contains(row)) continue;
      const std::int64_t base = grid.linear(row);
      for (int x = 0; x < range.dims.x(); ++x) {
        if (states[base + x] == static_cast<std::uint8_t>(VoxelState::kFree))
          free_voxels.push_back(base + x);
      }
    }
  }
  if (free_voxels.empty()) return 0;
  Rng& rng = *context_.rng;
  const double res = map.resolution();
  int failures = 0;
  int invalid = 0;
  int count = 0;
  while (failures <= params_.n_max && !stop()) {
    const std::int64_t k = free_voxels[rng.uniformIndex(free_voxels.size())];
    const Vec3 corner = map.lattice().center(grid.fromLinear(k)) - Vec3::Constant(0.5 * res);
    Vec3 p = corner + Vec3(rng.uniform(), rng.uniform(), rng.uniform()) * res;
    if (!region.contains(p) || !tight_->isFree(p)) {
      if (++invalid > params_.max_invalid_draws) break;
      continue;
    }
    p = retract(p);
    if (liveNodeWithin(p, params_.d_min_m)) {
      ++failures;
      continue;
    }
    added.push_back(addNode(p));
    failures = 0;
    ++count;
  }
  return count;
}

Vec3 DepPlanner::retract(const Vec3& p) const {
  // A sample whose margin-inflated box is not free is pushed up the ESDF gradient (away from the
  // nearest obstacle) in small steps; samples in doorways and corridors end up near their middle,
  // where the margin fits. Kept where it was if no step helps.
  if (context_.collision->isFree(p) || context_.esdf == nullptr) return p;
  const double step = 0.5 * context_.map->resolution();
  Vec3 q = p;
  for (int i = 0; i < 4; ++i) {
    Vec3 g;
    (void)context_.esdf->distanceAndGradient(q, g);
    if (!(g.squaredNorm() > 1e-12)) break;
    q += step * g.normalized();
    if (!context_.map->bounds().contains(q) || !tight_->isFree(q)) break;
    if (context_.collision->isFree(q)) return q;
  }
  return p;
}

DepPlanner::EdgeState DepPlanner::checkEdge(const Vec3& a, const Vec3& b) const {
  if (context_.collision->segmentFree(a, b)) return EdgeState::kFree;
  return tight_->segmentFree(a, b) ? EdgeState::kTight : EdgeState::kBlocked;
}

bool DepPlanner::sensorCondition(const Vec3& a, const Vec3& b) const {
  // Each end must be inside the other's view once the robot faces along the edge: within range,
  // and within half the vertical FoV in elevation (yaw follows the edge, so azimuth is free).
  const Vec3 d = b - a;
  if (d.norm() > context_.sensor.range_m) return false;
  const double horizontal = std::hypot(d.x(), d.y());
  const double tan_half_v = std::tan(0.5 * context_.sensor.vfov_deg * std::numbers::pi / 180.0);
  return std::abs(d.z()) <= tan_half_v * horizontal;
}

int DepPlanner::connect(const std::vector<NodeId>& added) {
  int edges = 0;
  for (NodeId id : added) {
    const Vec3 p = roadmap_.node(id).position_m;
    for (const Neighbor& nb : roadmap_.index().radius(p, params_.d_max_m)) {
      if (nb.id == id || roadmap_.hasEdge(id, nb.id)) continue;
      const Vec3 q = roadmap_.node(nb.id).position_m;
      if (!sensorCondition(p, q)) continue;
      if (addCheckedEdge(id, nb.id)) ++edges;
    }
  }
  return edges;
}

bool DepPlanner::addCheckedEdge(NodeId a, NodeId b) {
  const EdgeState state = checkEdge(roadmap_.node(a).position_m, roadmap_.node(b).position_m);
  if (state == EdgeState::kBlocked) return false;
  roadmap_.addEdge(a, b);
  edge_state_[static_cast<std::size_t>(a)].push_back(state);
  edge_state_[static_cast<std::size_t>(b)].push_back(state);
  return true;
}

bool DepPlanner::edgeUsable(NodeId from, NodeId to, bool tight) {
  if (dead_[static_cast<std::size_t>(from)] || dead_[static_cast<std::size_t>(to)]) return false;
  const auto& edges = roadmap_.neighbours(from);
  auto& states = edge_state_[static_cast<std::size_t>(from)];
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (edges[i].to != to) continue;
    if (states[i] == EdgeState::kDirty) {
      ++stats_.edges_rechecked;
      states[i] = checkEdge(roadmap_.node(from).position_m, roadmap_.node(to).position_m);
    }
    return states[i] == EdgeState::kFree || (tight && states[i] == EdgeState::kTight);
  }
  return false;
}

bool DepPlanner::startSegmentFree(const Vec3& robot_m, const Vec3& node_m, bool tight) const {
  // 0.3 m: DEP's start rule as measured in its sweeps (docs/planning.md).
  return dep::startSegmentFree(tight ? *tight_ : *context_.collision, robot_m, node_m, 0.3);
}

std::vector<SearchSource> DepPlanner::sources(const Vec3& robot_m, double now_s, bool tight,
                                              bool dynamic) const {
  std::vector<SearchSource> out;
  const ObstaclePredictor* obstacles = dynamic ? context_.obstacles : nullptr;
  const double v = context_.robot.max_speed_mps;
  for (double radius = params_.start_radius_m;
       out.empty() && radius <= 4.0 * params_.start_radius_m; radius *= 2.0) {
    for (const Neighbor& nb : roadmap_.index().radius(robot_m, radius)) {
      if (dead_[static_cast<std::size_t>(nb.id)]) continue;
      const Vec3 q = roadmap_.node(nb.id).position_m;
      if (!startSegmentFree(robot_m, q, tight)) continue;
      if (obstacles != nullptr && !obstacles->obstacles().empty() &&
          segmentThreatened(*obstacles, robot_m, q, now_s, now_s + nb.distance_m / v, now_s,
                            context_.collision->halfExtent_m(), params_.threat))
        continue;
      out.push_back({nb.id, nb.distance_m});
    }
  }
  return out;
}

ShortestPathTree DepPlanner::search(const PlanningRequest& request, bool tight,
                                    bool with_obstacles) {
  const Vec3 robot = request.current.position_m;
  const std::vector<SearchSource> src = sources(robot, request.time_s, tight, with_obstacles);
  if (src.empty()) return {};
  const ObstaclePredictor* obstacles = context_.obstacles;
  const bool dynamic = with_obstacles && obstacles != nullptr && !obstacles->obstacles().empty();
  const double v = context_.robot.max_speed_mps;
  const double now = request.time_s;
  const Vec3 half = context_.collision->halfExtent_m();
  EdgeCost cost;
  if (people_seen_) {
    cost = [&](NodeId from, NodeId to, double length_m) {
      return edgeCost(roadmap_.node(from).position_m, roadmap_.node(to).position_m, length_m);
    };
  }
  return dijkstraFrom(
      roadmap_, src,
      [&](NodeId from, NodeId to, double length_m, double from_distance_m) {
        if (!edgeUsable(from, to, tight)) return false;
        if (!dynamic) return true;
        const double t0 = now + from_distance_m / v;
        return !segmentThreatened(*obstacles, roadmap_.node(from).position_m,
                                  roadmap_.node(to).position_m, t0, t0 + length_m / v, now, half,
                                  params_.threat);
      },
      cost);
}

// --- People: exposure pricing (not in the paper) ---

namespace {
std::int64_t traceKey(int ix, int iy) {
  return (static_cast<std::int64_t>(ix) << 32) ^
         static_cast<std::int64_t>(static_cast<std::uint32_t>(iy));
}
}  // namespace

void DepPlanner::recordPeople() {
  if (!params_.people.enabled || context_.obstacles == nullptr) return;
  const std::vector<TrackedObstacle>& tracks = context_.obstacles->obstacles();
  if (tracks.empty()) return;
  people_seen_ = true;
  // A cell's points lie within half a diagonal of its centre, so a cell whose centre is within
  // trace_radius_m + a diagonal of a trace cell's centre may hold a point near it, and one within
  // trace_radius_m - a diagonal holds only such points (both with room to spare).
  const double reach = params_.people.trace_radius_m + std::sqrt(2.0) * kTraceCell_m;
  const double sure = params_.people.trace_radius_m - std::sqrt(2.0) * kTraceCell_m;
  const int span = static_cast<int>(std::ceil(reach / kTraceCell_m));
  const auto mark = [&](const Vec3& p) {
    const int ix = static_cast<int>(std::floor(p.x() / kTraceCell_m));
    const int iy = static_cast<int>(std::floor(p.y() / kTraceCell_m));
    if (!trace_.insert(traceKey(ix, iy)).second) return;
    for (int dx = -span; dx <= span; ++dx) {
      for (int dy = -span; dy <= span; ++dy) {
        const double d = std::hypot(dx, dy) * kTraceCell_m;
        if (d <= reach) trace_reach_.insert(traceKey(ix + dx, iy + dy));
        if (d <= sure) trace_sure_.insert(traceKey(ix + dx, iy + dy));
      }
    }
  };
  for (const TrackedObstacle& o : tracks) {
    if (o.ghost) continue;  // not an observation: where a person may be, not where one was
    mark(o.position_m);
    // People walk straight for a while: the route runs on both ways along the velocity, up to
    // trace_extend_m or the first occupied voxel at the body's centre height.
    const Vec3 v(o.velocity_mps.x(), o.velocity_mps.y(), 0.0);
    if (v.norm() < 0.2) continue;
    const Vec3 dir = v.normalized();
    for (const double sign : {1.0, -1.0}) {
      for (double s = kTraceCell_m; s <= params_.people.trace_extend_m; s += kTraceCell_m) {
        const Vec3 p = o.position_m + sign * s * dir;
        if (!context_.map->bounds().contains(p) || context_.map->state(p) == VoxelState::kOccupied)
          break;
        mark(p);
      }
    }
  }
}

double DepPlanner::floorBelow(const Vec3& p) const {
  // The top of the first voxel below p that is not known free (occupied, or unknown: a person
  // could stand on what has not been seen). The bounds' floor if the column is free throughout.
  const OccupancyMap& map = *context_.map;
  const VoxelLattice& lattice = map.lattice();
  VoxelIndex v = lattice.indexOf(p);
  const double floor_m = map.bounds().min.z();
  for (; lattice.center(v).z() > floor_m; --v.z()) {
    if (!map.contains(v)) break;
    if (map.state(v) != VoxelState::kFree) return lattice.voxelBox(v).max.z();
  }
  return floor_m;
}

bool DepPlanner::nearTrace(const Vec3& p) const {
  const double r = params_.people.trace_radius_m;
  const int span = static_cast<int>(std::ceil(r / kTraceCell_m));
  const int cx = static_cast<int>(std::floor(p.x() / kTraceCell_m));
  const int cy = static_cast<int>(std::floor(p.y() / kTraceCell_m));
  if (trace_reach_.count(traceKey(cx, cy)) == 0) return false;
  if (trace_sure_.count(traceKey(cx, cy)) != 0) return true;
  for (int dx = -span; dx <= span; ++dx) {
    for (int dy = -span; dy <= span; ++dy) {
      if (trace_.count(traceKey(cx + dx, cy + dy)) == 0) continue;
      const double x = (cx + dx + 0.5) * kTraceCell_m - p.x();
      const double y = (cy + dy + 0.5) * kTraceCell_m - p.y();
      if (std::hypot(x, y) <= r) return true;
    }
  }
  return false;
}

bool DepPlanner::belowHeads(const Vec3& p) const {
  const PeopleParams& pp = params_.people;
  const double bottom = p.z() - 0.5 * context_.robot.size_m.z();
  return bottom < floorBelow(p) + pp.height_m + pp.clearance_m;
}

double DepPlanner::exposureCost(const Vec3& p) const {
  if (!people_seen_ || !belowHeads(p)) return 1.0;
  return nearTrace(p) ? params_.people.trace_cost : params_.people.layer_cost;
}

double DepPlanner::edgeCost(const Vec3& a, const Vec3& b, double length_m) const {
  // The mean cost per metre over samples at most 0.25 m apart, times the length.
  const int n = std::max(1, static_cast<int>(std::ceil(length_m / 0.25)));
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 0.5 : 1.0;
    sum += w * exposureCost(a + (b - a) * (static_cast<double>(i) / n));
  }
  return length_m * sum / n;
}

double DepPlanner::excessExposure(const std::vector<Pose>& path) const {
  if (!people_seen_) return 0.0;
  double excess = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec3& a = path[i].position_m;
    const Vec3& b = path[i + 1].position_m;
    const double length = (b - a).norm();
    excess += edgeCost(a, b, length) - length;
  }
  return excess;
}

void DepPlanner::rank(std::vector<Candidate>& candidates) const {
  // Best gain rate first (Eq. 3); goals in the people layer on a walking route go last, so the
  // robot does not wait where people walk unless nothing else is left to see.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  if (!people_seen_) return;
  std::stable_partition(candidates.begin(), candidates.end(), [&](const Candidate& c) {
    const Vec3& p = roadmap_.node(c.goal).position_m;
    return !nearTrace(p) || !belowHeads(p);
  });
}

// --- Gains (Eq. 1) and the update rule ---

void DepPlanner::evaluate(NodeId id, double now_s) {
  gain_->evaluateNode(roadmap_, id, now_s);
  ++stats_.evaluated;
}

double DepPlanner::distanceToLastPath(const Vec3& p) const {
  if (last_path_m_.empty()) return kInf;
  if (last_path_m_.size() == 1) return (p - last_path_m_.front()).norm();
  double best = kInf;
  for (std::size_t i = 0; i + 1 < last_path_m_.size(); ++i)
    best = std::min(best, pointSegmentDistance(p, last_path_m_[i], last_path_m_[i + 1]));
  return best;
}

void DepPlanner::updateGains(const ShortestPathTree& tree, double now_s,
                             const TerminationCondition& stop) {
  // 1. New (never evaluated) reachable nodes are evaluated. 2. The paper's rule on S_n, the
  // flagged nodes near the last trajectory: zero those very close to it or with a low gain,
  // re-evaluate the rest. 3. Every other flagged node (the map changed inside its view, e.g.
  // seen from afar) is re-evaluated lazily, best stored gain first, until no stale node could
  // still be a goal candidate: gains only fall as space gets known, so a stale gain is an upper
  // bound and the candidate set (Eq. 2) comes out as if every gain were fresh.
  std::vector<NodeId> stale;
  double max_fresh = 0.0;
  for (const RoadmapNode& node : roadmap_.nodes()) {
    const NodeId id = node.id;
    if (zeroed_[static_cast<std::size_t>(id)] || !tree.reachable(id)) continue;
    if (!node.evaluated) {
      evaluate(id, now_s);
    } else if (node.needs_update) {
      const double d = distanceToLastPath(node.position_m);
      if (d <= params_.update_radius_m) {
        if (d < params_.zero_distance_m || node.gain < params_.zero_gain) {
          roadmap_.setGain(id, std::vector<double>(static_cast<std::size_t>(gain_->yawBins()), 0.0),
                           0.0, now_s);
          zeroed_[static_cast<std::size_t>(id)] = 1;
          ++stats_.zeroed;
          continue;
        }
        evaluate(id, now_s);
      } else {
        stale.push_back(id);
        continue;
      }
    }
    max_fresh = std::max(max_fresh, roadmap_.node(id).gain);
  }
  std::stable_sort(stale.begin(), stale.end(), [&](NodeId a, NodeId b) {
    return roadmap_.node(a).gain > roadmap_.node(b).gain;
  });
  for (NodeId id : stale) {
    const double bound = roadmap_.node(id).gain;
    if (bound < params_.min_goal_gain || bound < params_.lambda0 * max_fresh) break;
    if (stop()) break;
    evaluate(id, now_s);
    max_fresh = std::max(max_fresh, roadmap_.node(id).gain);
  }
}

std::optional<PlanningResult> DepPlanner::stepOff(const PlanningRequest& request, const char* why) {
  if (unsticks_ >= kMaxUnsticks) return std::nullopt;
  const std::optional<Vec3> out = unstick(request);
  if (!out) return std::nullopt;
  PlanningResult r;
  r.status = PlanningStatus::kTrajectory;
  r.trajectory.waypoints = {request.current, Pose{*out, request.current.yaw_rad}};
  r.trajectory.expected_time_s = estimateTrajectoryTime_s(
      request.current, {r.trajectory.waypoints.back()}, context_.robot, params_.motion);
  r.message = why;
  r.stats.emplace_back("unstick", 1.0);
  ++unsticks_;
  char line[160];
  std::snprintf(line, sizeof(line), "dep: %s, to (%.2f, %.2f, %.2f)", why, out->x(), out->y(),
                out->z());
  context_.log.debug(line);
  last_path_m_ = {request.current.position_m, *out};
  outing_.active = false;
  return r;
}

std::optional<Vec3> DepPlanner::unstick(const PlanningRequest& request) const {
  // The robot stands where no node can be reached even with the bare box: typically over a wall
  // or fence whose top it saw edge-on on the way in and now sees as occupied. It steps to a spot
  // whose bare box holds no occupied voxel and whose centre line crosses none (voxels inside its
  // present box aside: it is already there):
  //  1. back along the path it came by, up to 1.5 m, the nearest spot the map knows to be free;
  //  2. else in one of the 26 lattice directions, up to 1 m: the nearest known-free spot, or if
  //     there is none, the one with the fewest unknown voxels (the camera never saw straight up
  //     or down). Ties go to the spot farthest from obstacles.
  const Vec3 robot = request.current.position_m;
  const OccupancyMap& map = *context_.map;
  const ObstaclePredictor* obstacles = context_.obstacles;
  const bool dynamic = obstacles != nullptr && !obstacles->obstacles().empty();
  const double v = context_.robot.max_speed_mps;
  const Vec3 half = tight_->halfExtent_m();
  const Aabb here{robot - half, robot + half};
  // The way there: the centre line crosses no occupied voxel outside the present box, and no
  // tracked obstacle threatens the step.
  const auto stepClear = [&](const Vec3& p) {
    bool clear = true;
    traverseSegment(map.lattice(), robot, p, [&](const VoxelIndex& voxel) {
      clear =
          map.state(voxel) != VoxelState::kOccupied || here.contains(map.lattice().center(voxel));
      return clear;
    });
    return clear &&
           !(dynamic && segmentThreatened(*obstacles, robot, p, request.time_s,
                                          request.time_s + (p - robot).norm() / v, request.time_s,
                                          context_.collision->halfExtent_m(), params_.threat));
  };
  // 1. Back along the last path, if it ended where the robot is: the nearest known-free spot.
  double walked = 0.0;
  const bool came_by_it = !last_path_m_.empty() && (last_path_m_.back() - robot).norm() < 0.3;
  for (std::size_t i = last_path_m_.size(); came_by_it && i >= 2 && walked < 1.5; --i) {
    const Vec3 a = last_path_m_[i - 1];
    const Vec3 b = last_path_m_[i - 2];
    const double len = (b - a).norm();
    for (double t = 0.1; t <= len && walked + t <= 1.5 + 1e-9; t += 0.1) {
      const Vec3 p = a + (b - a) * (t / len);
      if ((p - robot).norm() > 0.05 && map.bounds().contains(p) && tight_->isFree(p) &&
          stepClear(p))
        return p;
    }
    walked += len;
  }
  // Unknown voxels in the bare box at p, or -1 if p is out of bounds or the box holds an
  // occupied voxel.
  const auto unknownAt = [&](const Vec3& p) {
    if (!map.bounds().contains(p)) return -1;
    const VoxelBlockRange box = VoxelBlockRange::covering(map.lattice(), Aabb{p - half, p + half});
    int unknown = 0;
    for (std::int64_t k = 0; k < box.count(); ++k) {
      const VoxelState st = map.state(box.fromLinear(k));
      if (st == VoxelState::kOccupied) return -1;
      unknown += st == VoxelState::kUnknown ? 1 : 0;
    }
    return unknown;
  };
  // 2. The 26 lattice directions.
  std::optional<Vec3> best;
  int best_unknown = 0;
  double best_clearance = 0.0;
  for (int step = 1; step <= 10; ++step) {
    const double d = 0.1 * step;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Vec3 p = robot + Vec3(dx, dy, dz).normalized() * d;
          const int unknown = unknownAt(p);
          if (unknown < 0 || (best && unknown > best_unknown) || !stepClear(p)) continue;
          const double clearance = context_.esdf != nullptr ? context_.esdf->distance(p) : 0.0;
          if (!best || unknown < best_unknown || clearance > best_clearance) {
            best = p;
            best_unknown = unknown;
            best_clearance = clearance;
          }
        }
    if (best && best_unknown == 0) break;  // a known-free spot: nothing farther can beat it
  }
  return best;
}

int DepPlanner::bridge(const ShortestPathTree& tree) {
  // Nothing worth a trip is reachable, yet nodes with a high gain lie beyond the reachable part:
  // the robot may be cut off, e.g. in a room whose door nodes stopped fitting. Join reachable
  // nodes to unreachable ones up to 2 d_max away by segments free for the bare box (no sensor
  // condition: these are transit edges), before anyone calls the exploration complete.
  bool beyond = false;
  for (const RoadmapNode& n : roadmap_.nodes()) {
    if (!tree.reachable(n.id) && !dead_[static_cast<std::size_t>(n.id)] &&
        n.gain >= params_.min_goal_gain && goalAllowed(n.id)) {
      beyond = true;
      break;
    }
  }
  if (!beyond) return 0;
  int edges = 0;
  for (const RoadmapNode& n : roadmap_.nodes()) {
    if (!tree.reachable(n.id)) continue;
    for (const Neighbor& nb : roadmap_.index().radius(n.position_m, 2.0 * params_.d_max_m)) {
      const auto j = static_cast<std::size_t>(nb.id);
      if (tree.reachable(nb.id) || dead_[j] || roadmap_.hasEdge(n.id, nb.id)) continue;
      if (addCheckedEdge(n.id, nb.id)) ++edges;
    }
  }
  context_.log.debug("dep: bridged the reachable roadmap with " + std::to_string(edges) + " edges");
  return edges;
}

int DepPlanner::linkIslands(const ShortestPathTree& tree, const Vec3& robot_m, double now_s,
                            double floor) {
  // A room seen through a door can hold nodes that no edge joins to the rest: straight edges
  // through a door the map shows 0.8 m wide need both ends within 0.15 m of its axis.
  // Such nodes are never evaluated (only reachable ones are), so nothing marks them as worth a
  // trip (office seed 10 left two rooms unentered for 3600 s). Evaluate them here, and join
  // those worth a goal by the robot box's shortest path through known free space.
  std::vector<NodeId> targets;
  for (const RoadmapNode& n : roadmap_.nodes()) {
    const auto i = static_cast<std::size_t>(n.id);
    if (tree.reachable(n.id) || dead_[i] || zeroed_[i]) continue;
    if (!n.evaluated || n.needs_update) evaluate(n.id, now_s);
    if (roadmap_.node(n.id).gain >= floor && goalAllowed(n.id)) targets.push_back(n.id);
  }
  if (targets.empty()) return 0;
  const OccupancyMap& map = *context_.map;
  std::vector<std::pair<VoxelIndex, NodeId>> goals;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> goals_at;  // by linear voxel index
  for (NodeId id : targets) {
    const VoxelIndex v = map.lattice().indexOf(roadmap_.node(id).position_m);
    if (map.contains(v)) goals_at[map.range().linear(v)].push_back(goals.size());
    goals.emplace_back(v, id);
  }
  // The nearest few targets by path (the search settles them in that order): the next iteration
  // links more if these are not enough, and chains stay few.
  constexpr int kMaxLinks = 3;
  int linked = 0;
  std::vector<char> found(goals.size(), 0);
  const FreeSpaceSearch search(*tight_, robot_m, [&](const VoxelIndex& v, double) {
    if (!map.contains(v)) return false;
    const auto at = goals_at.find(map.range().linear(v));
    if (at == goals_at.end()) return false;
    for (const std::size_t k : at->second) {
      if (!found[k] && linked < kMaxLinks) {
        found[k] = 1;
        ++linked;
      }
    }
    return linked == kMaxLinks || linked == static_cast<int>(goals.size());
  });
  int edges = 0;
  const auto link = [&](NodeId a, NodeId b) {
    if (a != b && !roadmap_.hasEdge(a, b) && addCheckedEdge(a, b)) ++edges;
  };
  std::vector<NodeId> added;
  for (std::size_t k = 0; k < goals.size(); ++k) {
    if (!found[k]) continue;
    std::vector<Vec3> path = search.pathTo(goals[k].first);
    path.push_back(roadmap_.node(goals[k].second).position_m);
    path = shortcutPath(*tight_, path);
    // A chain of nodes at the path's corners (segments longer than d_max split), from the first
    // corner after the start to the target; the first corner joins the roadmap through connect().
    std::optional<NodeId> previous;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const Vec3 from = path[i - 1];
      const int pieces =
          std::max(1, static_cast<int>(std::ceil((path[i] - from).norm() / params_.d_max_m)));
      for (int s = 1; s <= pieces; ++s) {
        const Vec3 p = from + (path[i] - from) * (static_cast<double>(s) / pieces);
        NodeId id = goals[k].second;
        if (i + 1 < path.size() || s < pieces) {
          // A live node this close (an earlier chain's) serves, if the step to it is free.
          std::optional<NodeId> near;
          for (const Neighbor& nb : roadmap_.index().radius(p, kChainReuse_m)) {
            if (dead_[static_cast<std::size_t>(nb.id)]) continue;
            if (previous && checkEdge(roadmap_.node(*previous).position_m,
                                      roadmap_.node(nb.id).position_m) == EdgeState::kBlocked)
              continue;
            near = nb.id;
            break;
          }
          if (near) {
            id = *near;
          } else {
            id = addNode(p);
            added.push_back(id);
          }
        }
        if (previous) link(*previous, id);
        previous = id;
      }
    }
  }
  edges += connect(added);
  char line[160];
  std::snprintf(line, sizeof(line),
                "dep: joined %d of %zu unreachable goal nodes by %zu new nodes and %d edges",
                linked, goals.size(), added.size(), edges);
  context_.log.debug(line);
  stats_.islands_linked += linked;
  return edges;
}

// --- Trajectory generation (Eq. 2-3) ---

DepPlanner::Candidate DepPlanner::makeCandidate(const ShortestPathTree& tree, NodeId goal,
                                                const Pose& current) const {
  Candidate c;
  c.goal = goal;
  c.nodes = tree.pathTo(goal);
  c.waypoints.push_back(current);
  for (NodeId id : c.nodes) {
    const Vec3 p = roadmap_.node(id).position_m;
    if ((p - c.waypoints.back().position_m).norm() < 1e-6) continue;
    c.waypoints.push_back({p, 0.0});
  }
  // Intermediate waypoints face along the next segment (the camera watches the way ahead for
  // moving obstacles); the goal takes its best yaw bin.
  for (std::size_t i = 1; i + 1 < c.waypoints.size(); ++i) {
    const Vec3 d = c.waypoints[i + 1].position_m - c.waypoints[i].position_m;
    c.waypoints[i].yaw_rad =
        std::hypot(d.x(), d.y()) > 1e-6 ? std::atan2(d.y(), d.x()) : c.waypoints[i - 1].yaw_rad;
  }
  const RoadmapNode& g = roadmap_.node(goal);
  const YawGain best = bestYawBin(g.yaw_gains);
  if (c.waypoints.size() == 1) c.waypoints.push_back({g.position_m, best.yaw_rad});
  c.waypoints.back().yaw_rad = best.yaw_rad;
  // Path gain: each node's gain interpolated at the yaw it is passed with.
  std::size_t w = 1;
  for (NodeId id : c.nodes) {
    const RoadmapNode& n = roadmap_.node(id);
    while (w + 1 < c.waypoints.size() && (c.waypoints[w].position_m - n.position_m).norm() > 1e-6)
      ++w;
    c.gain += id == goal ? best.gain : gainAtYaw(n, c.waypoints[w].yaw_rad);
  }
  const std::vector<Pose> rest(c.waypoints.begin() + 1, c.waypoints.end());
  c.time_s = estimateTrajectoryTime_s(current, rest, context_.robot, params_.motion);
  c.score = c.gain / std::max(c.time_s, 1e-3);
  return c;
}

bool DepPlanner::threatened(const std::vector<Pose>& waypoints,
                            const PlanningRequest& request) const {
  const TrajectoryProfile profile = flownProfile(context_, params_.motion, request, waypoints);
  // The vehicle flies the blended profile, not the polyline: in flight it first turns from its
  // current direction onto the path, which no segment check covered. It is checked against the
  // bare robot box, skipping the robot's own surroundings if the robot itself does not fit there
  // (its voxels may not be known free yet).
  if (const std::optional<ProfileExit> exit = firstProfileExit(
          *tight_, profile, request.current.position_m, context_.robot.max_speed_mps)) {
    char line[160];
    std::snprintf(line, sizeof(line),
                  "dep: flown profile leaves free space at t = %.2f s, (%.2f, %.2f, %.2f); path "
                  "rejected",
                  exit->time_s, exit->position_m.x(), exit->position_m.y(), exit->position_m.z());
    context_.log.debug(line);
    return true;
  }
  const ObstaclePredictor* obstacles = context_.obstacles;
  if (obstacles == nullptr || obstacles->obstacles().empty()) return false;
  const double now = request.time_s;
  const Threat t = findThreat(
      *obstacles, [&](double time_s) { return profile.sample(time_s - now).position_m; }, now,
      context_.collision->halfExtent_m(), params_.threat);
  return t.threatened;
}

PlanningResult DepPlanner::finish(const PlanningRequest& request, Candidate best, bool goal) {
  PlanningResult r;
  r.status = PlanningStatus::kTrajectory;
  last_unrefined_ = best.waypoints;
  std::vector<Pose> path = best.waypoints;
  stats_.refined = false;
  // The refinement assumes a start at rest; in flight (a replan) the unrefined path is flown.
  if (optimizer_ && !request.replan && path.size() >= 3) {
    OptimizationResult opt = optimizer_->optimize(path);
    r.stats.emplace_back("opt_time_ratio", opt.time_ratio);
    r.stats.emplace_back("opt_length_ratio", opt.length_ratio);
    r.stats.emplace_back("opt_distance_ratio", opt.distance_ratio);
    r.stats.emplace_back("opt_evaluations", opt.evaluations);
    // The refinement knows nothing of people: a shortcut may dip from over heads into their
    // layer. Such a path keeps the unrefined one.
    if (opt.improved && !threatened(opt.waypoints, request) &&
        excessExposure(opt.waypoints) <= excessExposure(path) + 1e-9) {
      path = std::move(opt.waypoints);
      stats_.refined = true;
    }
  }
  r.trajectory.waypoints = path;
  const std::vector<Pose> rest(path.begin() + 1, path.end());
  r.trajectory.expected_time_s =
      estimateTrajectoryTime_s(path.front(), rest, context_.robot, params_.motion);
  r.trajectory.score = best.score;
  last_path_m_.clear();
  for (const Pose& p : path) last_path_m_.push_back(p.position_m);
  flew_since_last_plan_ = true;
  unsticks_ = 0;
  r.stats.emplace_back("new_nodes", stats_.new_nodes);
  r.stats.emplace_back("nodes", static_cast<double>(roadmap_.nodeCount()));
  r.stats.emplace_back("gain_evaluations", stats_.evaluated);
  r.stats.emplace_back("candidates", stats_.candidates);
  r.stats.emplace_back("path_gain", best.gain);
  r.stats.emplace_back("tight_search", stats_.tight ? 1.0 : 0.0);
  r.stats.emplace_back("low_yield", stats_.low_yield ? 1.0 : 0.0);
  r.stats.emplace_back("unseen_goals", stats_.unseen_goals ? 1.0 : 0.0);
  r.stats.emplace_back("islands_linked", static_cast<double>(stats_.islands_linked));
  r.stats.emplace_back("held_goals", static_cast<double>(stats_.held_goals));
  // A trajectory to a goal (a replan's too) is an outing for the low-yield rule; an escape is not.
  outing_.active = goal;
  if (goal) {
    const Vec3& g = path.back().position_m;
    char line[160];
    std::snprintf(line, sizeof(line),
                  "dep: goal (%.2f, %.2f, %.2f), path gain %.0f, %.1f s, %lld voxels known", g.x(),
                  g.y(), g.z(), best.gain, r.trajectory.expected_time_s,
                  static_cast<long long>(context_.map->knownCount()));
    context_.log.debug(line);
    outing_.goal_m = path.back().position_m;
    outing_.gain = best.gain;
    outing_.known = context_.map->knownCount();
  }
  return r;
}

PlanningResult DepPlanner::plan(const PlanningRequest& request, const TerminationCondition& stop) {
  if (!ready_) throw std::logic_error("DepPlanner::plan before setup()");
  stats_ = {};
  if (request.replan) recordCut(request);
  // Replans neither sample nor update gains; after explore_every_s of nothing else, a full
  // iteration grows the roadmap and refreshes the gains, so that goals away from the people can
  // appear. Its candidates face the same threat check.
  const bool explore_due =
      params_.explore_every_s > 0.0 && request.time_s - last_explore_s_ >= params_.explore_every_s;
  if (request.replan && !explore_due) return replan(request);
  last_explore_s_ = request.time_s;
  PlanningResult r = explore(request, stop);
  r.full_iteration = request.replan;
  if (request.replan && r.status != PlanningStatus::kTrajectory &&
      r.status != PlanningStatus::kNoSafePath) {
    stats_ = {};
    PlanningResult fallback = replan(request);  // a replan request cannot end the run
    fallback.full_iteration = true;
    return fallback;
  }
  // Every iteration's view of what is left, for timing.json's per-call record.
  r.stats.emplace_back("max_gain", stats_.max_gain);
  r.stats.emplace_back("reachable", stats_.reachable);
  r.stats.emplace_back("known_voxels", static_cast<double>(context_.map->knownCount()));
  if (stats_.census.valid) {
    r.stats.emplace_back("region", static_cast<double>(stats_.census.region));
    r.stats.emplace_back("region_unknown", static_cast<double>(stats_.census.unknown));
    r.stats.emplace_back("open_region", static_cast<double>(stats_.census.open_region));
    r.stats.emplace_back("open_region_unknown", static_cast<double>(stats_.census.open_unknown));
    r.stats.emplace_back("sealed", static_cast<double>(stats_.census.sealed));
    r.stats.emplace_back("sealed_free", static_cast<double>(stats_.census.sealed_free));
  }
  if (params_.reveal_known_fraction > 0.0) {
    if (const std::optional<std::int64_t> grown =
            recentGrowth(request.time_s, params_.reveal_window_s)) {
      r.stats.emplace_back("reveal_grown", static_cast<double>(*grown));
    }
  }
  if (stats_.judged) {
    r.stats.emplace_back("outing_gain", stats_.outing_gain);
    r.stats.emplace_back("outing_revealed", stats_.outing_revealed);
  }
  return r;
}

DepPlanner::CensusEstimate DepPlanner::takeCensus(const Vec3& robot_m, ReachableCensus& census) {
  CensusOptions census_options;
  census_options.close_unknown_voxels = params_.census_close_voxels;
  census_options.close_feet = params_.census_close_feet;
  census_options.close_tops = params_.census_close_tops;
  census_options.hit_caps = params_.census_hit_caps;
  census_options.close_reach_voxels = params_.census_close_reach;
  census_options.open_keeps_columns = !params_.census_guard_columns;
  census_options.report_sealed = true;
  census = censusReachable(*context_.map, robot_m, 0.5 * context_.robot.size_m, census_scratch_,
                           census_options);
  // The closing may only end a run where what it cut off is dark, space no ray has entered (the
  // inside of a solid, the outside of a tunnel); where the camera has seen into it (a passage
  // whose mouth narrowed), the open census has the say.
  const bool dark = static_cast<double>(census.sealed_free) <=
                    params_.census_dark_fraction * static_cast<double>(census.sealed);
  CensusEstimate est;
  est.closed = dark && census.knownFraction() > census.openKnownFraction();
  est.known_fraction = est.closed ? census.knownFraction() : census.openKnownFraction();
  return est;
}

double DepPlanner::historyWindow() const {
  double window = 0.0;
  if (params_.slow_known_fraction > 0.0) window = params_.slow_window_s;
  if (params_.reveal_known_fraction > 0.0) window = std::max(window, params_.reveal_window_s);
  return window;
}

std::optional<std::int64_t> DepPlanner::recentGrowth(double now_s, double window_s) const {
  const double from = now_s - window_s;
  // The newest entry at or before the window's start.
  auto it = std::upper_bound(known_history_.begin(), known_history_.end(), from,
                             [](double t, const auto& e) { return t < e.first; });
  if (it == known_history_.begin()) return std::nullopt;
  return context_.map->knownCount() - std::prev(it)->second;
}

std::optional<PlanningResult> DepPlanner::censusStop(const ReachableCensus& census,
                                                     const CensusEstimate& estimate,
                                                     double now_s) const {
  if (!census.valid) return std::nullopt;
  const double known = estimate.known_fraction;
  const double region = static_cast<double>(estimate.closed ? census.region : census.open_region);
  // Every rule's message starts with the estimate and the bar it reached.
  const auto complete = [&](double bar, const char* why) {
    char head[120];
    std::snprintf(head, sizeof(head),
                  "%.1f %% of the reachable space is known (at least %.1f %%%s)", 100.0 * known,
                  100.0 * bar, estimate.closed ? ", unseen gaps in surfaces closed" : "");
    PlanningResult r;
    r.status = PlanningStatus::kComplete;
    r.message = std::string(head) + why;
    return r;
  };
  char why[160];
  if (params_.complete_known_fraction > 0.0 && known >= params_.complete_known_fraction) {
    std::snprintf(why, sizeof(why), "; %lld voxels left",
                  static_cast<long long>(estimate.closed ? census.unknown : census.open_unknown));
    return complete(params_.complete_known_fraction, why);
  }
  if (params_.slow_known_fraction > 0.0 && known >= params_.slow_known_fraction) {
    const std::optional<std::int64_t> grown = recentGrowth(now_s, params_.slow_window_s);
    if (grown && static_cast<double>(*grown) < params_.slow_growth * region) {
      std::snprintf(why, sizeof(why),
                    " and the map grew by %lld voxels in the last %.0f s (less than %.2f %% of the "
                    "region)",
                    static_cast<long long>(*grown), params_.slow_window_s,
                    100.0 * params_.slow_growth);
      return complete(params_.slow_known_fraction, why);
    }
  }
  if (params_.reveal_known_fraction > 0.0 && known >= params_.reveal_known_fraction) {
    const std::optional<std::int64_t> grown = recentGrowth(now_s, params_.reveal_window_s);
    if (grown && static_cast<double>(*grown) >= params_.reveal_growth * region &&
        static_cast<double>(*grown) <= params_.reveal_growth_max * region) {
      std::snprintf(
          why, sizeof(why),
          " just after the map grew by %lld voxels in %.0f s (%.2f-%.2f %% of the region)",
          static_cast<long long>(*grown), params_.reveal_window_s, 100.0 * params_.reveal_growth,
          100.0 * params_.reveal_growth_max);
      return complete(params_.reveal_known_fraction, why);
    }
  }
  return std::nullopt;
}

PlanningResult DepPlanner::checkComplete(const PlanningRequest& request) {
  if (!ready_) throw std::logic_error("DepPlanner::checkComplete before setup()");
  if (params_.complete_known_fraction <= 0.0 ||
      !context_.map->bounds().contains(request.current.position_m)) {
    return {};
  }
  ReachableCensus census;
  const CensusEstimate est = takeCensus(request.current.position_m, census);
  std::optional<PlanningResult> done = censusStop(census, est, request.time_s);
  PlanningResult r = done ? *done : PlanningResult{};
  if (done) r.message += ", in flight";
  if (census.valid) {
    r.stats = {{"known_voxels", static_cast<double>(context_.map->knownCount())},
               {"region", static_cast<double>(census.region)},
               {"region_unknown", static_cast<double>(census.unknown)},
               {"open_region", static_cast<double>(census.open_region)},
               {"open_region_unknown", static_cast<double>(census.open_unknown)},
               {"sealed", static_cast<double>(census.sealed)},
               {"sealed_free", static_cast<double>(census.sealed_free)}};
  }
  return r;
}

PlanningResult DepPlanner::explore(const PlanningRequest& request,
                                   const TerminationCondition& stop) {
  PlanningResult r;
  if (!context_.map->bounds().contains(request.current.position_m)) {
    r.status = PlanningStatus::kInvalidStart;
    r.message = "the robot is outside the exploration bounds";
    return r;
  }
  // The low-yield rule: judge the last trajectory once the robot has reached its goal (one cut
  // short by people or by a failed check proves nothing).
  const std::int64_t known = context_.map->knownCount();
  const bool reached_goal = reachedOutingGoal(request.current.position_m);
  if (reached_goal) {
    const auto revealed = static_cast<double>(known - outing_.known);
    stats_.judged = true;
    stats_.outing_gain = outing_.gain;
    stats_.outing_revealed = revealed;
    const bool low = revealed < params_.low_yield_ratio * outing_.gain &&
                     revealed < params_.low_yield_fraction * static_cast<double>(outing_.known);
    if (low) {
      ++low_yield_goals_;
      stats_.low_yield = true;
      const std::vector<double> none(static_cast<std::size_t>(gain_->yawBins()), 0.0);
      for (const Neighbor& nb :
           roadmap_.index().radius(outing_.goal_m, params_.low_yield_radius_m + 1e-9)) {
        auto& z = zeroed_[static_cast<std::size_t>(nb.id)];
        if (z) continue;
        roadmap_.setGain(nb.id, none, 0.0, request.time_s);
        z = 1;
        ++stats_.zeroed;
      }
    }
    outing_.active = false;
  }
  // What the map says is left. Most of a run's last per cent comes in long trips for a few
  // voxels each; when the map says little is left, stop rather than fly them.
  const ReachableCensus& census = stats_.census;
  const CensusEstimate est = takeCensus(request.current.position_m, stats_.census);
  const double estimate = est.known_fraction;
  if (std::optional<PlanningResult> done = censusStop(census, est, request.time_s)) return *done;
  // 1. Roadmap.
  std::vector<NodeId> added;
  stats_.new_nodes = grow(request.current.position_m, stop, added);
  stats_.new_edges = connect(added);
  // Only iterations after a trajectory flown to its goal count towards termination: hovering
  // while people pass, escapes and trajectories cut short cannot show that nothing is left (a
  // uav_corridor run held at its start by crossing people ended `complete` at 14 % coverage).
  if (!added.empty()) {
    iterations_without_new_nodes_ = 0;
  } else if (flew_since_last_plan_ && reached_goal) {
    ++iterations_without_new_nodes_;
  }
  flew_since_last_plan_ = false;
  if (stop()) {
    r.status = PlanningStatus::kTimeout;
    r.message = "stopped while sampling";
    return r;
  }
  // 2. One search from the robot serves every candidate; 3. gains of the reachable nodes. If
  // nothing worth a trip is reachable with the safety margin, search again with the bare robot
  // box (a narrow door the margin closes), rather than give up on what lies behind it.
  const auto reachableMaxGain = [&](const ShortestPathTree& t) {
    double best = 0.0;
    for (const RoadmapNode& n : roadmap_.nodes()) {
      if (t.reachable(n.id) && n.gain > best && goalAllowed(n.id)) best = n.gain;
    }
    return best;
  };
  // Where the gain rule would end the run, smaller goals may be worth a trip (below).
  const bool smaller_goals = census.valid && estimate >= params_.unseen_known_min &&
                             estimate < params_.unseen_known_max &&
                             census.openKnownFraction() >= estimate - params_.unseen_open_gap;
  const double lowest_floor =
      smaller_goals ? params_.unseen_goal_factor * params_.min_goal_gain : params_.min_goal_gain;
  ShortestPathTree tree = search(request, false);
  double max_gain = 0.0;
  if (tree.size() != 0) {
    updateGains(tree, request.time_s, stop);
    max_gain = reachableMaxGain(tree);
  }
  if (max_gain < params_.min_goal_gain) {
    ShortestPathTree tight = search(request, true);
    if (tight.size() != 0 && bridge(tight) > 0) tight = search(request, true);
    if (tight.size() != 0) {
      updateGains(tight, request.time_s, stop);
      // Islands are what no edge joins, not what people cut off for now.
      if (params_.link_islands && reachableMaxGain(tight) < params_.min_goal_gain &&
          linkIslands(search(request, true, false), request.current.position_m, request.time_s,
                      lowest_floor) > 0) {
        tight = search(request, true);
        updateGains(tight, request.time_s, stop);
      }
      const double tight_gain = reachableMaxGain(tight);
      if (tight_gain > max_gain || tree.size() == 0) {
        tree = std::move(tight);
        max_gain = tight_gain;
        stats_.tight = true;
      }
    }
  } else if (params_.tight_gain_factor > 0.0) {
    // A margin goal is at hand; a much bigger one may lie behind a door only the bare box passes.
    ShortestPathTree tight = search(request, true);
    if (tight.size() != 0) {
      updateGains(tight, request.time_s, stop);
      const double tight_gain = reachableMaxGain(tight);
      if (tight_gain > params_.tight_gain_factor * max_gain) {
        tree = std::move(tight);
        max_gain = tight_gain;
        stats_.tight = true;
      }
    }
  }
  const bool moving = context_.obstacles != nullptr && !context_.obstacles->obstacles().empty();
  if (max_gain < params_.min_goal_gain && moving) {
    // Moving obstacles never end an exploration: if the goals are only cut off by them, wait.
    const ShortestPathTree unblocked = search(request, true, false);
    if (unblocked.size() != 0 && reachableMaxGain(unblocked) >= params_.min_goal_gain) {
      if (std::optional<PlanningResult> look = lookAtUnseen(request)) return *look;
      r.status = PlanningStatus::kNoSafePath;
      r.message = "the goals are cut off by moving obstacles";
      return r;
    }
  }
  if (tree.size() == 0) {
    // The limit is stepOff's; checked first here only to skip the search.
    if (roadmap_.nodeCount() != 0 && unsticks_ < kMaxUnsticks &&
        sources(request.current.position_m, request.time_s, true, false).empty()) {
      if (std::optional<PlanningResult> step =
              stepOff(request, "stepped off a spot no roadmap node can be reached from"))
        return *step;
    }
    r.status =
        roadmap_.nodeCount() == 0 ? PlanningStatus::kNoProgress : PlanningStatus::kNoSafePath;
    r.message = "no roadmap node can be reached from the robot";
    return r;
  }
  for (const RoadmapNode& n : roadmap_.nodes()) stats_.reachable += tree.reachable(n.id) ? 1 : 0;
  stats_.max_gain = max_gain;
  // The gain rule would end the run; if both censuses say a tenth of the reachable space is still
  // unseen, smaller goals are worth a trip (a passage seen end-on promises little to any node).
  // The estimate is the one the stop reads.
  goal_floor_ = params_.min_goal_gain;
  if (max_gain < params_.min_goal_gain && smaller_goals) {
    goal_floor_ = lowest_floor;
    // The update rule refreshes stale gains only down to min_goal_gain; refresh the rest that
    // may now be goals, so that none is chosen on an old gain.
    for (const RoadmapNode& n : roadmap_.nodes()) {
      if (tree.reachable(n.id) && n.needs_update && !zeroed(n.id) && n.gain >= goal_floor_)
        evaluate(n.id, request.time_s);
    }
    max_gain = reachableMaxGain(tree);
    stats_.max_gain = max_gain;
    stats_.unseen_goals = max_gain >= goal_floor_;
  }
  if (max_gain < goal_floor_) {
    r.status = PlanningStatus::kComplete;
    r.message = goal_floor_ < params_.min_goal_gain
                    ? "no reachable node has a gain of at least unseen_goal_factor * "
                      "min_goal_gain (the census says much is unseen)"
                    : "no reachable node has a gain of at least min_goal_gain";
    return r;
  }
  if (iterations_without_new_nodes_ >= params_.termination_iterations) {
    r.status = PlanningStatus::kComplete;
    r.message =
        "no new roadmap node for " + std::to_string(iterations_without_new_nodes_) + " iterations";
    return r;
  }
  // 4. Candidates (Eq. 2) and their scores (Eq. 3).
  const double threshold = std::max(params_.lambda0 * max_gain, goal_floor_);
  std::vector<Candidate> candidates;
  last_candidates_.clear();
  // Goals on hold only when nothing else is left.
  const std::vector<char> held = heldNodes(request.time_s);
  const auto collect = [&](bool skip_held) {
    for (const RoadmapNode& n : roadmap_.nodes()) {
      if (!tree.reachable(n.id) || n.gain < threshold || !goalAllowed(n.id)) continue;
      if (skip_held && held[static_cast<std::size_t>(n.id)]) {
        ++stats_.held_goals;
        continue;
      }
      last_candidates_.push_back(n.id);
      candidates.push_back(makeCandidate(tree, n.id, request.current));
    }
  };
  collect(!held.empty());
  if (candidates.empty() && stats_.held_goals > 0) collect(false);
  stats_.candidates = static_cast<int>(candidates.size());
  rank(candidates);
  // Intermediate nodes may carry stale gains; refresh those of the best few paths and re-score.
  const std::size_t top =
      std::min<std::size_t>(candidates.size(), static_cast<std::size_t>(params_.rescore_top));
  bool refreshed = false;
  for (std::size_t i = 0; i < top; ++i) {
    for (NodeId id : candidates[i].nodes) {
      const RoadmapNode& n = roadmap_.node(id);
      if (n.needs_update && !zeroed_[static_cast<std::size_t>(id)]) {
        evaluate(id, request.time_s);
        refreshed = true;
      }
    }
  }
  if (refreshed) {
    for (std::size_t i = 0; i < top; ++i)
      candidates[i] = makeCandidate(tree, candidates[i].goal, request.current);
    rank(candidates);
  }
  for (Candidate& c : candidates) {
    if (c.gain <= 0.0) continue;
    if (threatened(c.waypoints, request)) continue;
    return finish(request, std::move(c));
  }
  if (context_.obstacles != nullptr && !context_.obstacles->obstacles().empty())
    return evade(request, tree);
  if (!candidates.empty()) {
    // Goals are left but every way there fails the check of the flown profile, typically where it
    // blends a corner next to a voxel not known free: fly the best path up to its last waypoint
    // before the failure. The vehicle stops there, and from rest it takes the corner on the
    // polyline (or sees the voxel in the meantime).
    Candidate& best = candidates.front();
    for (std::size_t n = best.waypoints.size() - 1; n >= 2; --n) {
      std::vector<Pose> prefix(best.waypoints.begin(),
                               best.waypoints.begin() + static_cast<std::ptrdiff_t>(n));
      if (threatened(prefix, request)) continue;
      best.waypoints = std::move(prefix);
      context_.log.debug("dep: flying the best path up to waypoint " + std::to_string(n - 1) +
                         " of " + std::to_string(candidates.front().waypoints.size() - 1));
      return finish(request, std::move(best), false);
    }
    // Every path fails from its very start: the robot stands in a pocket where even the first
    // centimetres graze a voxel not known free (the start connections check only the centre line
    // near the robot, the flown profile the whole box). Planning again from the same spot fails
    // the same way, so step to where the box is clear.
    if (std::optional<PlanningResult> step =
            stepOff(request, "stepped off a spot every candidate path's flown profile fails from"))
      return *step;
    r.status = PlanningStatus::kNoSafePath;
    r.message = "every candidate path's flown profile leaves known free space";
    return r;
  }
  r.status = PlanningStatus::kComplete;
  r.message = "no goal candidate";
  return r;
}

// --- Replanning around moving obstacles ---

bool DepPlanner::reachedOutingGoal(const Vec3& robot_m) const {
  return outing_.active && (robot_m - outing_.goal_m).norm() < 0.3;
}

void DepPlanner::recordCut(const PlanningRequest& request) {
  // A replan while a goal's trajectory is flown, short of the goal, cuts it short.
  if (params_.hold_cuts <= 0 || !outing_.active || reachedOutingGoal(request.current.position_m))
    return;
  const double now = request.time_s;
  std::erase_if(cuts_, [&](const GoalMark& c) { return c.time_s < now - params_.hold_window_s; });
  std::erase_if(holds_, [&](const GoalMark& h) { return h.time_s <= now; });
  cuts_.push_back({outing_.goal_m, now});
  const auto near = [&](const GoalMark& c) {
    return (c.goal_m - outing_.goal_m).norm() <= params_.hold_radius_m;
  };
  if (std::count_if(cuts_.begin(), cuts_.end(), near) < params_.hold_cuts) return;
  holds_.push_back({outing_.goal_m, now + params_.hold_s});
  std::erase_if(cuts_, near);
  char line[160];
  std::snprintf(line, sizeof(line), "dep: goal (%.2f, %.2f, %.2f) on hold until %.1f s",
                outing_.goal_m.x(), outing_.goal_m.y(), outing_.goal_m.z(), now + params_.hold_s);
  context_.log.debug(line);
}

std::vector<char> DepPlanner::heldNodes(double now_s) const {
  std::vector<char> held;
  for (const GoalMark& h : holds_) {
    if (h.time_s <= now_s) continue;
    if (held.empty()) held.assign(roadmap_.nodeCount(), 0);
    for (const Neighbor& nb : roadmap_.index().radius(h.goal_m, params_.hold_radius_m))
      held[static_cast<std::size_t>(nb.id)] = 1;
  }
  return held;
}

PlanningResult DepPlanner::replan(const PlanningRequest& request) {
  // No sampling and no gain update: the existing roadmap and gains, a stricter lambda (fewer
  // candidates), and every path checked against the predicted obstacle motion.
  ShortestPathTree tree = search(request, false);
  if (tree.size() == 0) tree = search(request, true);
  PlanningResult r;
  // Every way from the robot is threatened: flee (evade() searches the static map).
  if (tree.size() == 0) return evade(request, tree);
  std::vector<Candidate> candidates;
  // Goals on hold only when nothing else is left; the others set the threshold without them.
  const std::vector<char> held = heldNodes(request.time_s);
  const auto collect = [&](bool skip_held) {
    std::vector<NodeId> goals;
    double max_gain = 0.0;
    for (const RoadmapNode& n : roadmap_.nodes()) {
      if (!tree.reachable(n.id) || !goalAllowed(n.id)) continue;
      if (skip_held && held[static_cast<std::size_t>(n.id)]) {
        ++stats_.held_goals;
        continue;
      }
      goals.push_back(n.id);
      max_gain = std::max(max_gain, n.gain);
    }
    if (max_gain < goal_floor_) return;
    const double threshold = std::max(params_.lambda_replan * max_gain, goal_floor_);
    for (NodeId id : goals) {
      if (roadmap_.node(id).gain >= threshold)
        candidates.push_back(makeCandidate(tree, id, request.current));
    }
  };
  collect(!held.empty());
  if (candidates.empty() && stats_.held_goals > 0) collect(false);
  stats_.candidates = static_cast<int>(candidates.size());
  rank(candidates);
  for (Candidate& c : candidates) {
    if (threatened(c.waypoints, request)) continue;
    return finish(request, std::move(c));
  }
  return evade(request, tree);
}

DepPlanner::EscapeScore DepPlanner::escapeScore(const std::vector<Pose>& waypoints,
                                                const PlanningRequest& request) const {
  // Two measures of the profile the vehicle would fly, over the threat horizon:
  // - penalty: how deep it comes into the zone of width `safe` around where each obstacle may
  //   be, squared and integrated [m^2 s]. People walk straight lines, faster than the drone
  //   flies, and a young track's speed is often underestimated: at time t the obstacle's box may
  //   be anywhere along its heading between (1 - spread) and max((1 + spread), top) times its
  //   speed estimate times t. Out of that lane is a sidestep; along it the person catches up.
  // - clearance: the gap to the nearest predicted box (grown with uncertainty, capped at 1 m)
  //   integrated [m s], to rank options that all keep out of the lanes.
  // Both are +infinity / -infinity if the profile leaves free space with the safety margin (an
  // escape may fly where the camera does not look).
  EscapeScore score;
  const Vec3 start = request.current.position_m;
  const TrajectoryProfile profile = flownProfile(context_, params_.motion, request, waypoints);
  const Vec3 bare = context_.collision->halfExtent_m();
  const Vec3 half = bare + params_.threat.marginVector();
  const double safe = params_.threat.margin_m + params_.evade.safe_gap_m;
  const double safe_above = params_.threat.vertical_margin_m + params_.evade.vertical_gap_m;
  // The vertical depth is scaled to the sideways zone so that touching counts the same both ways.
  const double v_scale = safe / safe_above;
  const double now = request.time_s;
  const double dt = params_.threat.step_s;
  const bool start_free = tight_->isFree(start);
  constexpr double kLaneStep_m = 0.2;      // spacing of the boxes sampled along a lane
  constexpr double kStationary_mps = 0.2;  // below this a track is taken to stand still
  for (double t = 0.0; t <= params_.threat.horizon_s + 1e-9; t += dt) {
    const Vec3 p = profile.sample(t).position_m;
    // Near the start the bare box: the robot may stand closer to a surface than the margin.
    const bool near_start = (p - start).norm() < 0.3;
    if (near_start ? (start_free && !tight_->isFree(p)) : !context_.collision->isFree(p)) {
      score.penalty = kInf;
      score.clearance = -kInf;
      return score;
    }
    const Aabb robot{p - half, p + half};
    const Aabb body{p - bare, p + bare};
    double gap_now = 1.0;
    double depth = 0.0;
    for (const TrackedObstacle& o : context_.obstacles->obstacles()) {
      gap_now = std::min(gap_now, robot.distance(context_.obstacles->predictBox(o, now + t)));
      if (o.ghost) {
        // Anywhere on its interval: the nearest point of it counts.
        const Eigen::Vector2d sep = ghostSeparation(o, body, now + t);
        if (sep.x() < safe) {
          depth = std::max(depth, std::min(safe - sep.x(), (safe_above - sep.y()) * v_scale));
        }
        continue;
      }
      const double tau = std::max(0.0, now + t - o.stamp_s);
      const double speed = o.velocity_mps.head<2>().norm();
      Vec3 heading = Vec3::Zero();
      double lo = 0.0;
      double hi = 0.0;
      if (speed >= kStationary_mps) {
        heading = o.velocity_mps / speed;
        lo = (1.0 - params_.evade.speed_spread) * speed * tau;
        hi =
            std::max((1.0 + params_.evade.speed_spread) * speed, params_.evade.top_speed_mps) * tau;
      }
      const int n = 1 + static_cast<int>(std::ceil((hi - lo) / kLaneStep_m));
      for (int k = 0; k < n; ++k) {
        const double along = n == 1 ? lo : lo + (hi - lo) * k / (n - 1);
        const Vec3 c = o.position_m + heading * along;
        const Vec3 sep = separation(body, Aabb{c - o.half_extent_m, c + o.half_extent_m});
        if (sep.x() >= safe || sep.y() >= safe) continue;  // out of the zone sideways
        // Out of the zone sideways or over (under) it: the shallower way out counts.
        depth = std::max(
            depth, std::min(safe - std::hypot(sep.x(), sep.y()), (safe_above - sep.z()) * v_scale));
      }
    }
    depth = std::max(0.0, depth);
    score.penalty += depth * depth * dt;
    score.clearance += gap_now * dt;
  }
  return score;
}

PlanningResult DepPlanner::evade(const PlanningRequest& request, const ShortestPathTree&) {
  // No goal is safe. Best effort, because hovering in a person's way is the worst answer: fly to
  // the nearby node or the short straight hop that keeps out of the obstacles' way best (see
  // escapeScore): the least penalty, then the most clearance. It must beat staying put by
  // 0.01 m^2 s of penalty, or else by 0.1 m s of clearance. Paths are searched on the static map
  // here: the dynamic edge filter would also cut off the ways out.
  PlanningResult r;
  r.status = PlanningStatus::kNoSafePath;
  r.message = "no path keeps clear of the moving obstacles better than hovering";
  if (context_.obstacles == nullptr || context_.obstacles->obstacles().empty()) return r;
  ShortestPathTree tree = search(request, false, false);
  if (tree.size() == 0) tree = search(request, true, false);
  const EscapeScore hover = escapeScore({request.current}, request);
  EscapeScore best_score = hover;
  std::optional<Candidate> best;
  const auto better = [](const EscapeScore& a, const EscapeScore& b, double clearance_step) {
    constexpr double kPenaltyTol = 0.01;  // [m^2 s]: 0.1 m into a lane for a second
    if (a.penalty < b.penalty - kPenaltyTol) return true;
    if (a.penalty > b.penalty + kPenaltyTol) return false;
    return a.clearance > b.clearance + clearance_step;
  };
  const auto consider = [&](Candidate c) {
    const EscapeScore s = escapeScore(c.waypoints, request);
    if (better(s, best_score, 1e-6)) {
      best_score = s;
      best = std::move(c);
    }
  };
  for (const RoadmapNode& n : roadmap_.nodes()) {
    const double d = tree.distance_m(n.id);
    if (!(d <= params_.evade_radius_m)) continue;
    consider(makeCandidate(tree, n.id, request.current));
  }
  // Straight escapes that need no roadmap (the robot may be where no edge starts): short hops
  // in the 26 grid directions whose whole sweep is known free with the safety margin (no trusted
  // start, no bare box: a hop may fly sideways, where the camera does not look).
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const Vec3 dir = Vec3(dx, dy, dz).normalized();
        for (const double hop_m : {0.6, 1.2}) {
          const Vec3 target = request.current.position_m + hop_m * dir;
          if (!context_.map->bounds().contains(target) ||
              !context_.collision->segmentFree(request.current.position_m, target))
            continue;
          Candidate c;
          c.waypoints = {request.current, {target, request.current.yaw_rad}};
          consider(std::move(c));
        }
      }
    }
  }
  char line[260];
  const Vec3 to = best ? best->waypoints.back().position_m : request.current.position_m;
  std::snprintf(line, sizeof(line),
                "dep: evade: hover penalty %.3f m^2 s, clearance %.2f m s; best %.3f, %.2f (%s to "
                "(%.2f, %.2f, %.2f), %zu waypoints)",
                hover.penalty, hover.clearance, best_score.penalty, best_score.clearance,
                best ? "fly" : "hover", to.x(), to.y(), to.z(), best ? best->waypoints.size() : 0);
  context_.log.debug(line);
  if (!best || !better(best_score, hover, 0.1)) {
    if (std::optional<PlanningResult> look = lookAtUnseen(request)) return *look;
    return r;
  }
  PlanningRequest no_refine = request;
  no_refine.replan = true;
  PlanningResult out = finish(no_refine, std::move(*best), false);
  out.message = "evading moving obstacles";
  out.stats.emplace_back("evade", 1.0);
  out.stats.emplace_back("evade_penalty", best_score.penalty);
  out.stats.emplace_back("evade_clearance_ms", best_score.clearance);
  return out;
}

std::optional<PlanningResult> DepPlanner::lookAtUnseen(const PlanningRequest& request) const {
  // Hovering is the answer, and what holds the robot is often a ghost: a person lost from view
  // who may be anywhere on an interval of their lane. Facing it lets the camera cut the interval
  // where it sees the lane clear, or find the person and track them, instead of waiting blind.
  const double range = params_.evade.look_range_m;
  if (!(range > 0.0) || context_.obstacles == nullptr) return std::nullopt;
  constexpr double kObservedWithin_s = 0.15;  // a track stamped this recently is in view
  const double now = request.time_s;
  const Vec3& here = request.current.position_m;
  std::optional<Vec3> target;
  double nearest = range;
  for (const TrackedObstacle& o : context_.obstacles->obstacles()) {
    Vec3 p;
    if (o.ghost) {
      const auto [a, b] = ghostSpanAt(o, now);
      p = xyNearestOnSegment(here, a, b);
    } else if (now - o.stamp_s <= kObservedWithin_s) {
      continue;
    } else {
      p = context_.obstacles->predictBox(o, now).center();
    }
    const double d = (p - here).head<2>().norm();
    if (d < nearest) {
      nearest = d;
      target = p;
    }
  }
  if (!target || nearest < 1e-3) return std::nullopt;
  const Vec3 to = *target - here;
  const double yaw = std::atan2(to.y(), to.x());
  // Within this of the camera's axis the obstacle is in view already: half the field of view,
  // less 15 degrees for half a body's width and the lane around the point.
  const double in_view_rad =
      std::max(0.0, 0.5 * context_.sensor.hfov_deg - 15.0) * std::numbers::pi / 180.0;
  if (std::abs(wrapAngle(yaw - request.current.yaw_rad)) <= in_view_rad) return std::nullopt;
  PlanningResult r;
  r.status = PlanningStatus::kTrajectory;
  const Pose turned{here, yaw};
  r.trajectory.waypoints = {request.current, turned};
  r.trajectory.expected_time_s =
      estimateTrajectoryTime_s(request.current, {turned}, context_.robot, params_.motion);
  r.message = "looking at a moving obstacle out of view";
  r.stats.emplace_back("look", 1.0);
  char line[160];
  std::snprintf(line, sizeof(line), "dep: look: turning to (%.2f, %.2f), %.2f m away", target->x(),
                target->y(), nearest);
  context_.log.debug(line);
  return r;
}

void DepPlanner::plannerData(PlannerData& data) const {
  data = {};
  for (const RoadmapNode& n : roadmap_.nodes()) data.nodes.push_back({n.position_m, n.gain});
  for (const RoadmapNode& n : roadmap_.nodes()) {
    for (const RoadmapEdge& e : roadmap_.neighbours(n.id)) {
      if (n.id < e.to)
        data.edges.emplace_back(static_cast<std::size_t>(n.id), static_cast<std::size_t>(e.to));
    }
  }
  for (NodeId id : last_candidates_) data.candidates.push_back(static_cast<std::size_t>(id));
  for (const Vec3& p : last_path_m_) data.last_path.push_back({p, 0.0});
  data.last_unrefined_path = last_unrefined_;
}

}  // namespace dep
