#pragma once
/// @file A scenario: the unit every tool runs on.

#include <string>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/core/robot_params.h"
#include "dep/geometry/camera_model.h"
#include "dep/sim/world.h"

namespace dep {

/// World geometry, exploration bounds, start pose, walkers, robot and sensor (see
/// docs/scenario-format.md for the file format).
struct Scenario {
  std::string name;
  std::string description;
  std::string source;  ///< file path, or "builtin:<name>"
  Aabb bounds;         ///< exploration bounds [m], world frame
  Pose start;          ///< start pose; the run begins with a 360 deg yaw scan here
  World world;         ///< static geometry + walker specs (ground truth)
  RobotParams robot;
  CameraParams sensor;
  double map_resolution_m = 0.2;  ///< voxel size of maps and the coverage reference [m]
};

}  // namespace dep
