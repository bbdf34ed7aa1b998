#pragma once
// Map builders shared by the planning tests and benchmarks: random voxel states, and a
// partially explored "hall" (walls, pillars and boxes, known within a few metres of some
// viewpoints, unknown elsewhere).

#include <algorithm>
#include <cmath>
#include <vector>

#include "dep/core/rng.h"
#include "dep/map/occupancy_map.h"

namespace dep::test {

// Sets every voxel of `map` independently: occupied with p_occupied, free with p_free, else
// unknown.
inline void randomStates(OccupancyMap& map, Rng& rng, double p_free, double p_occupied) {
  const VoxelBlockRange& r = map.range();
  for (std::int64_t k = 0; k < r.count(); ++k) {
    const double u = rng.uniform();
    const VoxelState s = u < p_occupied
                             ? VoxelState::kOccupied
                             : (u < p_occupied + p_free ? VoxelState::kFree : VoxelState::kUnknown);
    map.setState(r.fromLinear(k), s);
  }
}

// The ground truth of a hall inside `bounds`: floor, ceiling and outer walls, `n_boxes` random
// boxes (0.4 - 1.6 m), as an occupied/free flag per voxel of the map's grid.
inline std::vector<char> hallTruth(const OccupancyMap& map, int n_boxes, Rng& rng) {
  const VoxelBlockRange& r = map.range();
  const VoxelLattice& lat = map.lattice();
  const Aabb b = map.bounds();
  std::vector<Aabb> boxes;
  for (int i = 0; i < n_boxes; ++i) {
    const Vec3 size(rng.uniform(0.4, 1.6), rng.uniform(0.4, 1.6), rng.uniform(0.4, 1.6));
    const Vec3 c(rng.uniform(b.min.x(), b.max.x()), rng.uniform(b.min.y(), b.max.y()),
                 b.min.z() + 0.5 * size.z());
    boxes.push_back(Aabb::fromCenterSize(c, size));
  }
  std::vector<char> occ(static_cast<std::size_t>(r.count()), 0);
  for (std::int64_t k = 0; k < r.count(); ++k) {
    const VoxelIndex i = r.fromLinear(k);
    const VoxelIndex l = i - r.min;
    bool o = l.x() == 0 || l.y() == 0 || l.z() == 0 || l.x() == r.dims.x() - 1 ||
             l.y() == r.dims.y() - 1 || l.z() == r.dims.z() - 1;
    const Vec3 c = lat.center(i);
    for (const Aabb& box : boxes) o = o || box.contains(c);
    occ[static_cast<std::size_t>(k)] = o ? 1 : 0;
  }
  return occ;
}

// Clears `truth` (a hallTruth) within `radius_m` of each viewpoint except the outer walls, so the
// robot has room to stand there.
inline void clearAround(const OccupancyMap& map, std::vector<char>& truth,
                        const std::vector<Vec3>& viewpoints, double radius_m) {
  const VoxelBlockRange& r = map.range();
  for (std::int64_t k = 0; k < r.count(); ++k) {
    const VoxelIndex l = r.fromLinear(k) - r.min;
    const bool wall = l.x() == 0 || l.y() == 0 || l.z() == 0 || l.x() == r.dims.x() - 1 ||
                      l.y() == r.dims.y() - 1 || l.z() == r.dims.z() - 1;
    if (wall) continue;
    const Vec3 c = map.lattice().center(r.fromLinear(k));
    for (const Vec3& v : viewpoints) {
      if ((c - v).norm() < radius_m) truth[static_cast<std::size_t>(k)] = 0;
    }
  }
}

// Reveals the truth within `radius_m` of each viewpoint (no occlusion: a cheap stand-in for
// sensing), leaving the rest unknown.
inline void revealAround(OccupancyMap& map, const std::vector<char>& truth,
                         const std::vector<Vec3>& viewpoints, double radius_m) {
  const VoxelBlockRange& r = map.range();
  const VoxelLattice& lat = map.lattice();
  for (std::int64_t k = 0; k < r.count(); ++k) {
    const VoxelIndex i = r.fromLinear(k);
    const Vec3 c = lat.center(i);
    for (const Vec3& v : viewpoints) {
      if ((c - v).norm() <= radius_m) {
        map.setState(
            i, truth[static_cast<std::size_t>(k)] ? VoxelState::kOccupied : VoxelState::kFree);
        break;
      }
    }
  }
}

}  // namespace dep::test
