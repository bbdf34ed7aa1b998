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
class Simulator {
 public:
  Simulator(const Scenario& scenario, std::uint64_t seed, const SimulatorParams& params = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Advances one physics step (vehicle, walkers, collision/clearance bookkeeping) and returns a
  /// depth frame if the camera was due to capture during this step.
  std::optional<DepthImage> tick();

  [[nodiscard]] double now_s() const { return clock_.now_s(); }
  [[nodiscard]] const SimClock& clock() const { return clock_; }
  [[nodiscard]] Vehicle& vehicle() { return vehicle_; }
  [[nodiscard]] const Vehicle& vehicle() const { return vehicle_; }
  [[nodiscard]] const std::vector<Walker>& walkers() const { return walkers_; }
  [[nodiscard]] const DepthCamera& camera() const { return camera_; }
  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  [[nodiscard]] const RayScene& scene() const { return *scene_; }
  [[nodiscard]] const GroundTruth& groundTruth() const { return *truth_; }
  [[nodiscard]] const SafetyRecord& safety() const { return safety_; }
  [[nodiscard]] const SimulatorParams& params() const { return params_; }

 private:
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
  bool in_static_contact_ = false;
  std::vector<bool> in_walker_contact_;
};

}  // namespace dep
