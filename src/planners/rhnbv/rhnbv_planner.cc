#include "dep/planners/rhnbv/rhnbv_planner.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "../param_fields.h"
#include "../receding_horizon.h"
#include "dep/core/config_error.h"
#include "dep/map/occupancy_map.h"
#include "dep/planners/motion_checks.h"
#include "dep/planning/nearest_neighbors.h"

namespace dep {
namespace {

void visit(RhNbvParams& p, const detail::ParamFields& f) {
  f.real("extension_range_m", p.extension_range_m);
  f.integer("initial_iterations", p.initial_iterations);
  f.integer("cutoff_iterations", p.cutoff_iterations);
  f.real("degressive_coeff", p.degressive_coeff);
  f.real("gain_range_m", p.gain_range_m);
  f.real("zero_gain", p.zero_gain);
  f.real("overshoot_m", p.overshoot_m);
  f.integer("yaw_bins", p.yaw_bins);
  f.integer("max_failed_samples_per_node", p.max_failed_samples_per_node);
  detail::visitMotionAndThreat(f, p.motion, p.threat);
}

}  // namespace

void RhNbvParams::validate(const std::string& prefix) const {
  const std::string f = prefix + ".";
  requireInRange(extension_range_m, 0.05, 20.0, f + "extension_range_m");
  detail::requireIntInRange(initial_iterations, 1, 100000, f + "initial_iterations");
  detail::requireIntInRange(cutoff_iterations, 1, 1000000, f + "cutoff_iterations");
  if (cutoff_iterations < initial_iterations) {
    throw ConfigError(f + "cutoff_iterations", "must be at least initial_iterations (" +
                                                   std::to_string(initial_iterations) + ")");
  }
  requireInRange(degressive_coeff, 0.0, 100.0, f + "degressive_coeff");
  requireInRange(gain_range_m, 0.05, 20.0, f + "gain_range_m");
  requireFinite(zero_gain, f + "zero_gain");
  requireInRange(overshoot_m, 0.0, 10.0, f + "overshoot_m");
  detail::requireIntInRange(yaw_bins, 1, 360, f + "yaw_bins");
  detail::requireIntInRange(max_failed_samples_per_node, 1, 100000000,
                            f + "max_failed_samples_per_node");
  motion.validate(f + "motion");
  threat.validate(f + "threat");
}

RhNbvParams RhNbvParams::fromParams(const ParamSet& params) {
  return detail::readParams<RhNbvParams>(params, "rhnbv", visit);
}

ParamSet RhNbvParams::toParams() const { return detail::writeParams(*this, visit); }

RhNbvPlanner::RhNbvPlanner(const RhNbvParams& params) : params_(params) {
  params_.validate("rhnbv");
}

void RhNbvPlanner::setup(const PlanningContext& context) {
  if (context.map == nullptr || context.collision == nullptr || context.rng == nullptr) {
    throw std::invalid_argument("RhNbvPlanner::setup: the context needs a map, a checker, an rng");
  }
  clear();
  context_ = context;
  gain_ = unknownVolumeGain(context, params_.gain_range_m, params_.yaw_bins);
  tight_ = bareBoxChecker(context);
  ready_ = true;
}

void RhNbvPlanner::clear() {
  ready_ = false;
  gain_.reset();
  tight_.reset();
  tree_.clear();
  kept_branch_.clear();
  previous_roots_.clear();
  last_path_.clear();
}

PlannerSpecs RhNbvPlanner::specs() const {
  PlannerSpecs s;
  s.handles_dynamic_obstacles = true;
  return s;
}

void RhNbvPlanner::plannerData(PlannerData& data) const {
  data = {};
  for (std::size_t i = 0; i < tree_.size(); ++i) {
    data.nodes.push_back({tree_[i].pose.position_m, tree_[i].score});
    if (tree_[i].parent >= 0) data.edges.emplace_back(static_cast<std::size_t>(tree_[i].parent), i);
  }
  data.last_path = last_path_;
}

bool RhNbvPlanner::addNode(const Vec3& target, double yaw, std::vector<Node>& tree,
                           NearestNeighbors& nn, int& best) const {
  const auto near = nn.nearest(target);
  if (!near) return false;
  const Node& parent = tree[near->id];
  Vec3 dir = target - parent.pose.position_m;
  const double d = dir.norm();
  if (d < 1e-6) return false;
  dir /= d;
  const Vec3 p = parent.pose.position_m + dir * std::min(d, params_.extension_range_m);
  // The edge, extended by the overshoot, must be known free for the robot box (from the robot
  // itself, with the shared start rule: the camera never sees straight above or below it).
  const Vec3 end = p + dir * params_.overshoot_m;
  if (near->id == 0 ? !startSegmentFree(*context_.collision, parent.pose.position_m, end,
                                        startTrust_m(*context_.collision))
                    : !context_.collision->segmentFree(parent.pose.position_m, end)) {
    return false;
  }
  Node n;
  n.pose = {p, wrapAngle(yaw)};
  n.parent = static_cast<int>(near->id);
  n.distance_m = parent.distance_m + (p - parent.pose.position_m).norm();
  const double voxel_m3 = std::pow(context_.map->resolution(), 3);
  n.gain = interpolateYawGain(gain_->evaluate(p).yaw_gains, n.pose.yaw_rad) * voxel_m3;
  n.score = parent.score + n.gain * std::exp(-params_.degressive_coeff * n.distance_m);
  const int id = static_cast<int>(tree.size());
  tree.push_back(n);
  nn.add(static_cast<PointId>(id), p);
  if (n.score > (best >= 0 ? tree[static_cast<std::size_t>(best)].score : params_.zero_gain)) {
    best = id;
  }
  return true;
}

PlanningResult RhNbvPlanner::plan(const PlanningRequest& request,
                                  const TerminationCondition& stop) {
  PlanningResult result;
  if (!ready_) {
    result.status = PlanningStatus::kInvalidStart;
    result.message = "rhnbv: setup() was not called";
    return result;
  }
  Rng& rng = *context_.rng;
  const Pose root = request.current;
  std::vector<Node> tree;
  KdTreeNeighbors nn;
  Node r;
  r.pose = root;
  r.score = params_.zero_gain;
  tree.push_back(r);
  nn.add(0, root.position_m);
  int best = -1;
  int counter = 0;
  // The last best branch beyond its first edge, re-inserted with its yaws (gains recomputed).
  for (const Pose& p : kept_branch_) {
    if (addNode(p.position_m, p.yaw_rad, tree, nn, best)) ++counter;
  }

  const Aabb& b = context_.bounds;
  const double radius = (b.max - b.min).norm();
  const Vec3 half = 0.5 * context_.robot.size_m;
  const Aabb inner{b.min + half, b.max - half};
  long failed = 0;
  bool gave_up = false;
  while (best < 0 || !(tree[static_cast<std::size_t>(best)].score > params_.zero_gain) ||
         counter < params_.initial_iterations) {
    if (counter > params_.cutoff_iterations) {
      gave_up = true;
      break;
    }
    if (stop()) {
      tree_ = std::move(tree);
      result.status = PlanningStatus::kTimeout;
      result.message = "rhnbv: stopped while growing the tree";
      return result;
    }
    if (failed > static_cast<long>(params_.max_failed_samples_per_node) * (counter + 1)) {
      // The code's getPathBackToPrevious: no room to grow here, go back where the last plan was.
      tree_ = std::move(tree);
      while (!previous_roots_.empty() && (previous_roots_.back() - root.position_m).norm() < 0.1) {
        previous_roots_.pop_back();
      }
      if (previous_roots_.empty()) {
        result.status = PlanningStatus::kNoProgress;
        result.message = "rhnbv: the tree cannot grow and there is no previous root";
        return result;
      }
      const Vec3 back = previous_roots_.back();
      previous_roots_.pop_back();
      const std::vector<Pose> poses = travelPoses(root, {root.position_m, back});
      const auto profile =
          safeFlownProfile(context_, *tight_, params_.motion, params_.threat, request, poses);
      if (!profile) {
        result.status = PlanningStatus::kNoSafePath;
        result.message = "rhnbv: the way back to the previous root is not safe";
        return result;
      }
      kept_branch_.clear();
      last_path_ = poses;
      result.status = PlanningStatus::kTrajectory;
      result.trajectory.waypoints = poses;
      result.trajectory.expected_time_s = profile->duration_s();
      result.message = "rhnbv: back to the previous root";
      return result;
    }
    // Uniform in the sphere and inside the shrunk bounds (drawn again until it is, as the
    // code does: such draws are not failed samples).
    Vec3 s;
    do {
      do {
        s = Vec3(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
      } while (s.squaredNorm() > 1.0);
      s = root.position_m + radius * s;
    } while (!inner.contains(s));
    const double yaw = rng.uniform(-std::numbers::pi, std::numbers::pi);
    if (addNode(s, yaw, tree, nn, best)) {
      ++counter;
    } else {
      ++failed;
    }
  }
  result.stats.emplace_back("tree_nodes", static_cast<double>(tree.size()));
  result.stats.emplace_back("failed_samples", static_cast<double>(failed));
  if (gave_up) {
    tree_ = std::move(tree);
    kept_branch_.clear();
    result.status = request.replan ? PlanningStatus::kNoSafePath : PlanningStatus::kComplete;
    result.message = "rhnbv: no gain found within the cut-off";
    return result;
  }
  if (previous_roots_.empty() || (previous_roots_.back() - root.position_m).norm() > 0.1) {
    previous_roots_.push_back(root.position_m);
  }

  // Nodes with gain, best first; each offers the first edge of its branch.
  const auto edge =
      detail::bestSafeFirstEdge(tree, params_.zero_gain, root, [&](const std::vector<Pose>& p) {
        return safeFlownProfile(context_, *tight_, params_.motion, params_.threat, request, p);
      });
  if (edge) {
    kept_branch_ = edge->kept;
    const double score = tree[static_cast<std::size_t>(edge->goal)].score;
    result.status = PlanningStatus::kTrajectory;
    result.trajectory.waypoints = edge->poses;
    result.trajectory.expected_time_s = edge->profile.duration_s();
    result.trajectory.score = score;
    result.stats.emplace_back("best_score_m3", score);
    last_path_ = edge->poses;
    tree_ = std::move(tree);
    return result;
  }
  tree_ = std::move(tree);
  kept_branch_.clear();
  result.status = PlanningStatus::kNoSafePath;
  result.message = "rhnbv: every first edge with gain is threatened or leaves free space";
  return result;
}

}  // namespace dep
