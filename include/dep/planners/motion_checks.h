#pragma once
/// @file Helpers the baseline planners share to turn a path into a trajectory and to check it the
/// way the vehicle will fly it: yaw along the direction of travel, a look-around at the goal, the
/// blended motion from the current state, and checks of that motion against the map and the
/// tracked obstacles.

#include <memory>
#include <optional>
#include <vector>

#include "dep/core/types.h"
#include "dep/geometry/trajectory_time.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/exploration_planner.h"
#include "dep/planning/gain_evaluator.h"
#include "dep/planning/obstacle_predictor.h"

namespace dep {

/// Poses for `points` (points.front() is the robot, which keeps `current`'s yaw): every later
/// point faces the direction it is flown to from the previous one (a pure climb keeps the previous
/// yaw), so the camera looks where the robot goes.
[[nodiscard]] std::vector<Pose> travelPoses(const Pose& current, const std::vector<Vec3>& points);

/// Appends a full turn in place at the last pose: four quarter turns (the vehicle model takes the
/// shortest turn between waypoints, so steps must stay below pi).
void appendLookAround(std::vector<Pose>& poses);

/// The motion the vehicle flies from the request's state (position, velocity, yaw) through
/// `poses` (poses.front() is the robot itself); a single pose is braking to a stop.
[[nodiscard]] TrajectoryProfile flownProfile(const PlanningContext& context,
                                             const MotionModelParams& model,
                                             const PlanningRequest& request,
                                             const std::vector<Pose>& poses);

/// True if the profile's box leaves the checker's free space anywhere (sampled every 5 cm of
/// travel at full speed). Unknown voxels within a voxel of the box at `start` count as free (the
/// camera never sees straight above or below the robot, whose presence proves that space free).
/// Within 0.3 m of `start` nothing is checked when the box does not fit at the start itself (the
/// robot may stand closer to a surface than the checked box allows).
[[nodiscard]] bool profileLeavesFreeSpace(const CollisionChecker& checker,
                                          const TrajectoryProfile& profile, const Vec3& start,
                                          double max_speed_mps);

/// True if a tracked obstacle threatens the profile started at `now_s` (findThreat over the
/// threat horizon); false without a predictor or obstacles.
[[nodiscard]] bool profileThreatened(const ObstaclePredictor* predictor,
                                     const TrajectoryProfile& profile, double now_s,
                                     const Vec3& robot_half_extent_m, const ThreatParams& params);

/// The flown motion of `poses` (flownProfile) if it stays in `bare`'s free space and no tracked
/// obstacle threatens it (checked with the context checker's half extents and `threat`);
/// nothing otherwise, with `*left_free_space` (optional) telling which check failed.
[[nodiscard]] std::optional<TrajectoryProfile> safeFlownProfile(
    const PlanningContext& context, const CollisionChecker& bare, const MotionModelParams& model,
    const ThreatParams& threat, const PlanningRequest& request, const std::vector<Pose>& poses,
    bool* left_free_space = nullptr);

/// The bare robot box on the context's map (no safety margin, the context checker's vertical
/// extra): the box the flown motion, which cuts corners, is checked with.
[[nodiscard]] std::unique_ptr<CollisionChecker> bareBoxChecker(const PlanningContext& context);

/// A gain evaluator counting every unknown voxel once (all class weights 1), pinhole frustum,
/// within `range_m` (capped at the camera's range) in `yaw_bins` bins: RH-NBV's and AEP's gain.
[[nodiscard]] std::unique_ptr<GainEvaluator> unknownVolumeGain(const PlanningContext& context,
                                                               double range_m, int yaw_bins);

/// True if the robot at `robot_m` may fly straight to `node_m` for `checker`: the segment is free,
/// or, when the robot's own checked box holds voxels the camera has never seen (straight above or
/// below it, out of the vertical field of view), no voxel on the first `trust_m` of the centre
/// line is occupied (the robot being there proves its surroundings free), the box is free along
/// the rest and fits at `node_m`. DEP's roadmap uses it for its start connections with 0.3 m; the
/// baselines' trees for edges leaving the robot with startTrust_m().
[[nodiscard]] bool startSegmentFree(const CollisionChecker& checker, const Vec3& robot_m,
                                    const Vec3& node_m, double trust_m);

/// How far from the robot its checked box can still overlap the unseen column of voxels over and
/// under it: the box's larger horizontal half extent plus a voxel [m] (0.5 m for the default box
/// with the 0.1 m margin).
[[nodiscard]] double startTrust_m(const CollisionChecker& checker);

/// Total length of a polyline [m].
[[nodiscard]] double polylineLength_m(const std::vector<Vec3>& points);

}  // namespace dep
