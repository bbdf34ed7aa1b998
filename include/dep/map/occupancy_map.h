#pragma once
/// @file The planners' knowledge of the world: a dense, bounded log-odds occupancy grid built from
/// depth images, with the voxel classes DEP's gain uses. It is an estimate built from the sensor
/// only; it never sees the simulator's ground truth.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/core/types.h"
#include "dep/geometry/camera_model.h"
#include "dep/geometry/depth_image.h"
#include "dep/geometry/voxel_lattice.h"

namespace dep {

/// What the map believes about one voxel.
enum class VoxelState : std::uint8_t {
  kUnknown,   ///< never observed (or outside the grid)
  kFree,      ///< observed, occupancy probability below the threshold
  kOccupied,  ///< observed, occupancy probability at or above the threshold
};

/// A voxel's class for DEP's information gain (paper Sec. IV-B): known voxels are free or
/// occupied; unknown voxels are split by their 6-neighbourhood.
enum class VoxelClass : std::uint8_t {
  kFree,
  kOccupied,
  kUnknownNormal,    ///< unknown with no free 6-neighbour
  kUnknownFrontier,  ///< unknown with a free 6-neighbour but no occupied one
  kUnknownSurface,   ///< unknown with both a free and an occupied 6-neighbour
};

/// "unknown", "free", "occupied".
[[nodiscard]] std::string_view toString(VoxelState state);
/// "free", "occupied", "unknown_normal", "unknown_frontier", "unknown_surface".
[[nodiscard]] std::string_view toString(VoxelClass voxel_class);

/// How integrate() chooses the rays it casts.
enum class RaySampling : std::uint8_t {
  /// Rays are sampled so each voxel is still updated as the per-pixel rays would, to within a
  /// fraction of a percent of the voxels (measured against OctoMap in tests/map), at a fraction
  /// of the cost: a full ray per 2x2x2 sub-cell of each end voxel, a two-voxel tail ray per
  /// 8x8x8 sub-cell, and a full ray for every image-border pixel.
  kSampled,
  /// One full ray per pixel: exactly OctoMap's insertPointCloud semantics, ~10x slower.
  kPerPixel,
};

/// Parameters of the occupancy grid. The sensor model defaults are OctoMap's, so a DEP map and an
/// OctoMap built from the same scans agree voxel for voxel.
struct OccupancyMapParams {
  double resolution_m = 0.2;  ///< voxel edge [m], default 0.2 (the paper's map resolution)
  double p_hit = 0.7;         ///< P(occupied | ray ends in the voxel), default 0.7 (OctoMap)
  double p_miss = 0.4;        ///< P(occupied | ray passes through), default 0.4 (OctoMap)
  /// Lower clamping bound on the occupancy probability, default 0.12 (OctoMap). With the defaults a
  /// free voxel turns occupied after 3 hits, so a newly appeared obstacle shows up quickly.
  double p_clamp_min = 0.12;
  /// Upper clamping bound, default 0.97 (OctoMap). Clamping bounds the evidence a voxel can store:
  /// an occupied voxel at the bound turns free after 9 misses, one seen once after 3, which is what
  /// clears voxels left behind by moving obstacles.
  double p_clamp_max = 0.97;
  /// A known voxel is occupied iff its probability is >= this, default 0.5 (OctoMap).
  double p_occupied = 0.5;
  /// Ray selection for integrate(), default kSampled (see RaySampling).
  RaySampling ray_sampling = RaySampling::kSampled;

  /// Throws ConfigError naming the field (prefixed by `prefix`) for an impossible value:
  /// resolution_m in [0.01, 10], p_hit in (0.5, 1), p_miss in (0, 0.5), p_occupied in (0, 1),
  /// p_clamp_min in (0, p_occupied), p_clamp_max in (p_occupied, 1).
  void validate(const std::string& prefix = "map") const;
};

/// What one integration (or a batch of setState calls) changed. Lets the ESDF and the gain
/// evaluation update incrementally.
struct MapUpdate {
  /// Voxel range covering every voxel whose state changed (count() == 0 when nothing changed).
  VoxelBlockRange changed;
  /// The metric box of `changed` (empty when nothing changed).
  Aabb changed_box;
  /// Number of voxel state changes (unknown/free/occupied transitions).
  std::int64_t state_changes = 0;
  /// Number of voxels that went from unknown to known.
  std::int64_t newly_known = 0;
  /// Number of log-odds updates applied (each voxel at most once per frame).
  std::int64_t voxels_updated = 0;
  /// Voxels whose occupied-ness flipped (became occupied, or were occupied and are no longer).
  /// A voxel appears at most once per frame; after merge() it may appear more than once.
  std::vector<VoxelIndex> occupancy_flips;

