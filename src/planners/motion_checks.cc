#include "dep/planners/motion_checks.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dep/geometry/dda.h"
#include "dep/map/occupancy_map.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/profile_check.h"

namespace dep {

std::vector<Pose> travelPoses(const Pose& current, const std::vector<Vec3>& points) {
  std::vector<Pose> out;
  if (points.empty()) return out;
  out.push_back({points.front(), current.yaw_rad});
  double yaw = current.yaw_rad;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Vec3 d = points[i] - points[i - 1];
    if (std::hypot(d.x(), d.y()) > 1e-6) yaw = std::atan2(d.y(), d.x());
    out.push_back({points[i], yaw});
  }
  return out;
}

void appendLookAround(std::vector<Pose>& poses) {
  if (poses.empty()) return;
  const Pose last = poses.back();
  for (int k = 1; k <= 4; ++k) {
    poses.push_back({last.position_m, wrapAngle(last.yaw_rad + k * 0.5 * std::numbers::pi)});
  }
}

TrajectoryProfile flownProfile(const PlanningContext& context, const MotionModelParams& model,
                               const PlanningRequest& request, const std::vector<Pose>& poses) {
  MotionState start;
  start.position_m = request.current.position_m;
  start.velocity_mps = request.velocity_mps;
  start.yaw_rad = request.current.yaw_rad;
  if (poses.size() < 2) return TrajectoryProfile::brake(context.robot, model, start);
  const std::vector<Pose> rest(poses.begin() + 1, poses.end());
  return TrajectoryProfile::fromWaypoints(context.robot, model, start, rest);
}

bool profileLeavesFreeSpace(const CollisionChecker& checker, const TrajectoryProfile& profile,
                            const Vec3& start, double max_speed_mps) {
  ProfileCheckOptions options;
  options.trust_start_surroundings = true;
  return firstProfileExit(checker, profile, start, max_speed_mps, options).has_value();
}

bool profileThreatened(const ObstaclePredictor* predictor, const TrajectoryProfile& profile,
                       double now_s, const Vec3& robot_half_extent_m, const ThreatParams& params) {
  if (predictor == nullptr || predictor->obstacles().empty()) return false;
  return findThreat(
             *predictor, [&](double t) { return profile.sample(t - now_s).position_m; }, now_s,
             robot_half_extent_m, params)
      .threatened;
}

std::optional<TrajectoryProfile> safeFlownProfile(
    const PlanningContext& context, const CollisionChecker& bare, const MotionModelParams& model,
    const ThreatParams& threat, const PlanningRequest& request, const std::vector<Pose>& poses,
    bool* left_free_space) {
  TrajectoryProfile profile = flownProfile(context, model, request, poses);
  const bool leaves = profileLeavesFreeSpace(bare, profile, request.current.position_m,
                                             context.robot.max_speed_mps);
  if (left_free_space != nullptr) *left_free_space = leaves;
  if (leaves || profileThreatened(context.obstacles, profile, request.time_s,
                                  context.collision->halfExtent_m(), threat)) {
    return std::nullopt;
  }
  return profile;
}

std::unique_ptr<CollisionChecker> bareBoxChecker(const PlanningContext& context) {
  return std::make_unique<CollisionChecker>(
      *context.map, context.robot,
      CollisionParams{0.0, context.collision->params().vertical_extra_m}, context.esdf);
}

std::unique_ptr<GainEvaluator> unknownVolumeGain(const PlanningContext& context, double range_m,
                                                 int yaw_bins) {
  GainParams g;
  g.yaw_bins = yaw_bins;
  g.range_m = std::min(range_m, context.sensor.range_m);
  g.weight_normal = g.weight_frontier = g.weight_surface = 1.0;
  g.fov_model = GainFovModel::kPinhole;
  return std::make_unique<GainEvaluator>(*context.map, context.sensor, g);
}

double startTrust_m(const CollisionChecker& checker) {
  return std::max(checker.halfExtent_m().x(), checker.halfExtent_m().y()) +
         checker.map().resolution();
}

bool startSegmentFree(const CollisionChecker& checker, const Vec3& robot_m, const Vec3& node_m,
                      double trust_m) {
  if (checker.segmentFree(robot_m, node_m)) return true;
  const double len = (node_m - robot_m).norm();
  const Vec3 mid = len > trust_m ? Vec3(robot_m + (node_m - robot_m) * (trust_m / len)) : node_m;
  if (len > trust_m && !checker.segmentFree(mid, node_m)) return false;
  if (!checker.isFree(node_m)) return false;
  const OccupancyMap& map = checker.map();
  bool clear = true;
  traverseSegment(map.lattice(), robot_m, mid, [&](const VoxelIndex& v) {
    clear = map.state(v) != VoxelState::kOccupied;
    return clear;
  });
  return clear;
}

double polylineLength_m(const std::vector<Vec3>& points) {
  double l = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) l += (points[i] - points[i - 1]).norm();
  return l;
}

}  // namespace dep
