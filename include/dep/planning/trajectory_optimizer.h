#pragma once
/// @file DEP's ESDF-based refinement (paper Sec. IV-D, Eq. 4-5): moves each intermediate waypoint
/// inside its local box to trade execution time against distance to obstacles.

#include <string>
#include <vector>

#include "dep/core/robot_params.h"
#include "dep/core/types.h"
#include "dep/geometry/camera_model.h"
#include "dep/geometry/trajectory_time.h"

namespace dep {

class CollisionChecker;
class Esdf;

/// Parameters of the refinement.
struct TrajectoryOptimizerParams {
  double weight_time = 0.5;      ///< w_t, default 0.5
  double weight_distance = 0.5;  ///< w_d, default 0.5
  /// Half side of each waypoint's local box [m], default 0.25 (the paper's [0.5, 0.5, 0.5] m box).
  Vec3 box_half_m{0.25, 0.25, 0.25};
  /// Objective evaluations allowed per call (the paper's N_opt), default 200.
  int max_evaluations = 200;
  /// Minimum length of every segment of the refined path [m] (the paper's D condition), default
  /// 0.5; a segment already shorter in the input must not get shorter.
  double min_segment_m = 0.5;
  /// Obstacle distances are capped at this value when averaged [m], default 1.0, so open space is
  /// not penalised (the reference's 2 m cut-off rewarded hugging walls).
  double distance_cap_m = 1.0;
  /// Throws ConfigError naming the field (prefixed by `prefix`).
  void validate(const std::string& prefix = "optimizer") const;
};

/// What one refinement did.
struct OptimizationResult {
  std::vector<Pose> waypoints;  ///< the refined path (the input when nothing better was found)
  bool improved = false;        ///< true if the objective went down
  double time_ratio = 1.0;      ///< T_opt / T_non (execution time, from the motion model)
  double length_ratio = 1.0;    ///< L_opt / L_non
  double distance_ratio = 1.0;  ///< D_opt / D_non (mean capped ESDF distance along the path)
  int evaluations = 0;          ///< objective evaluations used
};

/// Refines a waypoint path: the first (start) and last (goal) waypoints and the goal's yaw stay
/// fixed; every intermediate waypoint moves within its local box, and intermediate yaws are
/// recomputed as the direction of travel. Minimises
///   F = w_t * T / T0 + w_d * D0 / D
/// (T: motion-model execution time, D: mean capped ESDF distance sampled at the map resolution
/// along the path, T0/D0 those of the input) subject to, for every segment: collision-free
/// (CollisionChecker::segmentFree), sensor condition (length <= sensor range and elevation within
/// half the vertical FoV) and minimum distance (min_segment_m). Deterministic.
class TrajectoryOptimizer {
 public:
  /// All references must outlive the optimiser. Throws ConfigError for bad params.
  TrajectoryOptimizer(const CollisionChecker& collision, const Esdf& esdf, const RobotParams& robot,
                      const MotionModelParams& motion, const CameraParams& sensor,
                      const TrajectoryOptimizerParams& params = {});
  /// Refines `waypoints` (>= 3 for anything to move; shorter paths come back unchanged). The
  /// vehicle is assumed at rest at waypoints.front().
  [[nodiscard]] OptimizationResult optimize(const std::vector<Pose>& waypoints) const;
  [[nodiscard]] const TrajectoryOptimizerParams& params() const { return params_; }

 private:
  const CollisionChecker& collision_;
  const Esdf& esdf_;
  RobotParams robot_;
  MotionModelParams motion_;
  CameraParams sensor_;
  TrajectoryOptimizerParams params_;
};

}  // namespace dep
