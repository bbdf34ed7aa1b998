#pragma once
/// @file The closed exploration loop (`dep explore`, the benchmark and the integration tests):
/// sense -> track -> integrate -> ESDF -> plan -> execute, with threat checks and replanning.
/// docs/explore.md describes the loop, the metrics and the parameter groups.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dep/core/log.h"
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
  /// "sim.*"; keys of other registered planners are ignored (one file may serve several
  /// planners); any other key is a ConfigError.
  ParamSet params;
  std::uint64_t seed = 0;
  double max_time_s = 1800.0;  ///< simulated time cap [s], default 1800 -> status "time_limit"
  /// Deterministic compute charging (fixed simulated cost per planning call, no CPU budgets), so
  /// two runs with the same seed give identical records. Same as compute.mode=deterministic.
  bool deterministic = false;
  std::function<void(const ExploreProgress&)> progress;  ///< optional
  double progress_period_s = 10.0;                       ///< default 10
  LogSink log;  ///< receives the session's and the planner's messages; default: dropped
};

/// The "session.*" parameter group: how the loop drives the planner.
struct SessionParams {
  bool start_scan = true;  ///< 360 deg yaw scan in place before the first plan, default on
  /// Re-check the next 3 s of the trajectory being flown against the map every frame, and ask
  /// for a replan (and stop unless a new trajectory comes) when the bare robot box no longer fits
  /// somewhere there, default on.
  bool recheck_static = true;
  double plan_budget_s = 2.0;    ///< CPU budget of one plan() call in measured mode [s], default 2
  double sample_period_s = 0.1;  ///< trajectory.csv sampling period [s], default 0.1
  /// Consecutive failed plans (no_progress, timeout, invalid_start, no_safe_path; each followed by
  /// a 360 deg scan) without map growth after which the run ends as "stuck", default 10.
  int max_failed_plans = 10;
  /// Fewer newly known voxels than this between two failed plans counts as "no map growth",
  /// default 10 (sensor noise alone may add a few voxels per scan).
  int min_growth_voxels = 10;
  /// While a trajectory is flown, ask the planner every this many simulated seconds whether
  /// exploration is already complete (ExplorationPlanner::checkComplete), so a run may end
  /// mid-trip; 0 = never, default 0. Off by default: with DEP it saved 1 % of the flight time for
  /// 0.4 points of coverage, and more runs ended late (docs/dep-planner.md).
  double complete_check_period_s = 0.0;
  /// The run also ends as "stuck" when the vehicle has stayed within `stall_radius_m` of one spot
  /// for this many simulated seconds while the map grew by no more than `stall_growth` of what it
  /// knew (0: by no voxel at all): a planner hovering among people or before a plan it cannot fly,
  /// for the rest of the time cap, adds nothing but run time. 0 = never, default 300
  /// (docs/explore.md).
  double stall_time_s = 300.0;
  double stall_radius_m = 1.0;  ///< see stall_time_s [m], default 1
  double stall_growth = 0.001;  ///< see stall_time_s: a fraction of the known voxels, default 0.001

  /// Throws ConfigError naming the field (prefixed by `prefix`).
  void validate(const std::string& prefix = "session") const;
};

/// Every session-side parameter group, as read from a ParamSet.
struct ExploreSessionParams {
  SessionParams session;          ///< "session.*"
  ComputeChargeParams compute;    ///< "compute.*": mode (measured|deterministic), scale, fixed_s
  ThreatParams threat;            ///< "threat.*": horizon_s, step_s, margin_m
  ObstacleTrackerParams tracker;  ///< "tracker.*"
  /// "collision.*": safety_margin_m, default 0.1 m here (not CollisionParams' 0): map voxels
  /// only partly filled by a surface are often seen free, so a planner flying the bare box along
  /// a wall grazes it; the margin keeps paths a voxel's worth off (docs/dep-planner.md).
  /// vertical_extra_m, default 0: 0.1 m removed two thirds of the fence-top collisions but held
  /// robots over walls and counters whose tops it saw after arriving (docs/dep-planner.md).
  CollisionParams collision = CollisionParams{0.1, 0.0};
  /// "map.*": p_hit, p_miss, p_clamp_min, p_clamp_max, p_occupied, ray_sampling
  /// (sampled|per_pixel). The resolution is the scenario's map_resolution_m (the coverage
  /// reference uses the same lattice), so map.resolution_m is not a parameter.
  OccupancyMapParams map;
  EsdfParams esdf;      ///< "esdf.*": max_distance_m, unknown_as_occupied
  SimulatorParams sim;  ///< "sim.*": physics_dt_s, clearance_search_m

