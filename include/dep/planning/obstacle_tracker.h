#pragma once
/// @file Detects and tracks moving obstacles from depth frames and the occupancy map only.

#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/geometry/camera_model.h"
#include "dep/geometry/depth_image.h"
#include "dep/planning/obstacle_predictor.h"

namespace dep {

class OccupancyMap;

/// Parameters of the tracker. The defaults suit people (0.5 x 0.5 x 1.8 m, walking <= 1.5 m/s)
/// seen by a 4 m depth camera over a 0.2 m map; docs/dynamic-obstacles.md explains each choice.
struct ObstacleTrackerParams {
  // --- Detection (which returns are dynamic) ---
  /// Pixels are sampled on a grid with stride max(1, round(width / sample_width_px)) in both
  /// directions, so detection costs the same at every image size [px], default 80 (stride 2 at
  /// 160x120, 8 at 640x480). The mask is still computed per pixel.
  int sample_width_px = 80;
  /// A return is dynamic by map evidence if its end voxel is free with log-odds at or below
  /// free_observations times the map's miss update (i.e. net-observed free at least that often),
  /// default 2.
  int free_observations = 2;
  /// ... and no voxel within this Chebyshev distance of the end voxel is occupied or outside the
  /// grid [voxels], default 1 (rejects surface noise at the edge of static geometry and at walls
  /// on the map's bounds).
  int clearance_voxels = 1;
  /// ... and no unknown voxel among those is closer than this to the return [m], default 0.05
  /// (rejects a surface on a voxel face seen for the first time, whose own voxel is unknown).
  double unknown_clearance_m = 0.05;
  /// ... and the space behind the return is known: the end voxel's face neighbours on the far side
  /// (seen from the camera) are not unknown, and the map holds free space for this far into the
  /// surface (along minus its normal, estimated from the neighbouring pixels; a surface seen
  /// at more than ~75 deg from its normal is never evidence) [m], default 0.3.
  /// Rejects surfaces in partly filled voxels, which the map may read as free after grazing
  /// views (their solid interior is unknown or occupied), while a person stands in free space.
  /// Returns in an unconfirmed track's gate (rule b) must pass this too; 0 disables these tests.
  double free_behind_m = 0.3;
  /// A return is also dynamic by motion evidence if a frame about this old saw through it [s],
  /// default 0.4: that catches people the map has already absorbed (seen before the space around
  /// them was known free, e.g. walking in view from the first frame).
  double motion_reference_s = 0.4;
  /// ... i.e. every pixel of that frame around the return's projection (3x3) reached at least this
  /// much further, or had no return within range [m], default 0.25; at least 5 x the camera's
  /// noise_stddev_m is used.
  double motion_margin_m = 0.25;
  /// Returns lower than the map's bottom (bounds().min.z, taken as the floor) plus this are never
  /// dynamic [m], default 0.15 (floor returns at grazing angles).
  double floor_clearance_m = 0.15;
  /// Near a live track, returns whose end voxel has at least this occupancy probability are
  /// static structure, not the obstacle, default 0.95 (needs ~6 net hits; a person masked as
  /// dynamic never builds that up).
  double static_probability = 0.95;

  // --- Clustering ---
  /// Dynamic returns up to two samples apart in the image and at most this far apart in space
  /// form one cluster [m], default 0.3 (a person's visible surface is continuous; two people one
  /// behind the other, or a person before a wall, are further apart than that in depth).
  double cluster_gap_m = 0.3;
  /// Clusters with fewer sampled returns are noise, default 8.
  int min_cluster_points = 8;

