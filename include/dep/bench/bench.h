#pragma once
/// @file `dep bench`: which episodes a sweep runs (scenarios x planners x seeds, presets, shards),
/// where each one's files go, and what the machine running it is. Running the episodes is the
/// command line's job (one child process per episode); reading and reporting them is
/// dep/bench/report.h. docs/benchmarking.md describes the layout and the formats.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dep/planning/planner_registry.h"

namespace dep {

/// One episode of a sweep.
struct BenchRun {
  std::string scenario;  ///< built-in name or scenario file, as given
  std::string planner;   ///< bench planner name (a registered planner or a variant, see below)
  std::uint64_t seed = 0;
  friend bool operator==(const BenchRun&, const BenchRun&) = default;
};

/// A bench planner name resolved to a registered planner and the parameter overrides that make
/// the variant, e.g. "dep-noopt" = planner "dep" with dep.refine=false (the paper's Fig. 8 left).
struct BenchPlanner {
  std::string name;
  std::string planner;
  std::vector<std::string> overrides;  ///< "key=value", applied after the sweep's own
};

/// The variants bench knows beyond the registry's names: (name, description).
[[nodiscard]] std::vector<std::pair<std::string, std::string>> benchPlannerVariants();

/// Resolves `name` (a registered planner or a variant). Throws ConfigError naming `--planners` and
/// listing the known names for anything else.
[[nodiscard]] BenchPlanner resolveBenchPlanner(const std::string& name,
                                               const PlannerRegistry& registry);

/// A fixed slice of a sweep: run k (0-based, in expandRuns order) belongs to shard
/// (k mod count) + 1, so every shard gets a similar mix of scenarios and planners.
struct BenchShard {
  int index = 1;  ///< 1-based
  int count = 1;
};

/// Parses "i/n" with 1 <= i <= n. Throws ConfigError naming `--shard` otherwise.
[[nodiscard]] BenchShard parseShard(const std::string& text);

/// What a sweep runs and how. Everything that changes a run's result is here, so two sweeps into
/// one folder can be checked to be the same experiment (see sameSettings).
struct BenchSpec {
  std::vector<std::string> scenarios;
  std::vector<std::string> planners;
  std::vector<std::uint64_t> seeds;
  double max_time_s = 1800.0;          ///< simulated time cap per episode [s], default 1800
  bool deterministic = false;          ///< `dep explore --deterministic` for every episode
  std::string params_file;             ///< optional params file for every episode
  std::vector<std::string> overrides;  ///< "key=value" for every episode

  /// Throws ConfigError naming the option for an empty list, a duplicate, a non-positive time.
  void validate() const;
};

/// True when `a` and `b` give the same result for the same episode (time cap, determinism,
/// params file and overrides); the episode lists may differ.
[[nodiscard]] bool sameSettings(const BenchSpec& a, const BenchSpec& b);

/// The named presets: "smoke" (cafe and tunnel, every planner, seeds 1-2, 600 s cap: a few
/// minutes, run by CI) and "paper" (the six built-in scenarios and the six Gazebo worlds, every
/// planner plus dep-noopt, seeds 1-10, 3600 s cap). Both are deterministic. Throws ConfigError
/// naming `--preset` for another name.
[[nodiscard]] BenchSpec benchPreset(const std::string& name, const PlannerRegistry& registry);

/// Every episode, scenario-major, then planner, then seed, in the lists' order.
[[nodiscard]] std::vector<BenchRun> expandRuns(const BenchSpec& spec);

/// The episodes of `shard` (see BenchShard), in order.
[[nodiscard]] std::vector<BenchRun> shardRuns(const std::vector<BenchRun>& runs, BenchShard shard);

/// DIR/runs/<scenario>/<planner>/<seed>; a scenario given as a file is named by its stem.
[[nodiscard]] std::filesystem::path runDirectory(const std::filesystem::path& out,
                                                 const BenchRun& run);

/// True when `run_dir` holds a finished episode (its metrics.json, written last, exists).
[[nodiscard]] bool runFinished(const std::filesystem::path& run_dir);

/// The runs in the order bench starts them: the first run of each (scenario, planner) in `runs`
/// first, then the rest, each part in its order. A seed-independent run (below) is then done
/// before its other seeds come up.
[[nodiscard]] std::vector<BenchRun> leadsFirst(const std::vector<BenchRun>& runs);
/// A finished episode of `run`'s scenario and planner in `out`, at another seed, whose
/// metrics.json says `seed_independent` (deterministic compute, a planner that draws nothing at
/// random, a noise-free camera: docs/benchmarking.md). Its lowest seed, if there is one.
[[nodiscard]] std::optional<std::uint64_t> seedIndependentSource(const std::filesystem::path& out,
                                                                 const BenchRun& run);
/// Writes the episode `run` as a copy of the seed-independent episode `from_seed` of the same
/// scenario and planner: every file copied, "seed" set in metrics.json and timing.json, and
/// metrics.json's "replicated_from_seed" set to `from_seed`. Through `<dir>.partial`, so an
/// interrupted copy leaves no finished-looking folder. Throws ConfigError naming the file when the
/// source cannot be read.
void replicateRun(const std::filesystem::path& out, const BenchRun& run, std::uint64_t from_seed);

/// The machine an episode ran on, for results.jsonl.
struct MachineInfo {
  std::string hostname;
  std::string cpu;  ///< /proc/cpuinfo "model name", or "unknown"
  int cores = 0;    ///< online processors
  double memory_gib = 0.0;
  std::string os;  ///< /etc/os-release PRETTY_NAME, or "unknown"
};

/// Reads the current machine's description (never throws; unknown fields stay "unknown"/0).
[[nodiscard]] MachineInfo currentMachine();

/// DIR/bench.json: the sweep's settings, its machine and version, written when a sweep starts.
void writeBenchManifest(const std::filesystem::path& out, const BenchSpec& spec,
                        const MachineInfo& machine);

/// Reads DIR/bench.json back (settings and machine). Throws ConfigError naming the file and field
/// when it is malformed; returns false when there is none.
bool readBenchManifest(const std::filesystem::path& out, BenchSpec* spec, MachineInfo* machine,
                       std::string* version);

}  // namespace dep
