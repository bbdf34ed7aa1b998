#pragma once
/// @file Collision checks of the robot's box against the occupancy map: planners fly only through
/// space the map knows to be free.

#include <string>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/core/robot_params.h"
#include "dep/core/types.h"
#include "dep/geometry/voxel_lattice.h"

namespace dep {

class OccupancyMap;
class Esdf;

/// Parameters of the collision check.
struct CollisionParams {
  /// Added to the robot box on every side [m], default 0.0 (the box itself; clearance beyond it is
  /// the planners' business, through clearance_m()). With the default 0.4 x 0.4 x 0.3 m box and
  /// 0.2 m voxels the checked footprint is 2-3 voxels per axis.
  double safety_margin_m = 0.0;
  /// How far above and below the margin-grown box no voxel may be occupied [m], default 0.0.
  /// Unknown voxels are allowed there (the camera never sees straight above or below the robot).
  /// The top of a fence or a table, and a roof, are seen edge-on by a level camera: the voxel
  /// holding the top is crossed by many rays that pass just over it and hit by few, so the map
  /// often calls it free, and up to a voxel of surface hides in it. A box allowed to rest on the
  /// last occupied voxel then sits inside the fence's top.
  double vertical_extra_m = 0.0;

  /// Throws ConfigError naming the field (prefixed by `prefix`): safety_margin_m and
  /// vertical_extra_m in [0, 10].
  void validate(const std::string& prefix = "collision") const;
};

/// Answers "may the robot be here / fly this segment" against an OccupancyMap, with the robot as
/// an axis-aligned box (RobotParams::size_m grown by the safety margin; yaw is ignored, so the
/// box should bound the robot at every heading).
///
/// A voxel is in the robot's footprint if it overlaps the box with positive volume (a box face
/// lying exactly on a voxel face does not touch the next voxel). A position is free if its centre
/// lies inside the map's bounds() and every footprint voxel is known FREE: unknown voxels, and
/// voxels outside the map's grid, are not free. With vertical_extra_m > 0 the box grown on z by
/// it (clearHalfExtent_m()) must also hold no occupied voxel; segments likewise (one sweep of the
/// grown box, each voxel it touches that the plain sweep does not is only tested for occupancy).
///
/// Segments are checked exactly, not by sampling: the box swept along a segment overlaps voxel V
/// iff the segment meets V grown by the box's half extent, and the footprint changes only when a
/// box face crosses a lattice plane. segmentFree() walks those crossings in order (a DDA of the
/// box's six faces) and checks only the slab of voxels each leading face enters, so every voxel
/// the sweep touches is checked exactly once. Coincident crossings are resolved trailing faces
/// first, with a tolerance of 1e-9 of the segment, so a voxel touched only within 1e-9 of the
/// segment's length at a corner may be skipped; nothing larger is.
///
/// The checker reads the map live (it keeps a reference), so it always sees the current map. All
/// queries are const and may run concurrently with each other, not with map updates.
class CollisionChecker {
 public:
  /// A checker of `robot`'s box on `map`, and clearance from `esdf` when given (may be null).
  /// Both must outlive the checker. Throws ConfigError for bad robot or collision params.
  CollisionChecker(const OccupancyMap& map, const RobotParams& robot,
                   const CollisionParams& params = {}, const Esdf* esdf = nullptr);

  /// True if the robot box centred at `p` (world frame [m]) is free (see the class comment).
  /// O(footprint voxels), stops at the first voxel that is not free.
  [[nodiscard]] bool isFree(const Vec3& p) const;
  /// True if both ends lie inside the map's bounds and every voxel the box touches while its
  /// centre moves along the closed segment [a, b] is known free. O(voxels swept), early exit.
  [[nodiscard]] bool segmentFree(const Vec3& a, const Vec3& b) const;
  /// True if every consecutive segment of `points` is free (a single point: isFree).
  [[nodiscard]] bool pathFree(const std::vector<Vec3>& points) const;

  /// Every voxel the box touches while its centre moves along [a, b], whatever its state and
  /// whether inside the grid or not, into `out` (cleared first), each voxel once, in sweep order.
  /// The set segmentFree() requires known free (not the vertical extra); for tests, tools and
  /// pictures. Empty for non-finite ends.
  void sweptVoxels(const Vec3& a, const Vec3& b, std::vector<VoxelIndex>& out) const;
  /// The voxels of the footprint at `p` (whatever their state) into `out` (cleared first).
  void footprintVoxels(const Vec3& p, std::vector<VoxelIndex>& out) const;

  /// True if an ESDF was given.
  [[nodiscard]] bool hasEsdf() const { return esdf_ != nullptr; }
  /// Distance from `p` to the nearest occupied voxel [m] (the ESDF, trilinearly interpolated; see
  /// Esdf), or +infinity without an ESDF. This is the centre's clearance: subtract the box's half
  /// extent for the body's.
  [[nodiscard]] double clearance_m(const Vec3& p) const;
  /// Smallest clearance_m() along [a, b], sampled at most half a voxel apart (both ends included).
  [[nodiscard]] double segmentClearance_m(const Vec3& a, const Vec3& b) const;

  /// Half extents of the checked box (half the robot size plus the margin) [m].
  [[nodiscard]] const Vec3& halfExtent_m() const { return half_m_; }
  /// Half extents of the box that must hold no occupied voxel: halfExtent_m() grown on z by
  /// vertical_extra_m [m].
  [[nodiscard]] const Vec3& clearHalfExtent_m() const { return clear_half_m_; }
  /// The region the robot centre must stay in (the map's bounds).
  [[nodiscard]] const Aabb& bounds() const { return bounds_; }
  /// The map checked against.
  [[nodiscard]] const OccupancyMap& map() const { return map_; }
  /// The parameters (validated).
  [[nodiscard]] const CollisionParams& params() const { return params_; }

 private:
  const OccupancyMap& map_;
  const Esdf* esdf_;
  CollisionParams params_;
  Vec3 half_m_;
  Vec3 clear_half_m_;
  Aabb bounds_;
  double inv_res_;
  Vec3 half_vox_;  // half extents in voxel units
  Vec3 clear_half_vox_;
};

}  // namespace dep
