#include "dep/session/coverage.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

namespace dep {

CoverageTracker::CoverageTracker(ObservableSet observable)
    : observable_(std::move(observable)),
      counted_(static_cast<std::size_t>(observable_.range.count()), 0) {}

void CoverageTracker::update(const OccupancyMap& map, const MapUpdate& update) {
  if (update.changed.count() == 0) return;
  if (std::abs(map.resolution() - observable_.lattice.resolution()) > 1e-12) {
    throw std::invalid_argument("CoverageTracker: map and observable set resolutions differ");
  }
  // Intersect the changed range with O's range.
  const VoxelIndex lo = update.changed.min.cwiseMax(observable_.range.min);
  const VoxelIndex hi = (update.changed.min + update.changed.dims)
                            .cwiseMin(observable_.range.min + observable_.range.dims);
  if ((hi.array() <= lo.array()).any()) return;
  for (int z = lo.z(); z < hi.z(); ++z) {
    for (int y = lo.y(); y < hi.y(); ++y) {
      for (int x = lo.x(); x < hi.x(); ++x) {
        const VoxelIndex v(x, y, z);
        const auto k = static_cast<std::size_t>(observable_.range.linear(v));
        if (observable_.member[k] == 0 || counted_[k] != 0) continue;
        if (map.state(v) != VoxelState::kUnknown) {
          counted_[k] = 1;
          ++covered_;
        }
      }
    }
  }
}

void CoverageTracker::recount(const OccupancyMap& map) {
  std::fill(counted_.begin(), counted_.end(), 0);
  covered_ = 0;
  for (const VoxelIndex& v : observable_.voxels) {
    if (map.state(v) != VoxelState::kUnknown) {
      counted_[static_cast<std::size_t>(observable_.range.linear(v))] = 1;
      ++covered_;
    }
  }
}

double CoverageTracker::coverage() const {
  if (observable_.voxels.empty()) return 1.0;
  return static_cast<double>(covered_) / static_cast<double>(observable_.voxels.size());
}

double observableArea_m2(const ObservableSet& observable) {
  std::set<std::pair<int, int>> columns;
  for (const VoxelIndex& v : observable.voxels) columns.emplace(v.x(), v.y());
  const double res = observable.lattice.resolution();
  return static_cast<double>(columns.size()) * res * res;
}

double lowerBoundTime_s(double area_m2, double range_m, double max_speed_mps) {
  const double length_m =
      std::max(0.0, area_m2 - std::numbers::pi * range_m * range_m) / (2.0 * range_m);
  return length_m / max_speed_mps;
}

double computeCoverage(const OccupancyMap& map, const ObservableSet& observable) {
  if (observable.voxels.empty()) return 1.0;
  std::int64_t known = 0;
  for (const VoxelIndex& v : observable.voxels) {
    if (map.state(v) != VoxelState::kUnknown) ++known;
  }
  return static_cast<double>(known) / static_cast<double>(observable.voxels.size());
}

}  // namespace dep