  // --- Association and boxes ---
  /// A cluster whose centre is within this xy distance (plus the track's prediction growth) of
  /// the stretch from a track's last estimate to its predicted centre may be associated with it
  /// [m], default 0.7. Pairs are taken greedily, nearest first.
  double gate_m = 0.7;
  /// Returns inside a live track's predicted box grown by this are dynamic even without map
  /// evidence (confirmed tracks) or with any free evidence (tentative ones) [m], default 0.25.
  double gate_margin_m = 0.25;
  /// Minimum box side in x and y [m], default 0.5: a box seen from one side is extended away
  /// from the camera to this size, so its centre is not biased towards the sensor.
  double min_footprint_m = 0.5;
  /// Clusters wider than this in x or y (their returns' extent) are not tracked and not masked
  /// [m], default 1.5: no person is that big, large dynamic-looking areas are map errors.
  double max_footprint_m = 1.5;
  /// Added above the highest return of a cluster [m], default 0.1. A cluster touching the top
  /// image row extends to the map's top instead.
  double top_margin_m = 0.1;
  /// Weight of a new measurement in the running box extents (0, 1], default 0.5.
  double extent_smoothing = 0.5;
  /// Pixels whose return lies inside an observed track's box grown by this are masked [m],
  /// default 0.1.
  double mask_margin_m = 0.1;

  // --- Motion filter (constant velocity Kalman filter per horizontal axis) ---
  /// Standard deviation of a cluster-centre measurement [m], default 0.1.
  double measurement_stddev_m = 0.1;
  /// Standard deviation of the white acceleration driving the model [m/s^2], default 2.
  double process_accel_mps2 = 2.0;
  /// Prior standard deviation of a new track's speed per axis [m/s], default 1.
  double initial_speed_stddev_mps = 1.0;
  /// Estimated speeds are clamped to this [m/s], default 2.5.
  double max_speed_mps = 2.5;

  // --- Track life ---
  /// Observations (frames) needed to confirm a track, default 3.
  int confirm_observations = 3;
  /// ... and distance its filtered centre must have moved from its first measurement [m],
  /// default 0.3: an object that appears but never moves is static, not a moving obstacle.
  double confirm_travel_m = 0.3;
  /// ... and after at least one view of person-like shape: returns
  /// reaching at least this high above the floor (bounds().min.z) or the image's top row [m],
  /// default 1.2, ...
  double min_top_m = 1.2;
  /// ... and spanning at least this much vertically, or the image's top or bottom row [m], default
  /// 0.5. People stand tall; furniture edges, table and chair legs, counter tops and ceilings that
  /// the map reads as free (thin or partly filled voxels) are low or flat, and their centroid
  /// drifts by parallax as the drone moves.
  double min_height_span_m = 0.5;
  /// An unconfirmed track's returns are masked except on one frame per this period [s], default
  /// 0.2. Masking keeps a walker's voxels free until it is confirmed; the frames let through make
  /// an object that appeared but never moves build up hits (3 turn a free voxel occupied), so it
  /// enters the map and stops looking dynamic instead of being hidden from the map for good.
  double tentative_integrate_period_s = 0.2;
  /// An unconfirmed track not observed for this long is dropped [s], default 0.5.
  double tentative_timeout_s = 0.5;
  /// A confirmed track not observed for this long is dropped [s], default 2; until then it is
  /// predicted forward (a person who left the field of view is still somewhere).
  double coast_timeout_s = 2.0;
  /// A confirmed track whose speed estimate stays below stationary_speed_mps [m/s] (default
  /// 0.2) for stationary_timeout_s [s] (default 12) is demoted to tentative: its returns reach the
  /// map again and it must move confirm_travel_m anew (ends false detections on static structure
  /// that would otherwise hold the planner in place; a person standing that long is then static).
  double stationary_speed_mps = 0.2;
  double stationary_timeout_s = 12.0;
  /// A track is dropped after this many frames without an observation in which the camera saw
  /// through the centre of its predicted box (so the obstacle is not where it was predicted),
  /// default 3.
  int seen_through_frames = 3;
  /// Two tracks whose centres come closer than this (xy) are merged into the older one [m],
  /// default 0.35.
  double merge_distance_m = 0.35;

  // --- Prediction ---
  /// predictBox() grows the box's xy half extents by this per second since the last
  /// observation [m/s], default 0.5.
  double uncertainty_growth_mps = 0.5;
  /// ... up to this much [m], default 1.
  double max_uncertainty_growth_m = 1.0;