  /// True if no voxel changed state.
  [[nodiscard]] bool empty() const { return state_changes == 0; }
  /// Resets to "nothing changed", keeping the flip list's capacity.
  void clear();
  /// Accumulates another update (e.g. several frames before one ESDF update).
  void merge(const MapUpdate& other);
  /// Records that voxel `index` of `lattice` changed state from `before` to `after`.
  void record(const VoxelLattice& lattice, const VoxelIndex& index, VoxelState before,
              VoxelState after);
};

/// A dense log-odds occupancy grid over a fixed box (the exploration bounds), on the world-anchored
/// VoxelLattice. Dense because exploration bounds are known up front and small enough (a
/// 40 x 30 x 3 m volume is 450k voxels, 14 bytes each here: ~6 MB) and a flat array makes ray
/// traversal and neighbour queries a few loads each (see docs/maps.md for the dense vs hashed
/// benchmark).
///
/// Integration follows OctoMap's insertPointCloud (computeUpdate) semantics: within one frame each
/// voxel gets at most one update, and a voxel that some ray ends in is updated as a hit even if
/// other rays pass through it. RaySampling::kPerPixel reproduces OctoMap's result; kSampled (the
/// default) casts far fewer rays and differs on a fraction of a percent of the voxels, at the
/// boundaries of the observed free space. Not thread-safe for writes; const queries may run
/// concurrently with each other.
class OccupancyMap {
 public:
  /// A grid covering `bounds` (grown to whole voxels). Throws ConfigError ("map.*" for params,
  /// "bounds" for an empty or non-finite box, or one above 2^31 voxels).
  OccupancyMap(const OccupancyMapParams& params, const Aabb& bounds);

  /// The (validated) parameters.
  [[nodiscard]] const OccupancyMapParams& params() const { return params_; }
  /// The world-anchored lattice the voxels live on.
  [[nodiscard]] const VoxelLattice& lattice() const { return lattice_; }
  /// The voxels of the grid.
  [[nodiscard]] const VoxelBlockRange& range() const { return range_; }
  /// The bounds given at construction.
  [[nodiscard]] const Aabb& bounds() const { return bounds_; }
  /// The metric box of the grid's voxels (voxel-aligned, contains bounds()).
  [[nodiscard]] Aabb gridBox() const { return grid_box_; }
  /// Voxel edge [m].
  [[nodiscard]] double resolution() const { return lattice_.resolution(); }

  /// True if the voxel is inside the grid.
  [[nodiscard]] bool contains(const VoxelIndex& index) const { return range_.contains(index); }
  /// State of a voxel; kUnknown outside the grid. O(1).
  [[nodiscard]] VoxelState state(const VoxelIndex& index) const {
    return contains(index) ? static_cast<VoxelState>(state_[range_.linear(index)])
                           : VoxelState::kUnknown;
  }
  /// State of the voxel containing a world point [m]; kUnknown outside the grid. O(1).
  [[nodiscard]] VoxelState state(const Vec3& point_m) const {
    return state(lattice_.indexOf(point_m));
  }
  /// Occupancy log-odds of a voxel; 0 (probability 0.5, the prior) if unknown or outside. O(1).
  [[nodiscard]] float logOdds(const VoxelIndex& index) const;
  /// The voxel's class for the gain (kUnknownNormal outside the grid; neighbours outside the grid
  /// count as unknown). O(1): reads the voxel and its 6 neighbours.
  [[nodiscard]] VoxelClass classify(const VoxelIndex& index) const;

  /// Number of known (free or occupied) voxels. O(1).
  [[nodiscard]] std::int64_t knownCount() const { return known_count_; }
  /// Number of occupied voxels. O(1).
  [[nodiscard]] std::int64_t occupiedCount() const { return occupied_count_; }
  /// Known volume [m^3] = knownCount() * resolution^3. O(1).
  [[nodiscard]] double knownVolume_m3() const;

