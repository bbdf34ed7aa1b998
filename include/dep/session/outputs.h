#pragma once
/// @file Writing a run's output files and reading waypoint files.

#include <filesystem>
#include <string>
#include <vector>

#include "dep/core/types.h"
#include "dep/map/occupancy_map.h"
#include "dep/session/run_record.h"

namespace dep {

struct PlannerData;

/// metrics.json of a run (pretty-printed, keys in a fixed order, numbers rounded to 6 significant
/// digits so the text is stable). `params_json` is a JSON object text added as "params" (may be
/// "{}"). With record.explore set, the exploration metrics are added (docs/explore.md); in
/// deterministic mode every measured figure (CPU time, plan times, replan latency) is null, so
/// the text depends only on (scenario, planner, params, seed).
[[nodiscard]] std::string metricsJson(const RunRecord& record, const std::string& params_json);
/// coverage.csv: time_s,coverage,explored_volume_m3.
[[nodiscard]] std::string coverageCsv(const RunRecord& record);
/// trajectory.csv: time_s,x_m,y_m,z_m,yaw_rad,vx_mps,vy_mps,vz_mps.
[[nodiscard]] std::string trajectoryCsv(const RunRecord& record);

/// timing.json of an exploration run: every measured, machine-dependent figure (planner CPU time,
/// plan and replan times, replan latency, the session's own CPU time, wall time, each call) in
/// both compute modes. Requires record.explore.
[[nodiscard]] std::string timingJson(const RunRecord& record);

/// Writes metrics.json, coverage.csv, trajectory.csv and map.bt into `dir` (created if needed).
/// Every file goes through a temporary and a rename: a failure leaves no half-written file.
void writeRunOutputs(const RunRecord& record, const OccupancyMap& map,
                     const std::string& params_json, const std::filesystem::path& dir);

/// Writes an exploration run into `dir` (created if needed): coverage.csv, trajectory.csv, map.bt,
/// timing.json, roadmap.png (the final map, `planner_data` and the flown trajectory) and, last,
/// metrics.json, each through a temporary and a rename. Requires record.explore.
void writeExploreRunOutputs(const RunRecord& record, const OccupancyMap& map,
                            const PlannerData& planner_data, const std::string& params_json,
                            const std::filesystem::path& dir);

/// Reads a waypoint file: CSV lines `x,y,z[,yaw_deg]` in metres/degrees; '#' comments, blank lines
/// and one header line (non-numeric first field) are skipped. A missing yaw faces the direction of
/// travel. Throws ConfigError naming file:line for anything else, or for fewer than 1 waypoint.
[[nodiscard]] std::vector<Pose> readWaypointsCsv(const std::filesystem::path& file);

}  // namespace dep
