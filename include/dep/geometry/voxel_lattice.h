#pragma once
/// @file The voxel lattice every DEP grid uses: cubes of side `resolution_m` whose corners are at
/// integer multiples of the resolution (the lattice is anchored at the world origin), so the
/// simulator's ground-truth grids and the planners' maps index the same voxels.

#include <cmath>
#include <cstdint>

#include "dep/core/aabb.h"
#include "dep/core/types.h"

namespace dep {

/// Integer voxel coordinates: voxel i covers [i*res, (i+1)*res) on each axis.
using VoxelIndex = Eigen::Vector3i;

/// Maps between metric points and voxel indices for one resolution.
class VoxelLattice {
 public:
  explicit VoxelLattice(double resolution_m) : res_(resolution_m), inv_res_(1.0 / resolution_m) {}

  [[nodiscard]] double resolution() const { return res_; }
  [[nodiscard]] VoxelIndex indexOf(const Vec3& p) const {
    return {static_cast<int>(std::floor(p.x() * inv_res_)),
            static_cast<int>(std::floor(p.y() * inv_res_)),
            static_cast<int>(std::floor(p.z() * inv_res_))};
  }
  [[nodiscard]] Vec3 center(const VoxelIndex& i) const {
    return (i.cast<double>().array() + 0.5) * res_;
  }
  [[nodiscard]] Aabb voxelBox(const VoxelIndex& i) const {
    const Vec3 lo = i.cast<double>() * res_;
    return {lo, lo + Vec3::Constant(res_)};
  }

 private:
  double res_;
  double inv_res_;
};

/// A dense box of voxels [min, min + dims) on a lattice, with a row-major linear index
/// (x fastest). Used for dense arrays over a region.
struct VoxelBlockRange {
  VoxelIndex min = VoxelIndex::Zero();
  VoxelIndex dims = VoxelIndex::Zero();

  /// The smallest voxel range covering `box` on `lattice`.
  static VoxelBlockRange covering(const VoxelLattice& lattice, const Aabb& box) {
    const VoxelIndex lo = lattice.indexOf(box.min);
    // A max exactly on a voxel face does not pull in the next voxel.
    const Vec3 hi_m = box.max - Vec3::Constant(1e-9 * lattice.resolution());
    const VoxelIndex hi = lattice.indexOf(hi_m);
    return {lo, (hi - lo).array() + 1};
  }
  [[nodiscard]] std::int64_t count() const {
    return static_cast<std::int64_t>(dims.x()) * dims.y() * dims.z();
  }
  [[nodiscard]] bool contains(const VoxelIndex& i) const {
    return (i.array() >= min.array()).all() && (i.array() < (min + dims).array()).all();
  }
  [[nodiscard]] std::int64_t linear(const VoxelIndex& i) const {
    const VoxelIndex l = i - min;
    return (static_cast<std::int64_t>(l.z()) * dims.y() + l.y()) * dims.x() + l.x();
  }
  [[nodiscard]] VoxelIndex fromLinear(std::int64_t k) const {
    const int x = static_cast<int>(k % dims.x());
    const std::int64_t r = k / dims.x();
    const int y = static_cast<int>(r % dims.y());
    const int z = static_cast<int>(r / dims.y());
    return min + VoxelIndex(x, y, z);
  }
};

}  // namespace dep