  // --- Ghosts (where a person lost from view may be) ---
  /// A confirmed track dropped unobserved leaves a ghost for this long [s], default 10; 0 = no
  /// ghosts. People walk straight lanes and come back, faster than the drone flies, so a
  /// person who left the view (behind the drone, around a corner) is still on the lane. (30 s
  /// held a robot for an hour where a false track came back every 15-30 s.)
  double ghost_timeout_s = 10.0;
  /// The ghost's interval grows at each end at this times the track's peak speed, at least
  /// ghost_min_spread_mps (default 1.5, 0.5 m/s; never above max_speed_mps): a young track's
  /// speed estimate often runs low, and a person may turn back at any time.
  double ghost_speed_factor = 1.5;
  double ghost_min_spread_mps = 0.5;
  /// The lane reaches this far beyond where the track was seen to walk, both ways, unless a
  /// wall (an occupied voxel at the body's chest height, 0.5 m below its top) or the map's bounds
  /// end it first [m], default 3.
  double ghost_extend_m = 3.0;
  /// Added to the box's half extents sideways: the lane's direction is an estimate [m],
  /// default 0.15.
  double ghost_lateral_m = 0.15;
  /// A point of the lane (at the body's chest height, and half a body to either side) is seen
  /// clear when the frame's return there is this much deeper, or there is none within range [m],
  /// default 0.3.
  double ghost_clear_margin_m = 0.3;

