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
  /// World frame; z is the height of the body's base [m]. One waypoint: the person stands there
  /// (e.g. a Gazebo person without a path); two or more: it walks them.
  std::vector<Vec3> waypoints_m;
  WalkerPathMode mode = WalkerPathMode::kBackAndForth;
  double speed_mps = 0.8;        ///< walking speed [m/s], default 0.8 (drone_gazebo)
  double turn_rate_radps = 2.0;  ///< in-place turn rate [rad/s], default 2.0; 0 = no turning
  Vec3 size_m{0.5, 0.5, 1.8};    ///< proxy box (x, y, z) [m], base at the walker's origin
  WalkerBehaviour behaviour = WalkerBehaviour::kIgnore;
  double yield_radius_m = 1.0;  ///< kYield trigger distance in the xy plane [m]
  double start_delay_s = 0.0;   ///< stands at wp0 until this simulated time [s]

  /// Throws ConfigError naming the field (prefixed by `prefix`, e.g. "walkers[2]" gives
  /// "walkers[2].speed_mps: ..."): at least 1 waypoint, all finite, consecutive ones distinct
  /// (including last -> first for kLoop), speed_mps > 0, turn_rate_radps >= 0, size > 0,
  /// yield_radius_m >= 0, start_delay_s >= 0, all finite. Field names are the scenario file's.
  void validate(const std::string& prefix) const;
};

/// The moving state of one walker. Deterministic: its motion depends only on its spec, the time
/// steps and (for kYield) the drone positions it is given.
///
/// Motion: the walker stands at wp0 facing wp1 until start_delay_s (forever with a single
/// waypoint), then walks the route (kLoop:
/// wp0..wp(n-1), wp0, ...; kBackAndForth: wp0..wp(n-1)..wp0, ...) in straight lines at speed_mps,
/// exactly through every waypoint. At each waypoint it stops and turns in place at turn_rate_radps
/// (0 = instantly) until it faces the next one (heading = direction of travel in the xy plane).
/// Time left over inside a step carries across phases, so positions at a given time do not depend
/// on the step size (up to rounding). kYield: see WalkerBehaviour; the test runs at the start of
/// every step after the start delay.
class Walker {
 public:
  /// Validates the spec (ConfigError with prefix "walker '<name>'").
  explicit Walker(WalkerSpec spec);

  /// Advances by dt_s; `drone_position_m` is used only by the kYield behaviour.
  void step(double dt_s, const Vec3& drone_position_m);

  /// The (validated) spec.
  [[nodiscard]] const WalkerSpec& spec() const { return spec_; }
  /// Base of the body (centre of the box's bottom face), world frame [m].
  [[nodiscard]] Vec3 position_m() const { return position_; }
  /// Heading of the body in the xy plane [rad] (direction of travel, counter-clockwise from +x).
  [[nodiscard]] double yaw_rad() const { return yaw_; }
  /// Current translational velocity [m/s] (zero while turning or waiting).
  [[nodiscard]] Vec3 velocity_mps() const { return velocity_; }
  /// The proxy body: an axis-aligned box with its base centred at position_m().
  [[nodiscard]] Aabb box() const;
  /// The proxy body for a base position (the same box shape as box()).
  [[nodiscard]] Aabb boxAt(const Vec3& position_m) const;
  /// The waypoint the walker is heading to (or turning towards).
  [[nodiscard]] Vec3 target_m() const { return route_[target_]; }
  /// Number of times the kYield reaction has fired so far.
  [[nodiscard]] int yieldCount() const { return yield_count_; }
  /// Simulated time the walker has been stepped for [s].
  [[nodiscard]] double time_s() const { return time_s_; }

 private:
  enum class Phase { kWaiting, kTurning, kWalking };
  void beginTurn();
  void checkYield(const Vec3& drone_position_m);

  WalkerSpec spec_;
  Vec3 position_;
  Vec3 velocity_ = Vec3::Zero();
  double yaw_ = 0.0;
  double time_s_ = 0.0;
  std::size_t target_ = 0;   // index into the expanded route
  std::vector<Vec3> route_;  // waypoints in visiting order for one cycle
  bool yielded_ = false;     // kYield fires once per target
  Phase phase_ = Phase::kWaiting;
  double turn_goal_rad_ = 0.0;  // heading the current turn ends at
  double walked_since_arrival_m_ = 0.0;
  int yield_count_ = 0;
};

}  // namespace dep
