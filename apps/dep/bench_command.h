#pragma once
// `dep bench` and `dep report` (docs/benchmarking.md).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace depcli {

/// Global flags passed on to every episode's `dep explore`.
struct ChildGlobals {
  std::string worlds_dir;
  bool strict = false;
  bool quiet = false;
};

struct BenchArgs {
  std::string preset;
  std::string scenarios;  ///< comma-separated
  std::string planners;   ///< comma-separated
  int seeds = 0;          ///< seeds 1..N
  std::vector<std::uint64_t> seed_list;
  int jobs = 1;
  std::string shard;
  std::string out = "bench-out";
  std::string params_file;
  std::vector<std::string> overrides;
  std::optional<double> max_time_s;
  bool deterministic = false;
  bool no_report = false;
};

struct ReportArgs {
  std::vector<std::string> dirs;
  std::string out;  ///< default: the first folder
  bool no_plots = false;
};

/// Prints the registered planners and the bench variants.
int runPlannersCommand();

/// Runs the sweep; 0 when every episode finished, 1 when some failed (their logs are named).
/// Throws dep::ConfigError for bad options.
int runBenchCommand(const ChildGlobals& g, const BenchArgs& a);

/// Writes results.jsonl, report.md and the plots. Throws dep::ConfigError for bad folders.
int runReportCommand(const ChildGlobals& g, const ReportArgs& a);

}  // namespace depcli