  /// Throws ConfigError naming the field (prefixed by `prefix`).
  void validate(const std::string& prefix = "tracker") const;
};

/// Calls f(name, field) for every ObstacleTrackerParams field, in declaration order, so a
/// params file can set each one as "tracker.<name>" (keep it next to the struct: one list).
template <typename P, typename F>
void forEachTrackerField(P& p, F&& f) {
  f("sample_width_px", p.sample_width_px);
  f("free_observations", p.free_observations);
  f("clearance_voxels", p.clearance_voxels);
  f("unknown_clearance_m", p.unknown_clearance_m);
  f("free_behind_m", p.free_behind_m);
  f("motion_reference_s", p.motion_reference_s);
  f("motion_margin_m", p.motion_margin_m);
  f("floor_clearance_m", p.floor_clearance_m);
  f("static_probability", p.static_probability);
  f("cluster_gap_m", p.cluster_gap_m);
  f("min_cluster_points", p.min_cluster_points);
  f("gate_m", p.gate_m);
  f("gate_margin_m", p.gate_margin_m);
  f("min_footprint_m", p.min_footprint_m);
  f("max_footprint_m", p.max_footprint_m);
  f("top_margin_m", p.top_margin_m);
  f("extent_smoothing", p.extent_smoothing);
  f("mask_margin_m", p.mask_margin_m);
  f("measurement_stddev_m", p.measurement_stddev_m);
  f("process_accel_mps2", p.process_accel_mps2);
  f("initial_speed_stddev_mps", p.initial_speed_stddev_mps);
  f("max_speed_mps", p.max_speed_mps);
  f("confirm_observations", p.confirm_observations);
  f("confirm_travel_m", p.confirm_travel_m);
  f("min_top_m", p.min_top_m);
  f("min_height_span_m", p.min_height_span_m);
  f("tentative_integrate_period_s", p.tentative_integrate_period_s);
  f("tentative_timeout_s", p.tentative_timeout_s);
  f("coast_timeout_s", p.coast_timeout_s);
  f("stationary_speed_mps", p.stationary_speed_mps);
  f("stationary_timeout_s", p.stationary_timeout_s);
  f("seen_through_frames", p.seen_through_frames);
  f("merge_distance_m", p.merge_distance_m);
  f("uncertainty_growth_mps", p.uncertainty_growth_mps);
  f("max_uncertainty_growth_m", p.max_uncertainty_growth_m);
  f("ghost_timeout_s", p.ghost_timeout_s);
  f("ghost_speed_factor", p.ghost_speed_factor);
  f("ghost_min_spread_mps", p.ghost_min_spread_mps);
  f("ghost_extend_m", p.ghost_extend_m);
  f("ghost_lateral_m", p.ghost_lateral_m);
  f("ghost_clear_margin_m", p.ghost_clear_margin_m);
}

/// Per-frame figures of the tracker, for metrics and tests.
struct TrackerFrameStats {
  int dynamic_points = 0;  ///< depth returns classified as belonging to moving obstacles
  int clusters = 0;        ///< clusters formed from them this frame
  int tracks = 0;          ///< live tracks after the update (confirmed or not)
  int confirmed = 0;       ///< confirmed tracks after the update
  int masked_pixels = 0;   ///< pixels set in the mask this frame
  int ghosts = 0;          ///< ghosts after the update (in obstacles(), not in tracks)
};

/// Finds depth returns that lie where the map knows space to be free, or where a frame ~0.4 s ago
/// saw through (something is there now that was not before), clusters them, associates clusters
/// with tracks over frames and estimates each track's velocity (constant-velocity Kalman filter).
/// Call update() with every frame BEFORE integrating it into the map; it fills a per-pixel mask of
/// the returns it attributes to moving obstacles, which the session removes from the frame (sets
/// to NaN) before integration so people do not leave occupied trails in the map. Deterministic.
/// Never reads simulator truth. Keeps a few recent frames (about 5 x width x height floats). Not
/// thread-safe; const queries may run concurrently with each other. See docs/dynamic-obstacles.md.
/// Copyable (a copy continues independently).
class DynamicObstacleTracker final : public ObstaclePredictor {
 public:
  /// Validates `params` (ConfigError naming "tracker.<field>").
  explicit DynamicObstacleTracker(const ObstacleTrackerParams& params = {});
  /// Processes one frame taken with `camera` at image.body_pose / image.stamp_s against `map` (as
  /// it was before this frame). `dynamic_mask` is resized to width*height and set to 1 for pixels
  /// attributed to moving obstacles, 0 elsewhere. Frames should come in time order (an older
  /// stamp is treated as no time passing and clears the frame history). Throws
  /// std::invalid_argument if the image size differs from the camera's. Cost: O(sampled pixels x
  /// live tracks + pixels in the observed tracks' image boxes).
  TrackerFrameStats update(const DepthImage& image, const CameraModel& camera,
                           const OccupancyMap& map, std::vector<std::uint8_t>& dynamic_mask);
  /// The confirmed tracks (coasting ones included until they are dropped) and the ghosts of
  /// those dropped unobserved, in id order.
  [[nodiscard]] const std::vector<TrackedObstacle>& obstacles() const override;
  /// Box of `o` at `time_s`: centre moved by velocity * dt, xy half extents grown by
  /// uncertainty_growth_mps * dt capped at max_uncertainty_growth_m, dt = max(0, time_s -
  /// o.stamp_s); z unchanged (people stay on the floor). For a ghost, the bounding box of its
  /// box swept along ghostSpanAt(o, time_s).
  [[nodiscard]] Aabb predictBox(const TrackedObstacle& o, double time_s) const override;
  /// The ghosts, in id order (also in obstacles()).
  [[nodiscard]] const std::vector<TrackedObstacle>& ghosts() const { return ghosts_; }
  /// Every live track, confirmed or not, in id order (obstacles() holds the confirmed ones).
  [[nodiscard]] const std::vector<TrackedObstacle>& allTracks() const;
  /// The validated parameters.
  [[nodiscard]] const ObstacleTrackerParams& params() const;
  /// Number of distinct tracks (ids) confirmed at least once since construction; a track demoted
  /// and confirmed again counts once. In a scene without moving obstacles every one is a false
  /// detection.
  [[nodiscard]] int confirmedTrackCount() const { return confirmed_track_count_; }
  /// Number of ghosts left by dropped tracks since construction.
  [[nodiscard]] int ghostCount() const { return ghost_count_; }
  /// Forgets every track, ghost and the frame history (ids and confirmedTrackCount() keep
  /// increasing).
  void clear();

