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
  Vec3 start_m = Vec3::Zero();       ///< the start position O was computed for
};

/// Computes and holds the ground truth for one scenario. Holds a reference to `scene`, which must
/// outlive it. Const queries are thread-safe under the same rule as RayScene's.
///
/// Conventions: voxel cubes are closed ([i*res, (i+1)*res] on each axis) for occupancy, so a
/// triangle lying exactly on a voxel face occupies the voxels on both sides; triangles are the
/// float-precision vertices of the static mesh. The robot body is RobotParams::size_m, axis-aligned
/// (yaw is ignored: the default 0.4 x 0.4 footprint is square), centred on the position.
class GroundTruth {
 public:
  /// `bounds` are the exploration bounds; grids cover them at `resolution_m` (TruthGrid::range =
  /// VoxelBlockRange::covering(bounds)). Rasterises every static triangle over the voxels its
  /// bounding box touches (exact test). Throws ConfigError for empty bounds or a resolution <= 0.
  GroundTruth(const RayScene& scene, const RobotParams& robot, const Aabb& bounds,
              double resolution_m);

  /// Static occupancy over the bounds.
  [[nodiscard]] const TruthGrid& grid() const { return grid_; }
  /// O for a start position; throws ConfigError if the robot box does not fit at the start.
  ///
  /// Details: a voxel is traversable if its centre lies in the bounds (closed) and the robot box
  /// centred there touches no static triangle (exact). The flood fill starts from the start's
  /// voxel, or, if that one is not traversable, from the neighbouring (26) traversable voxels the
  /// robot can reach in a straight line (the bounding box of the two robot boxes is free). Steps
  /// are 6-connected; when the robot is smaller than a voxel on some axis, a step also requires
  /// the swept box to be free. Every free voxel of the grid that the robot box covers with
  /// positive volume at a reached centre is in O, and so is every occupied voxel 26-adjacent to
  /// one of those. O(voxels + triangles * voxels per triangle).
  [[nodiscard]] ObservableSet observableSet(const Vec3& start_m) const;

  /// True if the robot box centred at p intersects a static triangle (closed sets, exact).
  [[nodiscard]] bool collidesStatic(const Vec3& p) const;
  /// True if the robot box centred at p intersects any walker box (closed sets).
  [[nodiscard]] bool collidesWalker(const Vec3& p, const std::vector<Walker>& walkers) const;
  /// Distance from the robot box at p to the nearest static surface, up to max_m (exact
  /// box-triangle distance, RayScene::distanceToStatic(Aabb, ...); 0 in contact).
  [[nodiscard]] double staticClearance(const Vec3& p, double max_m) const;
  /// Distance from the robot box at p to the nearest walker box (+inf without walkers).
  [[nodiscard]] double walkerClearance(const Vec3& p, const std::vector<Walker>& walkers) const;
  /// The robot body at p.
  [[nodiscard]] Aabb robotBox(const Vec3& p) const {
    return Aabb::fromCenterSize(p, robot_.size_m);
  }
  /// The exploration bounds.
  [[nodiscard]] const Aabb& bounds() const { return bounds_; }
  /// The robot whose body is tested.
  [[nodiscard]] const RobotParams& robot() const { return robot_; }

 private:
  const RayScene& scene_;
  RobotParams robot_;
  Aabb bounds_;
  TruthGrid grid_;
};

}  // namespace dep
