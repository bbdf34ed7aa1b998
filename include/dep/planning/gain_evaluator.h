#pragma once
/// @file DEP's node gain (paper Sec. IV-B, Eq. 1): weighted counts of the unknown voxels a camera
/// at the node would see, per yaw bin and over 360 degrees, evaluated by walking a precomputed view
/// template; plus the incremental update rule (which nodes a map change can affect) and yaw-gain
/// interpolation.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/core/types.h"
#include "dep/geometry/camera_model.h"
#include "dep/geometry/voxel_lattice.h"
#include "dep/planning/roadmap.h"

namespace dep {

class OccupancyMap;
struct MapUpdate;

/// Which voxels a camera at a yaw bin's heading sees.
enum class GainFovModel : std::uint8_t {
  /// The pinhole frustum of CameraModel: in camera coordinates (x forward) |y| <= tan(hfov/2) x
  /// and |z| <= tan(vfov/2) x. The per-yaw gain is then exactly what that camera would count.
  kPinhole,
  /// The reference code's test: azimuth within hfov/2 of the heading and elevation within
  /// vfov/2, independently (counts the frustum's corners generously).
  kAngular,
};

/// Parameters of the gain.
struct GainParams {
  /// Number of yaw bins N, default 32 (the reference code's value; 11.25 degrees apart, so linear
  /// interpolation between bins is smooth at a 103 degree FoV). Bin b points at yaw b * 2*pi / N.
  int yaw_bins = 32;
  /// Gain radius [m], default 3.0: unknown voxels farther than this from the node are not counted.
  /// Below the 4 m sensor range on purpose: the node is a waypoint the vehicle flies through, the
  /// camera sees the far part of the sphere on the way anyway, and the map's sampled rays thin out
  /// near the range limit, so voxels near 4 m are the least reliable part of the estimate. Far
  /// larger than the reference code's 1.0 m, which is blind to rooms just seen through a door.
  /// Cost grows with the cube of the radius (see docs/planning.md for the measured times).
  double range_m = 3.0;
  double weight_normal = 1.0;    ///< w_n for unknown voxels with no free neighbour, default 1
  double weight_frontier = 2.0;  ///< w_f for unknown voxels next to free space, default 2
  double weight_surface = 4.0;   ///< w_s for unknown voxels next to free and occupied, default 4
  GainFovModel fov_model = GainFovModel::kPinhole;  ///< default kPinhole

  /// Throws ConfigError naming the field (prefixed by `prefix`): yaw_bins in [1, 360], range_m in
  /// (0, 20], weights finite and >= 0.
  void validate(const std::string& prefix = "gain") const;
};

/// The gain of one node.
struct NodeGain {
  /// Gain of a camera pointing at each yaw bin (N values; see GainParams::yaw_bins).
  std::vector<double> yaw_gains;
  /// Weighted count of every visible unknown voxel within range and the vertical FoV, over 360
  /// degrees of yaw (paper Eq. 1).
  double total = 0.0;
  std::int64_t normal = 0;    ///< unweighted 360-degree count of normal unknown voxels
  std::int64_t frontier = 0;  ///< ... of frontier unknown voxels
  std::int64_t surface = 0;   ///< ... of surface unknown voxels
};

/// Evaluates node gains on an OccupancyMap (read live: evaluate() sees the current map).
///
/// Definition. A node at p is evaluated from its voxel's reference point o (evaluationOrigin():
/// the centre of p's voxel shifted by a fixed generic offset of about 0.02 voxel, so no ray from
/// o to a voxel centre passes exactly through a lattice edge or corner and visibility is
/// unambiguous). A voxel v counts if it is inside the map's grid, unknown, its centre c is within
/// range_m of o and inside the vertical FoV (|c_z - o_z| <= tan(vfov/2) * horizontal distance),
/// and it is visible: no occupied voxel lies on the DDA voxel path from o to c (geometry/dda.h),
/// excluding v itself. Unknown and free voxels do not block (as in the reference: the estimate is
/// optimistic about unknown space). Its class (map classify(): normal / frontier / surface)
/// selects the weight. It adds to `total`, and to yaw_gains[b] for every bin whose FoV (see
/// GainFovModel) contains c for a camera at o with yaw b * 2*pi / N. So a node's gain depends only
/// on its voxel (at most 0.87 voxel from p).
///
/// Speed. The constructor precomputes a view template for o relative to its voxel: every voxel
/// in range, its bins (as runs) and its DDA path as a list of template slots. evaluate() gathers
/// the map states of the template's voxels once, then walks the candidates, scanning each unknown
/// one's path with an early exit at the first occupied voxel (skipped entirely when no voxel of
/// the template is occupied). Per-bin sums use difference arrays, so a voxel costs O(1) however
/// many bins see it. Measured in bench_planning (BM_Gain*).
///
/// Thread safety: const; evaluate() may run concurrently with itself (no shared scratch), not
/// with map updates.
class GainEvaluator {
 public:
  /// An evaluator on `map` (which must outlive it) for a camera with `camera`'s FoV. Throws
  /// ConfigError for bad params ("gain.*"), a range above the camera's ("gain.range_m"), or a
  /// template above 64 voxels of radius.
  GainEvaluator(const OccupancyMap& map, const CameraParams& camera, const GainParams& params = {});

