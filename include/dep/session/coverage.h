#pragma once
/// @file Coverage of the observable set O by a map: the exploration progress measure.

#include <cstdint>
#include <vector>

#include "dep/map/occupancy_map.h"
#include "dep/sim/ground_truth.h"

namespace dep {

/// Tracks |O ∩ known(map)| / |O| incrementally. Known voxels never become unknown again during
/// integration, so each voxel of O is counted once, when it is first seen known.
class CoverageTracker {
 public:
  /// `observable` must be on the map's lattice (same resolution).
  explicit CoverageTracker(ObservableSet observable);

  /// Counts the O voxels inside `update.changed` that are known in `map`. O(voxels in the range).
  void update(const OccupancyMap& map, const MapUpdate& update);
  /// Recounts from scratch over all of O. O(|O|).
  void recount(const OccupancyMap& map);

  /// Fraction of O known, in [0, 1]; 1 for an empty O.
  [[nodiscard]] double coverage() const;
  [[nodiscard]] std::int64_t covered() const { return covered_; }
  [[nodiscard]] std::int64_t size() const {
    return static_cast<std::int64_t>(observable_.voxels.size());
  }
  [[nodiscard]] const ObservableSet& observable() const { return observable_; }

 private:
  ObservableSet observable_;
  std::vector<std::uint8_t> counted_;  // per observable_.range.linear(): already counted
  std::int64_t covered_ = 0;
};

/// The observable floor area A_obs [m^2]: the area of O's voxel columns (the xy cells holding at
/// least one member), for the loose lower bound below.
[[nodiscard]] double observableArea_m2(const ObservableSet& observable);

/// The loose lower bound on exploration time of ../shared/docs/baselines.md [s]: a path of length
/// L with sensor range r sees at most 2 r L + pi r^2 of floor, so covering A_obs needs
/// L >= (A_obs - pi r^2) / (2 r), flown at max_speed at best (0 when A_obs <= pi r^2).
[[nodiscard]] double lowerBoundTime_s(double area_m2, double range_m, double max_speed_mps);

/// Brute-force coverage for tests: fraction of O's voxels known in `map`.
[[nodiscard]] double computeCoverage(const OccupancyMap& map, const ObservableSet& observable);

}  // namespace dep
