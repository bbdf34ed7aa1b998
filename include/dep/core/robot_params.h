#pragma once
/// @file The robot's body and motion limits, shared by the simulator's vehicle and the planners'
/// time model (paper Table III defaults).

#include <string>

#include "dep/core/types.h"

namespace dep {

/// Kinematic quadrotor limits and collision body.
struct RobotParams {
  Vec3 size_m{0.4, 0.4, 0.3};         ///< collision box (x, y, z) [m], default 0.4x0.4x0.3
  double max_speed_mps = 0.3;         ///< maximum translational speed [m/s], default 0.3
  double max_yaw_rate_radps = 0.8;    ///< maximum yaw rate [rad/s], default 0.8
  double max_accel_mps2 = 0.5;        ///< translational acceleration limit [m/s^2], default 0.5
  double max_yaw_accel_radps2 = 1.6;  ///< yaw acceleration limit [rad/s^2], default 1.6

  /// Throws ConfigError naming the field (prefixed by `prefix`).
  void validate(const std::string& prefix = "robot") const;
};

}  // namespace dep
