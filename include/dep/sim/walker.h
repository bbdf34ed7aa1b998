#pragma once
/// @file Walking people: waypoint followers whose proxy body is an upright box.

#include <string>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/core/types.h"

namespace dep {

/// How a walker runs through its waypoints.
enum class WalkerPathMode {
  kLoop,         ///< wp0 -> ... -> wp(n-1) -> wp0 -> ...
  kBackAndForth  ///< wp0 -> ... -> wp(n-1) -> ... -> wp0 -> ...
};

/// How a walker reacts to the drone.
enum class WalkerBehaviour {
  kIgnore,  ///< default: never stops, yields or turns back
  kYield    ///< drone_gazebo field_motion.py quirk: turn back once when the drone is within
            ///< yield_radius_m on the walker's left half-plane (see docs/scenario-format.md)
};

/// Everything that defines a walker; loaded from scenario files and Gazebo worlds.
struct WalkerSpec {
  std::string name;
  std::vector<Vec3> waypoints_m;  ///< world frame; z is the height of the body's base [m]
  WalkerPathMode mode = WalkerPathMode::kBackAndForth;
  double speed_mps = 0.8;        ///< walking speed [m/s], default 0.8 (drone_gazebo)
  double turn_rate_radps = 2.0;  ///< in-place turn rate [rad/s], default 2.0; 0 = no turning
  Vec3 size_m{0.5, 0.5, 1.8};    ///< proxy box (x, y, z) [m], base at the walker's origin
  WalkerBehaviour behaviour = WalkerBehaviour::kIgnore;
  double yield_radius_m = 1.0;  ///< kYield trigger distance in the xy plane [m]
  double start_delay_s = 0.0;   ///< stands at wp0 until this simulated time [s]

  /// Throws ConfigError naming the field (prefixed by `prefix`).
  void validate(const std::string& prefix) const;
};

/// The moving state of one walker. Deterministic: its motion depends only on its spec, the time
/// steps and (for kYield) the drone positions it is given.
class Walker {
 public:
  explicit Walker(WalkerSpec spec);

  /// Advances by dt_s; `drone_position_m` is used only by the kYield behaviour.
  void step(double dt_s, const Vec3& drone_position_m);

  [[nodiscard]] const WalkerSpec& spec() const { return spec_; }
  [[nodiscard]] Vec3 position_m() const { return position_; }
  [[nodiscard]] double yaw_rad() const { return yaw_; }
  /// Current translational velocity [m/s] (zero while turning or waiting).
  [[nodiscard]] Vec3 velocity_mps() const { return velocity_; }
  /// The proxy body: an axis-aligned box with its base centred at position_m().
  [[nodiscard]] Aabb box() const;

 private:
  WalkerSpec spec_;
  Vec3 position_;
  Vec3 velocity_ = Vec3::Zero();
  double yaw_ = 0.0;
  double time_s_ = 0.0;
  std::size_t target_ = 0;   // index into the expanded route
  std::vector<Vec3> route_;  // waypoints in visiting order for one cycle
  bool yielded_ = false;     // kYield fires once per target
};

}  // namespace dep
