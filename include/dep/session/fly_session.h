#pragma once
/// @file `dep fly`: flies a given path through the whole stack (render -> map -> ESDF -> coverage).

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "dep/core/log.h"
#include "dep/map/esdf.h"
#include "dep/map/occupancy_map.h"
#include "dep/session/run_record.h"
#include "dep/sim/scenario.h"
#include "dep/sim/simulator.h"

namespace dep {

/// Progress report, called about once per simulated second.
struct FlyProgress {
  double time_s = 0.0;
  double coverage = 0.0;
  std::size_t waypoint = 0;
  std::size_t waypoints = 0;
  int static_collisions = 0;
  int dynamic_collisions = 0;
};

/// Settings of a flight along a given path.
struct FlyOptions {
  std::vector<Pose> path;      ///< waypoints to fly after the start scan (>= 1)
  std::uint64_t seed = 0;      ///< seeds the simulator (sensor noise)
  double max_time_s = 3600.0;  ///< simulated time cap [s], default 3600
  bool start_scan = true;      ///< 360 deg yaw scan in place before the path, default on
  SimulatorParams sim;
  OccupancyMapParams map;
  EsdfParams esdf;
  double sample_period_s = 0.1;  ///< trajectory sampling period [s], default 0.1
  std::function<void(const FlyProgress&)> progress;  ///< optional

  /// Throws ConfigError naming the field.
  void validate() const;
};

/// The result: the record plus the final map.
struct FlyResult {
  RunRecord record;
  std::unique_ptr<OccupancyMap> map;
  std::unique_ptr<Esdf> esdf;
};

/// Runs the flight on `scenario`: status "complete" when the last waypoint is reached, else
/// "time_limit". Deterministic for (scenario, options).
[[nodiscard]] FlyResult runFly(const Scenario& scenario, const FlyOptions& options);

}  // namespace dep