  /// The gain of a node at `position_m` on the current map (all zero for a non-finite position).
  [[nodiscard]] NodeGain evaluate(const Vec3& position_m) const;
  /// As above, into `out` (its vectors' capacity is reused).
  void evaluate(const Vec3& position_m, NodeGain& out) const;
  /// Evaluates roadmap node `id` and stores the result (Roadmap::setGain at `time_s`).
  void evaluateNode(Roadmap& roadmap, NodeId id, double time_s) const;

  /// The point the gain of a node at `position_m` is evaluated from (see the class comment).
  [[nodiscard]] Vec3 evaluationOrigin(const Vec3& position_m) const;
  /// Yaw of bin `b` [rad]: b * 2*pi / N.
  [[nodiscard]] double binYaw_rad(int b) const;
  /// Number of yaw bins N.
  [[nodiscard]] int yawBins() const { return params_.yaw_bins; }
  /// The parameters (validated).
  [[nodiscard]] const GainParams& params() const { return params_; }

  /// A node's gain can only change when a voxel within this distance of the node's position
  /// changes state [m]: it bounds the template's voxels and their 6-neighbours (about range_m + 2
  /// voxels).
  [[nodiscard]] double influenceRadius_m() const { return influence_radius_m_; }
  /// The nodes of `roadmap` whose gain a state change inside `changed_box` may have changed (those
  /// within influenceRadius_m() of the box), in id order. Conservative: never misses one. Uses the
  /// roadmap's spatial index: O(log n + answer).
  [[nodiscard]] std::vector<NodeId> nodesAffectedBy(const Roadmap& roadmap,
                                                    const Aabb& changed_box) const;
  /// Marks (Roadmap::markNeedsUpdate) the nodes `update` may have changed; returns how many.
  std::size_t markNodesAffectedBy(Roadmap& roadmap, const MapUpdate& update) const;

  /// Number of voxels in the view template (candidates and path voxels).
  [[nodiscard]] std::size_t templateSize() const { return slot_offset_.size(); }
  /// Number of candidate voxels (in range and vertical FoV) in the template.
  [[nodiscard]] std::size_t candidateCount() const { return cand_slot_.size(); }

 private:
  void buildTemplate(const CameraParams& camera);

  const OccupancyMap& map_;
  GainParams params_;
  double influence_radius_m_ = 0.0;
  int reach_ = 0;  // template slots lie within [-reach_, reach_] voxels on each axis
  // Template slots (voxels relative to the node's voxel), in map memory order.
  std::vector<VoxelIndex> slot_offset_;
  std::vector<std::int64_t> slot_linear_;  // linear offset in the map's grid
  // Candidates: slot, path (slots in [path_begin_[i], path_begin_[i + 1])), bin runs.
  std::vector<std::int32_t> cand_slot_;
  std::vector<std::int32_t> path_begin_;
  std::vector<std::int32_t> path_slots_;
  std::vector<std::int32_t> run_begin_;
  std::vector<std::uint16_t> run_first_;  // runs [first, end) of bins, never wrapping
  std::vector<std::uint16_t> run_end_;
};

/// The gain of a camera at yaw `yaw_rad` (any value; wrapped), interpolated linearly between the
/// two neighbouring bins of `yaw_gains` (bin b at b * 2*pi / N), including across the wrap from
/// the last bin to bin 0. 0 for an empty vector.
[[nodiscard]] double interpolateYawGain(const std::vector<double>& yaw_gains, double yaw_rad);
/// interpolateYawGain(node.yaw_gains, yaw_rad) (0 for a node never evaluated).
[[nodiscard]] double gainAtYaw(const RoadmapNode& node, double yaw_rad);

/// The best yaw bin of a node.
struct YawGain {
  int bin = 0;           ///< the bin with the largest gain (the lowest such bin on ties)
  double yaw_rad = 0.0;  ///< its yaw, in [0, 2*pi)
  double gain = 0.0;     ///< its gain
};
/// The bin of `yaw_gains` with the largest gain ({0, 0, 0} for an empty vector).
[[nodiscard]] YawGain bestYawBin(const std::vector<double>& yaw_gains);

}  // namespace dep
