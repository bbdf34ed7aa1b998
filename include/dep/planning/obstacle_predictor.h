#pragma once
/// @file Moving obstacles as the planners know them: tracks estimated from depth frames and the
/// map (never from the simulator's truth), their predicted motion, and the check of a trajectory
/// against that prediction.

#include <functional>
#include <string>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/core/types.h"

namespace dep {

/// One tracked moving obstacle (e.g. a walking person), as estimated from the sensor.
struct TrackedObstacle {
  int id = 0;                         ///< stable over the track's life, unique within a run
  Vec3 position_m = Vec3::Zero();     ///< centre of the estimated box at stamp_s, world frame
  Vec3 velocity_mps = Vec3::Zero();   ///< estimated velocity, world frame
  Vec3 half_extent_m = Vec3::Zero();  ///< half extents of the estimated box [m]
  double stamp_s = 0.0;               ///< time of the last observation [s]
  double first_seen_s = 0.0;          ///< time of the first observation [s]
  int observations = 0;               ///< frames in which it was observed
  bool confirmed = false;             ///< seen often enough to be trusted as moving
};

/// What planners and the session may ask about moving obstacles. Implemented by
/// DynamicObstacleTracker; tests may provide scripted implementations.
class ObstaclePredictor {
 public:
  virtual ~ObstaclePredictor() = default;
  /// The current tracks that must be avoided (confirmed ones), in id order.
  [[nodiscard]] virtual const std::vector<TrackedObstacle>& obstacles() const = 0;
  /// The region obstacle `o` may occupy at time `time_s` (>= o.stamp_s; earlier times give the
  /// box at stamp_s): its box moved by the velocity and grown by the prediction uncertainty.
  [[nodiscard]] virtual Aabb predictBox(const TrackedObstacle& o, double time_s) const = 0;
};

/// Parameters of the trajectory threat check.
struct ThreatParams {
  double horizon_s = 4.0;  ///< how far ahead the trajectory is checked [s], default 4
  double step_s = 0.1;     ///< sampling period along the trajectory [s], default 0.1
  /// Extra clearance between the robot box and a predicted obstacle box, sideways [m],
  /// default 0.3 (a walker's heading and speed are uncertain).
  double margin_m = 0.3;
  /// ... and above or below it [m], default 0.1: people do not jump, and the tracker already
  /// pads a seen head by its top margin, so a robot may fly over heads where the space allows.
  double vertical_margin_m = 0.1;
  /// The margins as half-extent growth (margin_m, margin_m, vertical_margin_m).
  [[nodiscard]] Vec3 marginVector() const { return {margin_m, margin_m, vertical_margin_m}; }
  /// Throws ConfigError naming the field (prefixed by `prefix`).
  void validate(const std::string& prefix = "threat") const;
};

/// The first predicted conflict between a trajectory and the tracked obstacles.
struct Threat {
  bool threatened = false;
  double time_s = 0.0;                   ///< when the conflict is predicted [s]
  int obstacle_id = -1;                  ///< TrackedObstacle::id of the obstacle
  Vec3 robot_position_m = Vec3::Zero();  ///< where the robot would be then
};

/// Checks the robot's future positions `robot_at(t)` for t in [now_s, now_s + horizon_s] (every
/// step_s, both ends included) against every obstacle's predictBox(o, t): a conflict is a robot
/// box (half extents `robot_half_extent_m` + marginVector()) that overlaps a predicted box. Returns
/// the earliest conflict. O(samples x obstacles).
[[nodiscard]] Threat findThreat(const ObstaclePredictor& predictor,
                                const std::function<Vec3(double time_s)>& robot_at, double now_s,
                                const Vec3& robot_half_extent_m, const ThreatParams& params);

/// True if the robot box (half extents `robot_half_extent_m` + marginVector()) moving along the
/// segment [a, b] from time t_a to t_b (straight line, constant speed) overlaps any predicted
/// obstacle box at the matching time; sampled every params.step_s and at both ends. For
/// graph-search edge filters. Times beyond now_s + horizon_s are not checked (the prediction is not
/// trusted there).
[[nodiscard]] bool segmentThreatened(const ObstaclePredictor& predictor, const Vec3& a,
                                     const Vec3& b, double t_a, double t_b, double now_s,
                                     const Vec3& robot_half_extent_m, const ThreatParams& params);

}  // namespace dep
