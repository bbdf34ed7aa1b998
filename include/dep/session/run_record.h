#pragma once
/// @file What one run (a flown path or an exploration) produced, in memory, before it is written.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dep/core/types.h"
#include "dep/sim/simulator.h"

namespace dep {

/// One sample of the vehicle's state.
struct TrajectorySample {
  double time_s = 0.0;
  Pose pose;
  Vec3 velocity_mps = Vec3::Zero();
};

/// One sample of exploration progress.
struct CoverageSample {
  double time_s = 0.0;
  double coverage = 0.0;            ///< fraction of the observable set O known
  double explored_volume_m3 = 0.0;  ///< known volume of the map inside its grid
};

/// The coverage levels reported as time_to_coverage_s.
inline constexpr double kCoverageLevels[] = {0.5, 0.8, 0.9, 0.95, 0.99};

/// Everything a run records. Deterministic content only (no wall-clock figures), so two
/// deterministic runs give identical records.
struct RunRecord {
  std::string scenario;
  std::string mode;     ///< "fly" or "explore"
  std::string planner;  ///< empty for fly
  std::uint64_t seed = 0;
  std::string status;  ///< "complete", "time_limit", ...
  double duration_s = 0.0;
  std::vector<TrajectorySample> trajectory;
  std::vector<CoverageSample> coverage;
  SafetyRecord safety;
  double path_length_m = 0.0;
  std::int64_t frames = 0;
  std::int64_t observable_voxels = 0;
  /// Extra scalar metrics (name, value), written into metrics.json in this order.
  std::vector<std::pair<std::string, double>> extra;

  /// First time the coverage reached `level`, if it did.
  [[nodiscard]] std::optional<double> timeToCoverage(double level) const;
  [[nodiscard]] double finalCoverage() const {
    return coverage.empty() ? 0.0 : coverage.back().coverage;
  }
  [[nodiscard]] double finalExploredVolume_m3() const {
    return coverage.empty() ? 0.0 : coverage.back().explored_volume_m3;
  }
  /// path_length_m / duration_s (0 for a zero-length run).
  [[nodiscard]] double meanSpeed_mps() const;
};

}  // namespace dep