  /// Integrates one depth frame taken with `camera` from image.body_pose. For each pixel with a
  /// return within range the voxels along the ray are updated as misses and the end voxel as a
  /// hit; a pixel with no return (+inf) or a return beyond range_m is free up to range_m (the
  /// voxel holding the range limit is not updated, as in OctoMap). Pixels with NaN or depth <= 0
  /// are ignored. Rays are clipped to the grid; a ray whose end point is outside the grid frees
  /// the voxels up to and including the one where it leaves. params().ray_sampling selects
  /// per-pixel rays or the faster sampled rays. Throws std::invalid_argument if the image size
  /// differs from the camera's or the pose is not finite. Complexity: O(pixels + voxels traversed);
  /// no allocation once the first frames have sized the scratch buffers.
  /// A return's end point is taken this far beyond the measured depth along its ray [m], so a
  /// surface lying exactly on a voxel face is attributed to the voxel behind it (the solid side)
  /// rather than the empty one in front (see docs/maps.md).
  static constexpr double kSurfaceBias_m = 1e-4;
  MapUpdate integrate(const DepthImage& image, const CameraModel& camera);
  /// As above, writing into `update` (cleared first) so its storage is reused across frames.
  void integrate(const DepthImage& image, const CameraModel& camera, MapUpdate& update);

  /// Sets a voxel's state directly (for maps built from ground truth in tests and tools):
  /// kOccupied/kFree set the log-odds to the upper/lower clamping bound, kUnknown forgets the
  /// voxel. Ignored outside the grid. Returns true if the state changed.
  bool setState(const VoxelIndex& index, VoxelState state);
  /// As above, recording the change in `update` (which is not cleared).
  bool setState(const VoxelIndex& index, VoxelState state, MapUpdate& update);
  /// Forgets everything (all voxels unknown).
  void clear();

  /// Raw states, one byte (a VoxelState) per voxel in range().linear() order, for hot loops.
  [[nodiscard]] const std::uint8_t* stateData() const { return state_.data(); }
  /// True if some ray has ended in the voxel (a hit) since it was last unknown, whatever its
  /// state now; setState(kOccupied) counts as a hit. A surface lying inside its voxel is hit by
  /// the rays that end on it and missed by those that graze over it, and may read free. O(1).
  [[nodiscard]] bool everHit(const VoxelIndex& index) const {
    return contains(index) && ever_hit_[range_.linear(index)] != 0;
  }
  /// everHit() as one byte (0 or 1) per voxel in range().linear() order, for hot loops.
  [[nodiscard]] const std::uint8_t* everHitData() const { return ever_hit_.data(); }

 private:
  void applyMiss(std::int64_t k, MapUpdate& update);
  void applyHit(std::int64_t k, MapUpdate& update);
  void setLogOdds(std::int64_t k, float value, MapUpdate& update);
  void prepareRays(const CameraModel& camera);

  OccupancyMapParams params_;
  VoxelLattice lattice_;
  Aabb bounds_;
  Aabb grid_box_;
  VoxelBlockRange range_;
  float hit_, miss_, clamp_min_, clamp_max_, threshold_;  // log-odds

  std::vector<float> log_odds_;         // meaningful only where state_ != kUnknown
  std::vector<std::uint8_t> state_;     // VoxelState per voxel
  std::vector<std::uint8_t> ever_hit_;  // 1 once a ray has ended in the voxel
  std::int64_t known_count_ = 0;
  std::int64_t occupied_count_ = 0;

  // Per-frame scratch. mark_ holds (frame << kMarkBits) | flags, so flags from older frames read
  // as zero without clearing the array.
  std::vector<std::uint32_t> mark_;
  std::uint32_t frame_ = 0;
  std::vector<std::int64_t> endpoints_;  // distinct end voxels of this frame (linear indices)
  std::vector<std::int32_t> slot_;       // per voxel: its position in endpoints_ (this frame)
  std::vector<std::uint64_t> masks_;     // per endpoint: end sub-cells already cast
  struct Ray {
    Vec3 end;
    std::int64_t voxel;
  };
  std::vector<Ray> rays_;           // full rays of this frame
  std::vector<Ray> tails_;          // tail rays of this frame
  std::vector<Vec3> ray_dirs_cam_;  // pixelRay(u, v) (x = 1), camera frame
  CameraParams rays_for_;           // the camera ray_dirs_cam_ was built for
  bool rays_valid_ = false;
};

}  // namespace dep
