#pragma once
/// @file 3D digital differential analyser (Amanatides & Woo): the voxels a segment passes through.

#include <cmath>
#include <limits>
#include <type_traits>

#include "dep/geometry/voxel_lattice.h"

namespace dep {

/// Calls `visit(const VoxelIndex&)` for every voxel of `lattice` that the segment [from, to]
/// intersects with positive length, in order from `from`'s voxel to `to`'s voxel. `visit` may
/// return `false` to stop early (a void-returning visitor visits all). When the segment passes
/// exactly through an edge or corner the traversal steps one axis at a time, so consecutive voxels
/// always share a face. Complexity: O(number of voxels visited).
template <typename Visitor>
void traverseSegment(const VoxelLattice& lattice, const Vec3& from, const Vec3& to,
                     Visitor&& visit) {
  const double res = lattice.resolution();
  VoxelIndex idx = lattice.indexOf(from);
  const VoxelIndex end = lattice.indexOf(to);
  const Vec3 d = to - from;
  int step[3];
  double t_max[3];
  double t_delta[3];
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0.0) {
      step[a] = 1;
      t_max[a] = ((idx[a] + 1) * res - from[a]) / d[a];
      t_delta[a] = res / d[a];
    } else if (d[a] < 0.0) {
      step[a] = -1;
      t_max[a] = (idx[a] * res - from[a]) / d[a];
      t_delta[a] = -res / d[a];
    } else {
      step[a] = 0;
      t_max[a] = kInf;
      t_delta[a] = kInf;
    }
  }
  // Bounded by the Manhattan distance between the end voxels, so rounding can never loop forever.
  const int max_steps =
      std::abs(end.x() - idx.x()) + std::abs(end.y() - idx.y()) + std::abs(end.z() - idx.z());
  for (int n = 0;; ++n) {
    if constexpr (std::is_same_v<decltype(visit(idx)), bool>) {
      if (!visit(static_cast<const VoxelIndex&>(idx))) return;
    } else {
      visit(static_cast<const VoxelIndex&>(idx));
    }
    if (n >= max_steps) return;
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    if (t_max[a] > 1.0) return;
    idx[a] += step[a];
    t_max[a] += t_delta[a];
  }
}

}  // namespace dep
