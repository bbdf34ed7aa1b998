#pragma once
/// @file The headless simulator: world truth, walkers, vehicle, depth camera and ground-truth
/// metrics.

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "dep/core/clock.h"
#include "dep/core/rng.h"
#include "dep/geometry/depth_image.h"
#include "dep/sim/depth_camera.h"
#include "dep/sim/ground_truth.h"
#include "dep/sim/ray_scene.h"
#include "dep/sim/scenario.h"
#include "dep/sim/vehicle.h"
#include "dep/sim/walker.h"

namespace dep {

/// Simulation settings.
struct SimulatorParams {
  double physics_dt_s = 0.02;  ///< vehicle/walker/collision integration step [s], default 0.02
  /// Search radius of the static clearance metric [m], default 4 (farther counts as 4).
  double clearance_search_m = 4.0;

  /// Throws ConfigError naming the field (prefixed by `prefix`) unless both values are > 0.
  void validate(const std::string& prefix = "sim") const;
};

/// Ground-truth safety record of a run (never visible to planners).
struct SafetyRecord {
  int static_collisions = 0;   ///< contact episodes with static geometry (each counted once)
  int dynamic_collisions = 0;  ///< contact episodes with walkers (each counted once)
  double min_static_clearance_m = std::numeric_limits<double>::infinity();
  double min_walker_clearance_m = std::numeric_limits<double>::infinity();
  struct Event {
    double time_s;
    bool dynamic;
    Vec3 robot_position_m;
    int walker = -1;  ///< walker index for dynamic contacts
  };
  std::vector<Event> collision_events;  ///< the start of every contact episode
};

/// Owns the truth and steps it. Deterministic for a given scenario and seed.
///
/// One tick(): the vehicle, then every walker (given the vehicle's new position) advance by
/// physics_dt_s; the clock advances; collisions and clearances are evaluated at the new state
/// (a contact episode is counted when contact starts, static and per-walker separately); then, if
/// a camera frame was due in (t, t + dt] (frames are due at k / rate_hz, k = 1, 2, ...), the
/// walker boxes are pushed to the RayScene and one frame is rendered at the new state, stamped
/// with the new time. Frames that fall due more than once in one tick are dropped (only one is
/// rendered). Noise comes from Rng(seed).fork(kCameraNoiseStream).
class Simulator {
 public:
  /// The Rng sub-stream of the camera noise.
  static constexpr std::uint64_t kCameraNoiseStream = 1;

  /// Builds the scene (static BVH), the ground truth, the vehicle at scenario.start, the camera
  /// and the walkers. Throws ConfigError naming the field for invalid params, robot, sensor or
  /// walker specs ("walkers[i]....").
  Simulator(const Scenario& scenario, std::uint64_t seed, const SimulatorParams& params = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Advances one physics step (vehicle, walkers, collision/clearance bookkeeping) and returns a
  /// depth frame if the camera was due to capture during this step.
  std::optional<DepthImage> tick();

  /// Simulated time [s] (0 at construction, + physics_dt_s per tick).
  [[nodiscard]] double now_s() const { return clock_.now_s(); }
  /// The simulated clock.
  [[nodiscard]] const SimClock& clock() const { return clock_; }
  /// The vehicle, to command (setTrajectory, commandYawScan, stop) between ticks.
  [[nodiscard]] Vehicle& vehicle() { return vehicle_; }
  /// The vehicle's state.
  [[nodiscard]] const Vehicle& vehicle() const { return vehicle_; }
  /// The walkers, in scenario order (ground truth).
  [[nodiscard]] const std::vector<Walker>& walkers() const { return walkers_; }
  /// The depth camera (its model() is what the map integrator must use).
  [[nodiscard]] const DepthCamera& camera() const { return camera_; }
  /// The scenario the simulator was built from (a copy).
  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  /// The ray scene; its dynamic boxes are the walkers as of the last rendered frame.
  [[nodiscard]] const RayScene& scene() const { return *scene_; }
  /// Ground truth over the scenario bounds at map resolution.
  [[nodiscard]] const GroundTruth& groundTruth() const { return *truth_; }
  /// Collisions and clearances so far.
  [[nodiscard]] const SafetyRecord& safety() const { return safety_; }
  /// The validated settings.
  [[nodiscard]] const SimulatorParams& params() const { return params_; }
  /// Number of frames rendered so far.
  [[nodiscard]] std::int64_t frameCount() const { return frame_count_; }
  /// Renders a frame now (walker boxes updated) without advancing time or the frame schedule;
  /// e.g. for the session's first frame at t = 0.
  [[nodiscard]] DepthImage captureNow();

 private:
  static std::vector<Walker> makeWalkers(const std::vector<WalkerSpec>& specs);
  void updateSafety();
  Scenario scenario_;
  SimulatorParams params_;
  SimClock clock_;
  std::unique_ptr<RayScene> scene_;
  std::unique_ptr<GroundTruth> truth_;
  Vehicle vehicle_;
  DepthCamera camera_;
  std::vector<Walker> walkers_;
  SafetyRecord safety_;
  double next_frame_s_ = 0.0;
  std::int64_t frame_index_ = 0;  // frames due so far (next due at (frame_index_ + 1) / rate)
  std::int64_t frame_count_ = 0;
  bool in_static_contact_ = false;
  std::vector<bool> in_walker_contact_;
};

}  // namespace dep
