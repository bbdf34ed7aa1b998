#pragma once
/// @file Kinematic quadrotor that tracks waypoints with yaw.

#include <vector>

#include "dep/core/robot_params.h"
#include "dep/core/types.h"

namespace dep {

/// Tracks a list of waypoints (position + yaw), translating and yawing at the same time, within
/// RobotParams' speed, yaw-rate and acceleration limits. It decelerates to stop at the last
/// waypoint and passes intermediate ones without stopping when the turn between segments allows.
class Vehicle {
 public:
  Vehicle(const RobotParams& params, const Pose& start);

  /// Replaces the current trajectory (the vehicle keeps its current velocity as initial state).
  void setTrajectory(std::vector<Pose> waypoints);
  /// Commands a pure in-place yaw rotation by `angle_rad` (signed; may exceed 2*pi).
  void commandYawScan(double angle_rad);
  /// Stops as fast as the acceleration limit allows and drops the trajectory.
  void stop();
  /// Advances the state by dt_s.
  void step(double dt_s);

  [[nodiscard]] const Pose& pose() const { return pose_; }
  [[nodiscard]] const Vec3& velocity_mps() const { return velocity_; }
  [[nodiscard]] double yawRate_radps() const { return yaw_rate_; }
  /// True when there is nothing left to track and the vehicle is at rest.
  [[nodiscard]] bool idle() const;
  /// Index of the waypoint being approached (0-based), or waypoints().size() when done.
  [[nodiscard]] std::size_t currentWaypoint() const { return next_; }
  [[nodiscard]] const std::vector<Pose>& waypoints() const { return waypoints_; }
  /// Total path length travelled so far [m].
  [[nodiscard]] double distanceTravelled_m() const { return travelled_m_; }

 private:
  RobotParams params_;
  Pose pose_;
  Vec3 velocity_ = Vec3::Zero();
  double yaw_rate_ = 0.0;
  std::vector<Pose> waypoints_;
  std::size_t next_ = 0;
  double pending_yaw_scan_rad_ = 0.0;
  double travelled_m_ = 0.0;
};

}  // namespace dep
