#pragma once
/// @file `dep report`: reads the episodes of one or more bench folders (shards merge by listing
/// them all), writes results.jsonl (one row per episode) and report.md (the paper's Tables IV and
/// V, replanning, collisions, compute). docs/benchmarking.md gives the row schema.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dep/bench/bench.h"

namespace dep {

/// One finished episode, as read from its metrics.json and timing.json.
struct BenchRow {
  BenchRun run;
  std::filesystem::path dir;                 ///< the episode's folder
  std::string status;                        ///< complete | stuck | time_limit
  double duration_s = 0.0;                   ///< simulated time the episode ran
  std::optional<double> exploration_time_s;  ///< until the planner declared completion
  std::map<std::string, std::optional<double>> time_to_coverage_s;  ///< "0.90" -> s or none
  double coverage_final = 0.0;
  double path_length_m = 0.0;
  double mean_speed_mps = 0.0;
  double compute_time_s = 0.0;  ///< measured CPU time of all plan() calls (timing.json)
  double wall_time_s = 0.0;
  int iterations = 0;
  int replans = 0;
  int static_collisions = 0;
  int dynamic_collisions = 0;
  std::optional<double> min_walker_clearance_m;
  std::optional<double> opt_time_ratio, opt_length_ratio, opt_distance_ratio;
  /// The scenario's loose lower bound on exploration time (metrics.json reference.t_min_s;
  /// none in episodes written before it existed).
  std::optional<double> t_min_s;
  std::vector<double> plan_ms;    ///< measured CPU time of every full iteration [ms]
  std::vector<double> replan_ms;  ///< ... of every replan [ms]
  std::string compute_mode;       ///< measured | deterministic
  /// Set when bench wrote this episode as a copy of a seed-independent run at that seed (its
  /// measured times are the source's).
  std::optional<std::uint64_t> replicated_from_seed;
  std::string version;
  std::string params_json;   ///< metrics.json "params", compact JSON text
  std::string machine_json;  ///< the folder's bench.json machine, compact JSON ("{}" if none)

  /// exploration_time_s when the planner declared completion, else the time the episode ran.
  [[nodiscard]] double timeOrDuration_s() const { return exploration_time_s.value_or(duration_s); }
};

/// Reads one episode folder (runs/<scenario>/<planner>/<seed>). Throws ConfigError naming the
/// file and field when metrics.json or timing.json is missing or malformed.
[[nodiscard]] BenchRow readBenchRow(const std::filesystem::path& run_dir, const BenchRun& run);

/// What collectBenchRows found.
struct BenchRows {
  std::vector<BenchRow> rows;           ///< sorted by scenario, planner, seed
  std::vector<std::string> unfinished;  ///< episode folders without metrics.json
  std::vector<std::string> duplicates;  ///< episodes found in more than one folder (first kept)
};

/// Every finished episode under DIR/runs of each folder in `dirs`. Throws ConfigError naming a
/// folder that does not exist or holds no runs/ folder, and any malformed episode file.
[[nodiscard]] BenchRows collectBenchRows(const std::vector<std::filesystem::path>& dirs);

/// results.jsonl: one JSON object per row, in row order (schema: docs/benchmarking.md).
[[nodiscard]] std::string resultsJsonl(const std::vector<BenchRow>& rows,
                                       const std::filesystem::path& relative_to);

/// Mean and sample standard deviation (0 for one value); nothing for none.
struct MeanStd {
  double mean = 0.0;
  double std = 0.0;
  std::size_t count = 0;
};
[[nodiscard]] std::optional<MeanStd> meanStd(const std::vector<double>& values);

/// report.md for `found` (the folders' names are listed in its head). `plots` are image files
/// (relative to report.md) to embed, with a caption each; `plot_note` says why there are none.
[[nodiscard]] std::string reportMarkdown(
    const BenchRows& found, const std::vector<std::filesystem::path>& dirs,
    const std::vector<std::pair<std::string, std::string>>& plots, const std::string& plot_note);

}  // namespace dep
