#pragma once
/// @file The closed exploration loop (`dep explore`, the benchmark and the integration tests):
/// sense -> track -> integrate -> ESDF -> plan -> execute, with threat checks and replanning.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dep/map/esdf.h"
#include "dep/map/occupancy_map.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/exploration_planner.h"
#include "dep/planning/obstacle_tracker.h"
#include "dep/planning/param_set.h"
#include "dep/planning/planner_registry.h"
#include "dep/session/compute_charge.h"
#include "dep/session/run_record.h"
#include "dep/sim/scenario.h"
#include "dep/sim/simulator.h"

namespace dep {

/// Live progress, reported about once per `progress_period_s` of simulated time.
struct ExploreProgress {
  double time_s = 0.0;
  double coverage = 0.0;
  std::size_t nodes = 0;  ///< planner structure size (roadmap nodes), from plannerData()
  int iterations = 0;
  int replans = 0;
  int static_collisions = 0;
  int dynamic_collisions = 0;
};

/// Settings of one exploration run.
struct ExploreOptions {
  std::string planner = "dep";  ///< registry name
  /// Parameters from a params file: keys "<planner>.*" go to the planner factory; the session
  /// reads "session.*", "tracker.*", "threat.*", "compute.*", "collision.*", "map.*", "esdf.*",
  /// "sim.*"; any other key is a ConfigError.
  ParamSet params;
  std::uint64_t seed = 0;
  double max_time_s = 1800.0;  ///< simulated time cap [s], default 1800 -> status "time_limit"
  /// Deterministic compute charging (fixed simulated cost per planning call, no CPU budgets), so
  /// two runs with the same seed give identical records.
  bool deterministic = false;
  std::function<void(const ExploreProgress&)> progress;  ///< optional
  double progress_period_s = 10.0;                       ///< default 10
};

/// Everything a run produced.
struct ExploreResult {
  RunRecord record;
  std::unique_ptr<OccupancyMap> map;
  std::unique_ptr<Esdf> esdf;
  PlannerData planner_data;   ///< the planner's final structures (for roadmap.png)
  ParamSet effective_params;  ///< every parameter in effect, with defaults, prefixed by group
};

/// Runs an exploration of `scenario` with the planner `options.planner` built from `registry`.
/// Throws ConfigError for bad options or parameters (naming the key and its source).
[[nodiscard]] ExploreResult runExploration(const Scenario& scenario,
                                           const PlannerRegistry& registry,
                                           const ExploreOptions& options);

}  // namespace dep
