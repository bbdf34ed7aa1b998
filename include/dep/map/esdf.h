#pragma once
/// @file A Euclidean signed distance field over an OccupancyMap, exact within a cap and updated
/// incrementally from each MapUpdate.

#include <cstdint>
#include <string>
#include <vector>

#include "dep/core/types.h"
#include "dep/geometry/voxel_lattice.h"
#include "dep/map/occupancy_map.h"

namespace dep {

/// Parameters of the distance field.
struct EsdfParams {
  /// Distances are exact up to this value and reported as +/- this value beyond it [m],
  /// default 2.0 (well above the planners' safety margins; the cost of an update grows with it).
  double max_distance_m = 2.0;
  /// Whether unknown voxels count as obstacles, default false: the planners check unknown space
  /// separately (and DEP flies towards it), so the field measures clearance to what was seen.
  bool unknown_as_occupied = false;

  /// Throws ConfigError naming the field (prefixed by `prefix`): max_distance_m in (0, 100]
  /// (the Esdf constructor also rejects caps above 500 voxels).
  void validate(const std::string& prefix = "esdf") const;
};

/// Signed Euclidean distance field on the map's voxel grid.
///
/// Semantics, per voxel of the map's grid (obstacle = occupied, or occupied-or-unknown when
/// unknown_as_occupied is set):
/// - a non-obstacle voxel holds the distance between its centre and the nearest obstacle voxel
///   centre (>= one resolution), or +max_distance_m if that is farther or there is none;
/// - an obstacle voxel holds minus the distance between its centre and the nearest non-obstacle
///   voxel centre (<= minus one resolution), or -max_distance_m beyond the cap. So trilinear
///   interpolation crosses zero halfway between an obstacle centre and a free centre, i.e. on the
///   voxel face, and the gradient points out of obstacles on both sides of the surface.
/// Only voxels inside the grid take part (outside the grid is neither obstacle nor free). Which
/// voxels are obstacles is read from the map at each update, so an Esdf stays valid as long as
/// every MapUpdate of its map reaches update() (directly or merged).
///
/// Updates: an exact separable squared-distance transform (Felzenszwalb & Huttenlocher) in integer
/// voxel units, recomputed over the changed voxels' box inflated by the cap, reading the map over
/// that box inflated by the cap again. Values are exact (integer squared distances, then a square
/// root), not approximations. Not thread-safe for updates; const queries may run concurrently.
class Esdf {
 public:
  /// Builds the field for `map` (a full compute). Throws ConfigError ("esdf.*") for bad params.
  explicit Esdf(const OccupancyMap& map, const EsdfParams& params = {});

  /// The (validated) parameters.
  [[nodiscard]] const EsdfParams& params() const { return params_; }
  /// The map's lattice.
  [[nodiscard]] const VoxelLattice& lattice() const { return lattice_; }
  /// The voxels of the field (the map's grid).
  [[nodiscard]] const VoxelBlockRange& range() const { return range_; }

  /// Brings the field up to date after `update` was applied to `map` (the same map, or one with
  /// the same grid; several updates may be merged first). Returns the voxels recomputed (count 0
  /// if nothing could have changed). Cost: O(box of the change inflated by 2 * max_distance_m).
  VoxelBlockRange update(const OccupancyMap& map, const MapUpdate& update);
  /// Recomputes the whole field from `map`.
  void recompute(const OccupancyMap& map);

  /// Signed distance at a voxel centre [m] (see the class comment); outside the grid, the value
  /// of the nearest grid voxel. O(1).
  [[nodiscard]] double distance(const VoxelIndex& index) const;
  /// Signed distance at a world point [m], trilinearly interpolated between the 8 surrounding
  /// voxel centres (clamped to the grid, so the field is constant outside it). O(1).
  [[nodiscard]] double distance(const Vec3& point_m) const;
  /// Gradient of the interpolated distance at a world point [m/m] (zero where it is flat, e.g.
  /// beyond the cap). O(1).
  [[nodiscard]] Vec3 gradient(const Vec3& point_m) const;
  /// Interpolated distance [m] and its gradient at a world point in one lookup.
  double distanceAndGradient(const Vec3& point_m, Vec3& gradient) const;

  /// The stored value at a voxel as a signed squared distance in voxel units (negative inside
  /// obstacles), capped at +/- capSquaredVoxels(). For tests and tools.
  [[nodiscard]] std::int32_t squaredVoxels(const VoxelIndex& index) const;
  /// The smallest squared voxel distance n with sqrt(n) * resolution >= max_distance_m.
  [[nodiscard]] std::int32_t capSquaredVoxels() const { return cap_sq_; }

 private:
  void computeRegion(const OccupancyMap& map, const VoxelBlockRange& out);
  void checkGrid(const OccupancyMap& map) const;
  [[nodiscard]] double valueAt(const VoxelIndex& clamped) const;
  [[nodiscard]] VoxelIndex clampIndex(const VoxelIndex& index) const;

  EsdfParams params_;
  VoxelLattice lattice_;
  VoxelBlockRange range_;
  std::int32_t cap_sq_ = 0;       // squared voxel distances >= this read as the cap
  int margin_vox_ = 0;            // inflation radius in voxels
  std::vector<double> sqrt_lut_;  // |value| -> metres, capped
  std::vector<std::int32_t> sq_;  // signed squared voxel distance per voxel

  // Scratch for computeRegion (kept to avoid per-update allocation).
  std::vector<std::uint8_t> obstacle_;
  std::vector<std::int32_t> pass1_, pass2_, out_pos_, out_neg_;
  std::vector<std::int32_t> line_f_, line_out_, env_v_;
  std::vector<double> env_z_;
};

}  // namespace dep
