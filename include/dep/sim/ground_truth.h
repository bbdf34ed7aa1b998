#pragma once
/// @file Ground truth the planners never see: collisions, clearance and the coverage reference.

#include <cstdint>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/core/robot_params.h"
#include "dep/geometry/voxel_lattice.h"
#include "dep/sim/ray_scene.h"
#include "dep/sim/walker.h"

namespace dep {

/// Ground-truth occupancy of the static geometry at map resolution over a voxel range: a voxel is
/// occupied if any static triangle intersects its closed cube.
struct TruthGrid {
  VoxelLattice lattice{0.2};
  VoxelBlockRange range;
  std::vector<std::uint8_t> occupied;  ///< 1 = occupied, per range.linear(index)

  [[nodiscard]] bool isOccupied(const VoxelIndex& i) const {
    return range.contains(i) && occupied[static_cast<std::size_t>(range.linear(i))] != 0;
  }
};

/// The observable set O: reachable free voxels (flood fill from the start, 6-connected, through
/// voxels where the robot box fits, inside the bounds, then every free voxel the robot box covers
/// at those positions) united with the occupied voxels 26-adjacent to them.
struct ObservableSet {
  VoxelLattice lattice{0.2};
  VoxelBlockRange range;
  std::vector<std::uint8_t> member;  ///< 1 = in O, per range.linear(index)
  std::vector<VoxelIndex> voxels;    ///< the members, in increasing linear order
  std::int64_t free_count = 0;       ///< members that are free
  std::int64_t occupied_count = 0;   ///< members that are occupied
};

/// Computes and holds the ground truth for one scenario.
class GroundTruth {
 public:
  /// `bounds` are the exploration bounds; grids cover them at `resolution_m`.
  GroundTruth(const RayScene& scene, const RobotParams& robot, const Aabb& bounds,
              double resolution_m);

  [[nodiscard]] const TruthGrid& grid() const { return grid_; }
  /// O for a start position; throws ConfigError if the robot box does not fit at the start.
  [[nodiscard]] ObservableSet observableSet(const Vec3& start_m) const;

  /// True if the robot box centred at p intersects a static triangle.
  [[nodiscard]] bool collidesStatic(const Vec3& p) const;
  /// True if the robot box centred at p intersects any walker box.
  [[nodiscard]] bool collidesWalker(const Vec3& p, const std::vector<Walker>& walkers) const;
  /// Distance from the robot box at p to the nearest static surface, up to max_m.
  [[nodiscard]] double staticClearance(const Vec3& p, double max_m) const;
  /// Distance from the robot box at p to the nearest walker box (+inf without walkers).
  [[nodiscard]] double walkerClearance(const Vec3& p, const std::vector<Walker>& walkers) const;
  /// The robot body at p.
  [[nodiscard]] Aabb robotBox(const Vec3& p) const {
    return Aabb::fromCenterSize(p, robot_.size_m);
  }

 private:
  const RayScene& scene_;
  RobotParams robot_;
  Aabb bounds_;
  TruthGrid grid_;
};

}  // namespace dep
