#pragma once
/// @file Kinematic quadrotor that tracks waypoints with yaw.

#include <vector>

#include "dep/core/robot_params.h"
#include "dep/core/types.h"
#include "dep/geometry/trajectory_time.h"

namespace dep {

/// Tracks a list of waypoints (position + yaw), translating and yawing at the same time, within
/// RobotParams' speed, yaw-rate and acceleration limits. It decelerates to stop at the last
/// waypoint and passes intermediate ones without stopping when the turn between segments allows.
///
/// Motion model (see dep/geometry/trajectory_time.h for the details): every command builds a
/// TrajectoryProfile from the current state (position, velocity, yaw, yaw rate), which the vehicle
/// then plays back exactly. Corners at intermediate waypoints are blended by arcs that stay within
/// MotionModelParams::corner_tolerance_m (default 0.05 m) of the waypoint, flown slowly enough for
/// the acceleration limits; a reversal is a stop. Speed, yaw rate and velocity are continuous;
/// |velocity| <= max_speed, |yaw rate| <= max_yaw_rate, |acceleration| <= max_accel and |yaw
/// acceleration| <= max_yaw_accel at every instant. The execution time of a waypoint list from rest
/// equals estimateTrajectoryTime_s() (the same code). Deterministic; no physics, no collisions.
class Vehicle {
 public:
  /// `params` are validated (ConfigError naming the field); the vehicle starts at rest at `start`.
  Vehicle(const RobotParams& params, const Pose& start, const MotionModelParams& model = {});

  /// Replaces the current trajectory (the vehicle keeps its current velocity as initial state). An
  /// empty list is the same as stop().
  void setTrajectory(std::vector<Pose> waypoints);
  /// Commands a pure in-place yaw rotation by `angle_rad` (signed; may exceed 2*pi) relative to the
  /// current yaw, replacing any trajectory (waypoints() becomes empty). If the vehicle is moving it
  /// brakes first (blending into the rotation) and rotates where it comes to rest.
  void commandYawScan(double angle_rad);
  /// Stops as fast as the acceleration limit allows and drops the trajectory.
  void stop();
  /// Advances the state by dt_s (>= 0).
  void step(double dt_s);

  /// Current pose (yaw wrapped to (-pi, pi]).
  [[nodiscard]] const Pose& pose() const { return pose_; }
  /// Current velocity, world frame [m/s].
  [[nodiscard]] const Vec3& velocity_mps() const { return velocity_; }
  /// Current yaw rate [rad/s], counter-clockwise positive.
  [[nodiscard]] double yawRate_radps() const { return yaw_rate_; }
  /// True when there is nothing left to track and the vehicle is at rest.
  [[nodiscard]] bool idle() const;
  /// Index of the waypoint being approached (0-based), or waypoints().size() when done. A waypoint
  /// counts as passed once the vehicle is past the point of the path closest to it.
  [[nodiscard]] std::size_t currentWaypoint() const { return next_; }
  /// The waypoints of the last setTrajectory() (empty after stop() or commandYawScan()).
  [[nodiscard]] const std::vector<Pose>& waypoints() const { return waypoints_; }
  /// Total path length travelled so far [m] (sum of the per-step displacements).
  [[nodiscard]] double distanceTravelled_m() const { return travelled_m_; }

  /// The full kinematic state (yaw unwrapped since construction).
  [[nodiscard]] MotionState state() const;
  /// The profile being played back (empty when idle) and the time into it [s].
  [[nodiscard]] const TrajectoryProfile& profile() const { return profile_; }
  [[nodiscard]] double profileTime_s() const { return profile_time_s_; }
  /// The limits the vehicle obeys.
  [[nodiscard]] const RobotParams& params() const { return params_; }
  /// The corner-blending settings (pass the same to estimateTrajectoryTime_s()).
  [[nodiscard]] const MotionModelParams& motionModel() const { return model_; }

 private:
  void startProfile(TrajectoryProfile profile);
  void applyState(const MotionState& st);

  RobotParams params_;
  MotionModelParams model_;
  Pose pose_;
  Vec3 velocity_ = Vec3::Zero();
  double yaw_rate_ = 0.0;
  double yaw_unwrapped_rad_ = 0.0;
  std::vector<Pose> waypoints_;
  std::size_t next_ = 0;
  double travelled_m_ = 0.0;
  TrajectoryProfile profile_;
  double profile_time_s_ = 0.0;
};

}  // namespace dep