  /// Validates every group; throws ConfigError naming "<group>.<field>".
  void validate() const;
};

/// The session groups the loop reads, in the order they are documented.
inline constexpr const char* kSessionParamGroups[] = {"session",   "compute", "threat", "tracker",
                                                      "collision", "map",     "esdf",   "sim"};

/// Reads the session groups of `params` over the defaults and validates them. Keys of other
/// groups are not looked at (see checkParamGroups). Throws ConfigError naming the source and key
/// for a value of the wrong type or an unknown key inside a session group.
[[nodiscard]] ExploreSessionParams readSessionParams(const ParamSet& params);

/// Throws ConfigError naming the source and key of every key of `params` that belongs neither to
/// a session group, nor to `planner`, nor to another planner of `registry`.
void checkParamGroups(const ParamSet& params, const std::string& planner,
                      const PlannerRegistry& registry);

/// The session groups as dotted keys with text values (every field, defaults included), e.g.
/// "session.plan_budget_s" = "2". Numbers use the shortest text that reads back exactly.
[[nodiscard]] ParamSet toParamSet(const ExploreSessionParams& params);

/// Everything a run produced.
struct ExploreResult {
  RunRecord record;
  std::unique_ptr<OccupancyMap> map;
  std::unique_ptr<Esdf> esdf;
  PlannerData planner_data;   ///< the planner's final structures (for roadmap.png)
  ParamSet effective_params;  ///< every parameter in effect, with defaults, prefixed by group
};

/// The Rng sub-stream the planner's generator is forked from (the simulator uses 1).
inline constexpr std::uint64_t kPlannerRngStream = 2;

/// Runs an exploration of `scenario` with the planner `options.planner` built from `registry`.
/// Throws ConfigError for bad options or parameters (naming the key and its source); the planner
/// is built before the simulator, so an unknown planner or planner key fails fast.
///
/// Loop: the t = 0 frame is processed, then (session.start_scan) a 360 deg yaw scan. Every frame:
/// tracker update against the map before integration, masked pixels removed, integration,
/// planner->mapUpdated(), ESDF, coverage. On every frame, if the planner handles dynamic
/// obstacles and confirmed tracks exist, the vehicle's planned motion (or its hover position) is
/// checked over threat.horizon_s; a threat triggers a replan=true call whose kTrajectory replaces
/// the motion and whose kNoSafePath stops the vehicle (other statuses keep it going). When the
/// vehicle is idle a replan=false call is made (measured mode: CPU budget session.plan_budget_s).
/// Every call's cost is charged to simulated time (ComputeCharger): its result is applied only
/// once that time has passed, the vehicle keeping its motion (or hovering) meanwhile. Status:
/// "complete" (the planner returned kComplete), "stuck" (session.max_failed_plans failures
/// without map growth) or "time_limit".
[[nodiscard]] ExploreResult runExploration(const Scenario& scenario,
                                           const PlannerRegistry& registry,
                                           const ExploreOptions& options);

/// Writes a run's files into `dir` (created if needed): coverage.csv, trajectory.csv, map.bt,
/// timing.json, roadmap.png and, last, metrics.json (params = result.effective_params). Each file
/// goes through a temporary and a rename. Throws ConfigError naming the path on failure.
void writeExploreOutputs(const ExploreResult& result, const std::filesystem::path& dir);

}  // namespace dep
