#pragma once
/// @file Checks of a flown trajectory profile (the blended motion the vehicle really flies, not the
/// polyline) against a collision checker's free space. The planners check a profile before they
/// return it; the session checks the one being flown again as the map grows.

#include <limits>
#include <optional>

#include "dep/core/types.h"
#include "dep/geometry/trajectory_time.h"
#include "dep/planning/collision_checker.h"

namespace dep {

/// Which part of a profile is checked, and how the robot's own surroundings count.
struct ProfileCheckOptions {
  /// Profile time the check starts at [s], default 0 (the start of the profile).
  double from_s = 0.0;
  /// How far past from_s it looks [s], default infinite (to the end of the profile).
  double horizon_s = std::numeric_limits<double>::infinity();
  /// When the checker's box does not fit at `start` (the robot may stand closer to a surface than
  /// the checked box allows, or its voxels may not be known free yet), samples within this
  /// distance of `start` are not checked [m], default 0.3.
  double skip_near_start_m = 0.3;
  /// Unknown voxels within a voxel of the box at `start` count as free, default false: the camera
  /// never sees straight above or below the robot, whose presence proves that space free.
  /// Occupied voxels there still count.
  bool trust_start_surroundings = false;
};

/// Where a profile first leaves free space.
struct ProfileExit {
  double time_s = 0.0;  ///< profile time of the first sample that does not fit
  Vec3 position_m = Vec3::Zero();
};

/// The first sample of `profile` in the options' window whose box the checker does not call free
/// (samples at most 5 cm of travel at `max_speed_mps` apart, the window's end included), or
/// nothing if every sample fits. A sample outside the map's bounds never fits.
[[nodiscard]] std::optional<ProfileExit> firstProfileExit(const CollisionChecker& checker,
                                                          const TrajectoryProfile& profile,
                                                          const Vec3& start, double max_speed_mps,
                                                          const ProfileCheckOptions& options = {});

}  // namespace dep
