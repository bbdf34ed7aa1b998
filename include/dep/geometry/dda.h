#pragma once
/// @file 3D digital differential analyser (Amanatides & Woo): the voxels a segment passes through.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <type_traits>

#include "dep/geometry/voxel_lattice.h"

namespace dep {

namespace detail {

/// Per-axis stepping state shared by the traversal functions. Axes are stored in tie-break order:
/// those stepping towards + first, then those stepping towards -, each group in x, y, z order.
struct DdaSetup {
  int axis[3];        // axis of slot s
  int step[3];        // +1, -1 or 0 per slot
  int left[3];        // voxels still to step per slot
  double t_max[3];    // segment parameter of the next face crossing per slot
  double t_delta[3];  // parameter between crossings per slot
  int steps = 0;      // total steps (Manhattan distance between the end voxels)

  DdaSetup(double res, const VoxelIndex& start, const VoxelIndex& end, const Vec3& from,
           const Vec3& to) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const Vec3 d = to - from;
    int s = 0;
    for (int pass = 0; pass < 2; ++pass) {
      for (int a = 0; a < 3; ++a) {
        const bool positive = end[a] > start[a];
        if ((pass == 0) != positive) continue;
        axis[s] = a;
        left[s] = std::abs(end[a] - start[a]);
        steps += left[s];
        if (left[s] == 0) {
          // Same voxel on this axis: never step it, whatever rounding says (this also keeps a
          // `to` lying exactly on the lower face of its voxel from stepping past it).
          step[s] = 0;
          t_max[s] = kInf;
          t_delta[s] = kInf;
        } else if (positive) {
          step[s] = 1;
          t_max[s] = ((start[a] + 1) * res - from[a]) / d[a];
          t_delta[s] = res / d[a];
        } else {
          step[s] = -1;
          t_max[s] = (start[a] * res - from[a]) / d[a];
          t_delta[s] = -res / d[a];
        }
        ++s;
      }
    }
  }
};

}  // namespace detail

/// Calls `visit(const VoxelIndex&)` for the voxels of `lattice` that the closed segment
/// [from, to] passes through, in order from `from`'s voxel to `to`'s voxel. `visit` may return
/// `false` to stop early (a void-returning visitor visits all).
///
/// Contract (voxels are half-open, voxel i covers [i*res, (i+1)*res) per axis):
/// - the first voxel is lattice.indexOf(from) and the last is lattice.indexOf(to); every voxel
///   whose half-open box contains a point of the segment is visited, each voxel at most once;
/// - consecutive voxels share a face and every step moves one axis towards `to`'s voxel, so the
///   number of voxels is 1 + the Manhattan distance between the end voxels;
/// - ties: where the segment crosses an edge or a corner of the lattice exactly (two or three
///   faces at the same parameter), the traversal steps one axis at a time: first the axes moving
///   towards +, then those moving towards -, each group in x, y, z order. The crossing point
///   then lies in a visited voxel, and the one or two extra voxels stepped through only touch the
///   segment on their boundary. A segment lying in a face plane belongs to the voxel on the +
///   side. Near-ties within rounding error may be resolved either way.
/// Complexity: O(number of voxels visited); no allocation.
template <typename Visitor>
void traverseSegment(const VoxelLattice& lattice, const Vec3& from, const Vec3& to,
                     Visitor&& visit) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  VoxelIndex idx = lattice.indexOf(from);
  const VoxelIndex end = lattice.indexOf(to);
  detail::DdaSetup s(lattice.resolution(), idx, end, from, to);
  for (int n = 0;; ++n) {
    if constexpr (std::is_same_v<decltype(visit(idx)), bool>) {
      if (!visit(static_cast<const VoxelIndex&>(idx))) return;
    } else {
      visit(static_cast<const VoxelIndex&>(idx));
    }
    if (n >= s.steps) return;
    int k = 0;
    if (s.t_max[1] < s.t_max[k]) k = 1;
    if (s.t_max[2] < s.t_max[k]) k = 2;
    idx[s.axis[k]] += s.step[k];
    s.t_max[k] = --s.left[k] == 0 ? kInf : s.t_max[k] + s.t_delta[k];
  }
}

/// As traverseSegment, but for voxels of the dense block `block`, reporting each voxel's linear
/// index block.linear(i) to `visit(std::int64_t)`, with the same voxel sequence. The segment's
/// end voxels are clamped into the block (so a segment clipped to the block's metric box may end
/// exactly on its upper faces); all visited voxels are then inside the block. Faster than
/// traverseSegment on dense grids: no index arithmetic per voxel.
template <typename Visitor>
void traverseSegmentInBlock(const VoxelLattice& lattice, const VoxelBlockRange& block,
                            const Vec3& from, const Vec3& to, Visitor&& visit) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const VoxelIndex hi = block.min + block.dims - VoxelIndex::Ones();
  const VoxelIndex start = lattice.indexOf(from).cwiseMax(block.min).cwiseMin(hi);
  const VoxelIndex end = lattice.indexOf(to).cwiseMax(block.min).cwiseMin(hi);
  const detail::DdaSetup s(lattice.resolution(), start, end, from, to);
  const std::int64_t stride[3] = {1, block.dims.x(),
                                  static_cast<std::int64_t>(block.dims.x()) * block.dims.y()};
  // Scalars rather than arrays indexed by the axis keep the loop state in registers.
  const std::int64_t l0 = s.step[0] * stride[s.axis[0]];
  const std::int64_t l1 = s.step[1] * stride[s.axis[1]];
  const std::int64_t l2 = s.step[2] * stride[s.axis[2]];
  double t0 = s.t_max[0], t1 = s.t_max[1], t2 = s.t_max[2];
  int c0 = s.left[0], c1 = s.left[1], c2 = s.left[2];
  std::int64_t k = block.linear(start);
  for (int n = 0;; ++n) {
    if constexpr (std::is_same_v<decltype(visit(k)), bool>) {
      if (!visit(static_cast<std::int64_t>(k))) return;
    } else {
      visit(static_cast<std::int64_t>(k));
    }
    if (n >= s.steps) return;
    // Smallest t_max, ties to the earlier slot (as traverseSegment).
    if (t0 <= t1 && t0 <= t2) {
      k += l0;
      t0 = --c0 == 0 ? kInf : t0 + s.t_delta[0];
    } else if (t1 <= t2) {
      k += l1;
      t1 = --c1 == 0 ? kInf : t1 + s.t_delta[1];
    } else {
      k += l2;
      t2 = --c2 == 0 ? kInf : t2 + s.t_delta[2];
    }
  }
}

}  // namespace dep