 private:
  /// Constant-velocity Kalman filter state of one horizontal axis.
  struct AxisFilter {
    double p = 0.0;    // position [m]
    double v = 0.0;    // velocity [m/s]
    double ppp = 0.0;  // covariance entries
    double ppv = 0.0;
    double pvv = 0.0;
  };
  /// One cluster's measurement.
  struct Measurement {
    Vec3 center_m = Vec3::Zero();
    Vec3 half_extent_m = Vec3::Zero();
    Aabb mask_box;                   // observed returns with the extended footprint, for the mask
    std::vector<int> points;         // indices into points_
    std::size_t primary_points = 0;  // points of the cluster itself, before merged pieces
    bool partial = false;            // cut by the image's side or an occluder
    bool person_like = false;        // tall enough (see min_top_m, min_height_span_m)
  };
  struct Track {
    TrackedObstacle obs;
    AxisFilter fx, fy;
    Vec3 first_center_m = Vec3::Zero();
    double filter_time_s = 0.0;
    int seen_through = 0;
    int full_observations = 0;    // observations not cut by the image's side or an occluder
    int person_observations = 0;  // observations of person-like shape
    bool observed_now = false;
    double integrated_s = 0.0;   // last frame whose returns were left in for integration
    double slow_since_s = -1.0;  // confirmed and slower than stationary_speed_mps since then
    bool ever_confirmed = false;
    double peak_speed_mps = 0.0;                 // highest speed estimate while confirmed
    std::deque<std::pair<double, Vec3>> recent;  // (time, estimate) of recent observations
    Aabb mask_box;
  };
  /// A frame kept for the motion evidence.
  struct PastFrame {
    double stamp_s = 0.0;
    Isometry3 T_cw = Isometry3::Identity();  // camera <- world
    CameraParams camera;
    std::vector<float> depth_m;  // the raw frame
  };
  struct DynPoint {
    Vec3 p_m;
    int u, v;
    bool cut;  // at the image's side or next to something nearer: the obstacle may go on there
  };

  [[nodiscard]] Aabb predictedBox(const Track& t, double time_s) const;
  // What measure() needs to know about the frame.
  struct FrameInfo {
    Vec3 camera_m = Vec3::Zero();  // camera origin, world frame
    double floor_z = 0.0;          // map bottom, taken as the floor [m]
    double top_z = 0.0;            // map top [m]
    int first_u = 0, last_u = 0;   // first and last sampled columns
    int first_v = 0;               // first sampled row
    int last_v = 0;                // last sampled row
  };
  // Fills m's box from its points; false if the returns are too wide for one obstacle.
  bool measure(Measurement& m, const FrameInfo& frame) const;
  void correct(Track& t, const Measurement& m, double time_s) const;
  // True if frame `f` saw through world point `p_world` (see motion_margin_m).
  [[nodiscard]] bool seenThroughBefore(const PastFrame& f, const CameraModel& camera,
                                       const Vec3& p_world) const;
  void publish();
  // A ghost for confirmed track `t`, dropped unobserved at `now` (none if no lane direction).
  void spawnGhost(const Track& t, double now, const OccupancyMap& map);
  // Grows the ghosts to `now`, cuts out what this frame sees clear, drops the expired ones and
  // those a confirmed track first seen after the ghost's last observation, and observed now,
  // stands on.
  void updateGhosts(const DepthImage& image, const CameraModel& camera, const Isometry3& T_cw,
                    double now);

  ObstacleTrackerParams params_;
  std::vector<Track> tracks_;  // in id order
  std::vector<TrackedObstacle> all_;
  /// One lost track's ghost: where on its lane the person may be, as disjoint intervals.
  struct Ghost {
    struct Piece {
      int id = 0;  // the published obstacle's id
      double lo_m = 0.0, hi_m = 0.0;
    };
    TrackedObstacle base;       // lane, anchor, box and stamp (its own interval is unused)
    std::vector<Piece> pieces;  // sorted, disjoint
    double expiry_s = 0.0;
    double last_observed_s = 0.0;  // the lost track's last observation
  };
  std::vector<TrackedObstacle> confirmed_;  // confirmed tracks and ghost pieces, in id order
  std::vector<Ghost> ghost_lanes_;
  std::vector<TrackedObstacle> ghosts_;  // the pieces as obstacles, in id order
  int next_id_ = 1;
  int confirmed_track_count_ = 0;
  int ghost_count_ = 0;
  // Per-frame scratch, kept to reuse storage.
  std::vector<DynPoint> points_;
  std::vector<Measurement> measurements_;
  std::vector<int> grid_;          // sample grid -> index into points_ (-1: none)
  std::deque<PastFrame> history_;  // recent frames, oldest first
};

}  // namespace dep
