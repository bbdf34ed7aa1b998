#include "dep/planning/obstacle_tracker.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "dep/core/config_error.h"
#include "dep/map/occupancy_map.h"

namespace dep {

namespace {

using Vec2 = Eigen::Vector2d;

// A confirmed track with this many times confirm_observations complete (not partial) views
// rides through partial views.
constexpr int kEstablishedFactor = 2;
// ... if its prediction is within max(min_footprint_m, this) of the partial view's centre.
constexpr double kMinRideDistance_m = 0.25;
// Image neighbourhood (in samples, each way) within which returns may join one cluster.
constexpr int kClusterWindow = 2;
// A return whose left or right sample neighbour is this much closer is cut by an occluder.
constexpr double kOcclusionJump_m = 0.3;
// Measurement noise multiplier for clusters cut by the image's side or by an occluder.
constexpr double kPartialNoiseFactor = 3.0;

// Points closer than this along a camera's axis are not compared with its frame.
constexpr double kMinDepth_m = 0.05;
// Returns on surfaces seen at more than ~75 deg from their normal (cosine below this) are not
// map evidence: grazing rays are what frees partly filled voxels of walls.
constexpr double kGrazingCos = 0.26;
// The motion margin is at least this many depth-noise standard deviations.
constexpr double kNoiseMarginFactor = 5.0;

double logit(double p) { return std::log(p / (1.0 - p)); }

void requireIntInRange(int value, int lo, int hi, const std::string& field) {
  if (value < lo || value > hi) {
    throw ConfigError(field, "expected an integer in [" + std::to_string(lo) + ", " +
                                 std::to_string(hi) + "], got " + std::to_string(value));
  }
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

// True if the map's neighbourhood of return `p` (end voxel `c`) is clear enough to call `p`
// dynamic: every voxel within Chebyshev distance `r` is inside the grid and not occupied, and
// unknown ones are at least `unknown_m` from p. The grid's edge counts as occupied: rays ending
// just outside it free the edge voxels of a wall on the bounds (the usual case). Unknown voxels
// right at p are the other artefact: a surface lying on a voxel face, seen for the first time (e.g.
// at the edge of the view while turning), has its returns in the free voxel in front of its own,
// still unknown, voxel. Unknown voxels further away are normal (the range limit, shadows).
bool clearAround(const OccupancyMap& map, const Vec3& p, const VoxelIndex& c, int r,
                 double unknown_m) {
  const VoxelBlockRange& g = map.range();
  if (((c.array() - r) < g.min.array()).any() ||
      ((c.array() + r) >= (g.min + g.dims).array()).any()) {
    return false;
  }
  const VoxelLattice& lattice = map.lattice();
  for (int dz = -r; dz <= r; ++dz) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const VoxelIndex n(c.x() + dx, c.y() + dy, c.z() + dz);
        const VoxelState st = map.state(n);
        if (st == VoxelState::kOccupied) return false;
        if (st == VoxelState::kUnknown && lattice.voxelBox(n).distance(p) < unknown_m) {
          return false;
        }
      }
    }
  }
  return true;
}

// True if the map knows the space behind return `p` (along unit direction `dir`, into the surface)
// to be free for `depth_m`, sampled every `step_m`. A surface in a partly filled voxel (a wall face
// in the middle of a voxel, seen at a grazing angle, has its voxel freed by the rays through its
// empty part) has its own solid, never observed interior behind it; a person standing in known free
// space has the free space they walked into.
bool freeBehind(const OccupancyMap& map, const Vec3& p, const Vec3& dir, double depth_m,
                double step_m) {
  for (double s = step_m; s <= depth_m + 1e-9; s += step_m) {
    if (map.state(Vec3(p + s * dir)) != VoxelState::kFree) return false;
  }
  return true;
}

// The direction into the surface at the return of pixel (u, v) (world point p): minus its normal,
// estimated from the neighbouring pixels' returns (central differences, one-sided across a depth
// jump or at the image's border) and turned away from the camera. False where the return cannot
// serve as map evidence: in some image direction neither neighbour continues the surface
// (something about a pixel wide, or a surface so oblique that neighbouring returns jump in depth),
// or the surface is seen at a grazing angle (cosine below kGrazingCos).
bool surfaceInto(const DepthImage& image, const CameraModel& camera, const Mat3& R, int u, int v,
                 const Vec3& p, const Vec3& origin, Vec3& into) {
  const double d0 = image.at(u, v);
  const Vec3 c = d0 * camera.pixelRay(u, v);
  auto continues = [&](int uu, int vv) {
    if (uu < 0 || vv < 0 || uu >= image.width || vv >= image.height) return false;
    const float d = image.at(uu, vv);
    return d > 0.0f && std::isfinite(d) &&
           std::abs(static_cast<double>(d) - d0) <= kOcclusionJump_m;
  };
  // Returns a Vec3, not an Eigen expression: that would refer to pixelRay()'s dead temporary.
  auto at = [&](int uu, int vv) -> Vec3 {
    return static_cast<double>(image.at(uu, vv)) * camera.pixelRay(uu, vv);
  };
  auto difference = [&](int du, int dv, Vec3& out) {
    const bool lo = continues(u - du, v - dv);
    const bool hi = continues(u + du, v + dv);
    if (lo && hi) {
      out = at(u + du, v + dv) - at(u - du, v - dv);
    } else if (hi) {
      out = at(u + du, v + dv) - c;
    } else if (lo) {
      out = c - at(u - du, v - dv);
    } else {
      return false;
    }
    return true;
  };
  Vec3 du_vec, dv_vec;
  if (!difference(1, 0, du_vec) || !difference(0, 1, dv_vec)) return false;
  Vec3 n = R * du_vec.cross(dv_vec);
  if (!(n.norm() > 1e-12)) return false;
  n.normalize();
  const Vec3 ray = (p - origin).normalized();
  into = n.dot(ray) >= 0.0 ? n : Vec3(-n);
  return into.dot(ray) >= kGrazingCos;
}

// True if frames of both cameras can be compared pixel for pixel.
bool sameGeometry(const CameraParams& a, const CameraParams& b) {
  return a.width_px == b.width_px && a.height_px == b.height_px && a.hfov_deg == b.hfov_deg &&
         a.vfov_deg == b.vfov_deg && a.range_m == b.range_m && a.mount_offset_m == b.mount_offset_m;
}

double xyDistance(const Vec3& a, const Vec3& b) { return std::hypot(a.x() - b.x(), a.y() - b.y()); }

// A ghost's lane runs the way its track walked over its last kGhostWindow_s [s] of observations,
// if that was at least kGhostMinWalk_m [m]; otherwise it leaves none.
constexpr double kGhostWindow_s = 3.0;
constexpr double kGhostMinWalk_m = 0.6;
// Spacing of the points at which a ghost's interval is tested for being seen clear [m].
constexpr double kGhostSample_m = 0.2;
// A ghost's lane is probed (for walls when it is laid, for being seen clear after) this far
// below the top of the body, at chest height, and never below the box's centre. The box starts
// at the map's bottom, so for a person on a raised floor (the auditorium's walkway, a ramp's top)
// the centre lies in that floor, and a lane probed there ended where it began.
constexpr double kGhostProbeBelowTop_m = 0.5;

// The obstacle's position raised to the height its ghost's lane is probed at.
Vec3 ghostProbeAnchor(const TrackedObstacle& o) {
  Vec3 p = o.position_m;
  p.z() += std::max(0.0, o.half_extent_m.z() - kGhostProbeBelowTop_m);
  return p;
}

// True if a pixel's return `d` shows that the camera saw past camera-frame point pc by `margin`
// [m]: a return that much deeper, or none within range and pc that far inside it. NaN and
// non-positive returns carry no information.
bool seesBeyond(float d, const Vec3& pc, double margin, double range_m) {
  if (std::isnan(d) || !(d > 0.0f)) return false;
  if (std::isinf(d)) return pc.norm() + margin <= range_m;
  return static_cast<double>(d) > pc.x() + margin;
}

}  // namespace

void ObstacleTrackerParams::validate(const std::string& prefix) const {
  const std::string p = prefix + ".";
  requireIntInRange(sample_width_px, 1, 8192, p + "sample_width_px");
  requireIntInRange(free_observations, 1, 100, p + "free_observations");
  requireIntInRange(clearance_voxels, 0, 3, p + "clearance_voxels");
  requireInRange(motion_reference_s, 0.01, 10.0, p + "motion_reference_s");
  requireInRange(motion_margin_m, 0.0, 10.0, p + "motion_margin_m");
  requireInRange(unknown_clearance_m, 0.0, 10.0, p + "unknown_clearance_m");
  requireInRange(free_behind_m, 0.0, 10.0, p + "free_behind_m");
  requireInRange(floor_clearance_m, 0.0, 10.0, p + "floor_clearance_m");
  requireFinite(static_probability, p + "static_probability");
  if (!(static_probability > 0.5 && static_probability < 1.0)) {
    throw ConfigError(p + "static_probability", "expected a probability in (0.5, 1), got " +
                                                    std::to_string(static_probability));
  }
  requireInRange(cluster_gap_m, 0.01, 5.0, p + "cluster_gap_m");
  requireIntInRange(min_cluster_points, 1, 1000000, p + "min_cluster_points");
  requireInRange(gate_m, 0.01, 20.0, p + "gate_m");
  requireInRange(gate_margin_m, 0.0, 5.0, p + "gate_margin_m");
  requireInRange(min_footprint_m, 0.0, 10.0, p + "min_footprint_m");
  requireInRange(max_footprint_m, 0.01, 100.0, p + "max_footprint_m");
  if (max_footprint_m < min_footprint_m) {
    throw ConfigError(p + "max_footprint_m", "expected at least min_footprint_m (" +
                                                 std::to_string(min_footprint_m) + "), got " +
                                                 std::to_string(max_footprint_m));
  }
  requireInRange(top_margin_m, 0.0, 5.0, p + "top_margin_m");
  requireFinite(extent_smoothing, p + "extent_smoothing");
  if (!(extent_smoothing > 0.0 && extent_smoothing <= 1.0)) {
    throw ConfigError(p + "extent_smoothing",
                      "expected a weight in (0, 1], got " + std::to_string(extent_smoothing));
  }
  requireInRange(mask_margin_m, 0.0, 2.0, p + "mask_margin_m");
  requirePositive(measurement_stddev_m, p + "measurement_stddev_m");
  requirePositive(process_accel_mps2, p + "process_accel_mps2");
  requirePositive(initial_speed_stddev_mps, p + "initial_speed_stddev_mps");
  requirePositive(max_speed_mps, p + "max_speed_mps");
  requireIntInRange(confirm_observations, 1, 10000, p + "confirm_observations");
  requireInRange(confirm_travel_m, 0.0, 100.0, p + "confirm_travel_m");
  requireInRange(min_top_m, 0.0, 100.0, p + "min_top_m");
  requireInRange(min_height_span_m, 0.0, 100.0, p + "min_height_span_m");
  requireInRange(tentative_integrate_period_s, 0.0, 3600.0, p + "tentative_integrate_period_s");
  requireInRange(tentative_timeout_s, 0.0, 3600.0, p + "tentative_timeout_s");
  requireInRange(coast_timeout_s, 0.0, 3600.0, p + "coast_timeout_s");
  requireInRange(stationary_speed_mps, 0.0, 10.0, p + "stationary_speed_mps");
  requireInRange(stationary_timeout_s, 0.0, 3600.0, p + "stationary_timeout_s");
  requireIntInRange(seen_through_frames, 1, 10000, p + "seen_through_frames");
  requireInRange(merge_distance_m, 0.0, 10.0, p + "merge_distance_m");
  requireInRange(uncertainty_growth_mps, 0.0, 100.0, p + "uncertainty_growth_mps");
  requireInRange(max_uncertainty_growth_m, 0.0, 100.0, p + "max_uncertainty_growth_m");
  requireInRange(ghost_timeout_s, 0.0, 3600.0, p + "ghost_timeout_s");
  requireInRange(ghost_speed_factor, 0.0, 100.0, p + "ghost_speed_factor");
  requireInRange(ghost_min_spread_mps, 0.0, 10.0, p + "ghost_min_spread_mps");
  requireInRange(ghost_extend_m, 0.0, 1000.0, p + "ghost_extend_m");
  requireInRange(ghost_lateral_m, 0.0, 10.0, p + "ghost_lateral_m");
  requireInRange(ghost_clear_margin_m, 0.0, 10.0, p + "ghost_clear_margin_m");
}

DynamicObstacleTracker::DynamicObstacleTracker(const ObstacleTrackerParams& params)
    : params_(params) {
  params_.validate("tracker");
}

const std::vector<TrackedObstacle>& DynamicObstacleTracker::obstacles() const { return confirmed_; }

const std::vector<TrackedObstacle>& DynamicObstacleTracker::allTracks() const { return all_; }

const ObstacleTrackerParams& DynamicObstacleTracker::params() const { return params_; }

void DynamicObstacleTracker::clear() {
  tracks_.clear();
  ghost_lanes_.clear();
  ghosts_.clear();
  history_.clear();
  publish();
}

Aabb DynamicObstacleTracker::predictBox(const TrackedObstacle& o, double time_s) const {
  if (o.ghost) {
    const auto [a, b] = ghostSpanAt(o, time_s);
    return {a.cwiseMin(b) - o.half_extent_m, a.cwiseMax(b) + o.half_extent_m};
  }
  const double dt = std::max(0.0, time_s - o.stamp_s);
  const Vec3 c = o.position_m + o.velocity_mps * dt;
  const double g = std::min(params_.uncertainty_growth_mps * dt, params_.max_uncertainty_growth_m);
  const Vec3 half = o.half_extent_m + Vec3(g, g, 0.0);
  return {c - half, c + half};
}

Aabb DynamicObstacleTracker::predictedBox(const Track& t, double time_s) const {
  return predictBox(t.obs, time_s);
}

bool DynamicObstacleTracker::measure(Measurement& m, const FrameInfo& f) const {
  const Vec3& camera_m = f.camera_m;
  const double floor_z = f.floor_z;
  const double top_z = f.top_z;
  Aabb seen;
  bool touches_top = false;
  bool touches_bottom = false;
  m.partial = false;
  for (const int i : m.points) {
    seen.extend(points_[i].p_m);
    touches_top = touches_top || points_[i].v == f.first_v;
    touches_bottom = touches_bottom || points_[i].v == f.last_v;
    m.partial = m.partial || points_[i].cut;
  }
  m.person_like =
      (touches_top || seen.max.z() >= floor_z + params_.min_top_m) &&
      (touches_top || touches_bottom || seen.max.z() - seen.min.z() >= params_.min_height_span_m);
  Vec3 lo = seen.min;
  Vec3 hi = seen.max;
  // The camera sees the near faces only: extend a short side away from the camera.
  const double fp = params_.min_footprint_m;
  for (int a = 0; a < 2; ++a) {
    if (hi[a] - lo[a] >= fp) continue;
    if (camera_m[a] <= lo[a]) {
      hi[a] = lo[a] + fp;
    } else if (camera_m[a] >= hi[a]) {
      lo[a] = hi[a] - fp;
    } else {
      const double mid = 0.5 * (lo[a] + hi[a]);
      lo[a] = mid - 0.5 * fp;
      hi[a] = mid + 0.5 * fp;
    }
  }
  // People stand on the floor; the top is the highest return unless the image cut it off.
  lo.z() = floor_z;
  hi.z() = touches_top ? std::max(top_z, seen.max.z()) : seen.max.z() + params_.top_margin_m;
  hi.z() = std::max(hi.z(), lo.z() + 0.1);
  m.center_m = 0.5 * (lo + hi);
  m.half_extent_m = 0.5 * (hi - lo);
  // The mask covers the extended footprint too: side faces seen at grazing angles have few
  // sampled returns but many pixels.
  m.mask_box = Aabb(Vec3(lo.x(), lo.y(), seen.min.z()), Vec3(hi.x(), hi.y(), seen.max.z()));
  if (touches_top) m.mask_box.max.z() = std::max(top_z, seen.max.z());
  const Vec3 size = seen.size();
  return size.x() <= params_.max_footprint_m && size.y() <= params_.max_footprint_m;
}

void DynamicObstacleTracker::correct(Track& t, const Measurement& m, double time_s) const {
  const double dt = std::max(0.0, time_s - t.filter_time_s);
  const double q = params_.process_accel_mps2 * params_.process_accel_mps2;
  // A cluster cut by the image's side or by an occluder is only part of the obstacle: its centre
  // moves as the cut moves, not as the obstacle does. An established track rides through such
  // views on its prediction while it stays close to them; otherwise the centre is fused as less
  // certain.
  const Vec2 predicted(t.fx.p + t.fx.v * dt, t.fy.p + t.fy.v * dt);
  const bool established =
      t.obs.confirmed && t.full_observations >= kEstablishedFactor * params_.confirm_observations;
  const bool ride = m.partial && established &&
                    (predicted - m.center_m.head<2>()).norm() <=
                        std::max(params_.min_footprint_m, kMinRideDistance_m);
  const double sigma = params_.measurement_stddev_m * (m.partial ? kPartialNoiseFactor : 1.0);
  const double r = sigma * sigma;
  auto step = [&](AxisFilter& f, double z) {
    // Predict (constant velocity, white acceleration), then fuse the measured centre.
    f.p += f.v * dt;
    const double ppp = f.ppp + 2.0 * dt * f.ppv + dt * dt * f.pvv + q * dt * dt * dt * dt / 4.0;
    const double ppv = f.ppv + dt * f.pvv + q * dt * dt * dt / 2.0;
    const double pvv = f.pvv + q * dt * dt;
    if (ride) {
      f.ppp = ppp;
      f.ppv = ppv;
      f.pvv = pvv;
      return;
    }
    const double s = ppp + r;
    const double kp = ppp / s;
    const double kv = ppv / s;
    const double y = z - f.p;
    f.p += kp * y;
    f.v += kv * y;
    f.ppp = (1.0 - kp) * ppp;
    f.ppv = (1.0 - kp) * ppv;
    f.pvv = pvv - kv * ppv;
  };
  step(t.fx, m.center_m.x());
  step(t.fy, m.center_m.y());
  if (!m.partial && t.full_observations == 0) {
    // The first complete view: the position the partial ones suggested (a centre moving with the
    // cut) is replaced and the velocity made uncertain again; an unconfirmed track counts its
    // travel from here.
    const double r0 = params_.measurement_stddev_m * params_.measurement_stddev_m;
    const double s0 = params_.initial_speed_stddev_mps * params_.initial_speed_stddev_mps;
    t.fx = {m.center_m.x(), t.fx.v, r0, 0.0, s0};
    t.fy = {m.center_m.y(), t.fy.v, r0, 0.0, s0};
    if (!t.obs.confirmed) t.first_center_m = m.center_m;
  }
  const double speed = std::hypot(t.fx.v, t.fy.v);
  if (speed > params_.max_speed_mps) {
    t.fx.v *= params_.max_speed_mps / speed;
    t.fy.v *= params_.max_speed_mps / speed;
  }
  t.filter_time_s = time_s;

  const double a = params_.extent_smoothing;
  TrackedObstacle& o = t.obs;
  if (!ride) {  // a partial view's extent is not the obstacle's
    o.half_extent_m = (1.0 - a) * o.half_extent_m + a * m.half_extent_m;
    o.position_m.z() = (1.0 - a) * o.position_m.z() + a * m.center_m.z();
  }
  o.position_m.head<2>() = Vec2(t.fx.p, t.fy.p);
  o.velocity_mps = Vec3(t.fx.v, t.fy.v, 0.0);
  o.stamp_s = time_s;
  ++o.observations;
  if (!m.partial) ++t.full_observations;
  if (m.person_like) ++t.person_observations;
  if (!o.confirmed && o.observations >= params_.confirm_observations && t.person_observations > 0 &&
      xyDistance(o.position_m, t.first_center_m) >= params_.confirm_travel_m) {
    o.confirmed = true;
    t.slow_since_s = -1.0;
  }
  // A confirmed track that stands still for long is demoted to tentative, so its returns reach
  // the map again (as a static obstacle) and it must travel confirm_travel_m anew to count as
  // moving. This ends false detections on static structure that the map keeps reading as free
  // (they came back every frame and held the planner hovering next to them), at the price of a
  // person standing still that long being handled as static.
  if (o.confirmed) {
    if (std::hypot(t.fx.v, t.fy.v) >= params_.stationary_speed_mps) {
      t.slow_since_s = -1.0;
    } else if (t.slow_since_s < 0.0) {
      t.slow_since_s = time_s;
    } else if (time_s - t.slow_since_s >= params_.stationary_timeout_s) {
      o.confirmed = false;
      t.first_center_m = o.position_m;
      t.slow_since_s = -1.0;
    }
  }
  t.seen_through = 0;
  t.observed_now = true;
  t.mask_box = m.mask_box;
}

bool DynamicObstacleTracker::seenThroughBefore(const PastFrame& f, const CameraModel& camera,
                                               const Vec3& p_world) const {
  const Vec3 pc = f.T_cw * p_world;
  if (pc.x() < kMinDepth_m) return false;
  const auto px = camera.project(pc);
  const auto u0 = static_cast<int>(std::lround(px->x()));
  const auto v0 = static_cast<int>(std::lround(px->y()));
  const int w = camera.width();
  const int h = camera.height();
  if (u0 < 1 || v0 < 1 || u0 > w - 2 || v0 > h - 2) return false;
  // Every ray around p's direction went at least the margin further than p, so p was empty then.
  // The margin stays well above the depth noise.
  const double margin =
      std::max(params_.motion_margin_m, kNoiseMarginFactor * camera.params().noise_stddev_m);
  const double beyond = pc.x() + margin;
  const bool free_to_range = pc.norm() + margin <= camera.range_m();
  for (int v = v0 - 1; v <= v0 + 1; ++v) {
    for (int u = u0 - 1; u <= u0 + 1; ++u) {
      const float d = f.depth_m[static_cast<std::size_t>(v) * w + u];
      if (std::isinf(d) && d > 0.0f) {
        if (!free_to_range) return false;
      } else if (!(static_cast<double>(d) > beyond)) {
        return false;  // something at or before p, or no information (NaN)
      }
    }
  }
  return true;
}

void DynamicObstacleTracker::publish() {
  all_.clear();
  confirmed_.clear();
  for (const Track& t : tracks_) {
    all_.push_back(t.obs);
    if (t.obs.confirmed) confirmed_.push_back(t.obs);
  }
  // Both lists are in id order; so is their merge.
  if (ghosts_.empty()) return;
  std::vector<TrackedObstacle> tracks;
  tracks.swap(confirmed_);
  std::size_t i = 0, j = 0;
  while (i < tracks.size() || j < ghosts_.size()) {
    const bool take_track =
        j == ghosts_.size() || (i < tracks.size() && tracks[i].id < ghosts_[j].id);
    confirmed_.push_back(take_track ? tracks[i++] : ghosts_[j++]);
  }
}

void DynamicObstacleTracker::spawnGhost(const Track& t, double now, const OccupancyMap& map) {
  const TrackedObstacle& o = t.obs;
  // The lane: the way the track walked over its last few seconds of observations. One that did
  // not walk briskly leaves no ghost: slow tracks are mostly false detections on structure, and
  // their headings are noise.
  if (t.recent.empty()) return;
  Vec3 walked = t.recent.back().second - t.recent.front().second;
  walked.z() = 0.0;
  if (walked.norm() < kGhostMinWalk_m) return;
  const Vec3 u = walked.normalized();
  const double s_first = (t.first_center_m - o.position_m).dot(u);
  // How far the lane runs free from the last estimate, up to `limit`, in direction sign * u.
  const double step = 0.5 * map.resolution();
  const Vec3 probe = ghostProbeAnchor(o);
  const auto reach = [&](double limit, double sign) {
    double s = 0.0;
    while (s + step <= limit) {
      const VoxelIndex v = map.lattice().indexOf(probe + sign * (s + step) * u);
      if (!map.contains(v) || map.state(v) == VoxelState::kOccupied) break;
      s += step;
    }
    return s;
  };
  GhostLane lane;
  lane.direction = u;
  lane.max_m = reach(std::max(0.0, s_first) + params_.ghost_extend_m, 1.0);
  lane.min_m = -reach(-std::min(0.0, s_first) + params_.ghost_extend_m, -1.0);
  lane.spread_mps = std::min(
      params_.max_speed_mps,
      std::max(params_.ghost_min_spread_mps, params_.ghost_speed_factor * t.peak_speed_mps));
  Ghost g;
  g.base = o;
  g.base.velocity_mps = Vec3::Zero();
  g.base.half_extent_m += Vec3(params_.ghost_lateral_m, params_.ghost_lateral_m, 0.0);
  g.base.ghost = lane;
  // The interval is the last estimate at its stamp; updateGhosts grows it.
  g.pieces.push_back({next_id_++, 0.0, 0.0});
  g.expiry_s = now + params_.ghost_timeout_s;
  g.last_observed_s = o.stamp_s;
  ghost_lanes_.push_back(std::move(g));
  ++ghost_count_;
}

void DynamicObstacleTracker::updateGhosts(const DepthImage& image, const CameraModel& camera,
                                          const Isometry3& T_cw, double now) {
  ghosts_.clear();
  if (ghost_lanes_.empty()) return;
  const int w = camera.width();
  const int h = camera.height();
  // True if the frame saw through world point p (see ghost_clear_margin_m).
  const auto clearAt = [&](const Vec3& p) {
    const Vec3 pc = T_cw * p;
    if (!camera.inFrustum(pc)) return false;
    const auto px = camera.project(pc);
    if (!px) return false;
    const auto u = static_cast<int>(std::lround(px->x()));
    const auto v = static_cast<int>(std::lround(px->y()));
    if (u < 0 || v < 0 || u >= w || v >= h) return false;
    return seesBeyond(image.at(u, v), pc, params_.ghost_clear_margin_m, camera.range_m());
  };
  std::erase_if(ghost_lanes_, [&](Ghost& g) {
    if (now >= g.expiry_s - 1e-9) return true;
    TrackedObstacle& b = g.base;
    const GhostLane& lane = *b.ghost;
    // Grow every piece to now; pieces that meet merge (the lower id stays).
    const double grow = lane.spread_mps * std::max(0.0, now - b.stamp_s);
    b.stamp_s = now;
    std::vector<Ghost::Piece> grown;
    for (Ghost::Piece q : g.pieces) {
      q.lo_m = std::max(lane.min_m, q.lo_m - grow);
      q.hi_m = std::min(lane.max_m, q.hi_m + grow);
      if (!grown.empty() && q.lo_m <= grown.back().hi_m) {
        grown.back().hi_m = std::max(grown.back().hi_m, q.hi_m);
        grown.back().id = std::min(grown.back().id, q.id);
      } else {
        grown.push_back(q);
      }
    }
    // Found again: a confirmed track observed now stands on the lane where the person may be.
    // Only a track first seen after the lost one's last observation can be that person: one seen
    // alongside it is someone else crossing the lane, and the person is still out of view.
    for (const Track& t : tracks_) {
      if (!t.obs.confirmed || !t.observed_now) continue;
      if (t.obs.first_seen_s <= g.last_observed_s) continue;
      for (const Ghost::Piece& q : grown) {
        if (xySegmentDistance(t.obs.position_m, b.position_m + q.lo_m * lane.direction,
                              b.position_m + q.hi_m * lane.direction) <= params_.gate_m)
          return true;
      }
    }
    // Samples along each piece; those seen clear (at chest height, and half a body to either side)
    // are cut out, and each run of the others stays (the first keeps the piece's id).
    const Vec3 side(-lane.direction.y(), lane.direction.x(), 0.0);
    const Vec3 probe = ghostProbeAnchor(b);
    const double body =
        std::max(0.0, std::max(b.half_extent_m.x(), b.half_extent_m.y()) - params_.ghost_lateral_m);
    g.pieces.clear();
    for (const Ghost::Piece& q : grown) {
      const double length = q.hi_m - q.lo_m;
      const int n = 2 + static_cast<int>(std::ceil(length / kGhostSample_m));
      const double ds = length / (n - 1);
      int run_start = -1;
      bool first = true;
      for (int k = 0; k <= n; ++k) {
        bool open = false;  // a possible place (not seen clear)
        if (k < n) {
          const Vec3 p = probe + (q.lo_m + k * ds) * lane.direction;
          open = !(clearAt(p) && clearAt(p + body * side) && clearAt(p - body * side));
        }
        if (open && run_start < 0) run_start = k;
        if (open || run_start < 0) continue;
        Ghost::Piece piece;
        piece.id = first ? q.id : next_id_++;
        piece.lo_m = std::max(q.lo_m, q.lo_m + (run_start - 0.5) * ds);
        piece.hi_m = std::min(q.hi_m, q.lo_m + (k - 0.5) * ds);
        first = false;
        g.pieces.push_back(piece);
        run_start = -1;
      }
    }
    return g.pieces.empty();
  });
  // Published in id order (split pieces took new ids).
  std::vector<std::tuple<int, std::size_t, std::size_t>> order;  // id, ghost, piece
  for (std::size_t i = 0; i < ghost_lanes_.size(); ++i) {
    for (std::size_t k = 0; k < ghost_lanes_[i].pieces.size(); ++k) {
      order.emplace_back(ghost_lanes_[i].pieces[k].id, i, k);
    }
  }
  std::sort(order.begin(), order.end());
  for (const auto& [id, i, k] : order) {
    TrackedObstacle o = ghost_lanes_[i].base;
    o.id = id;
    o.ghost->lo_m = ghost_lanes_[i].pieces[k].lo_m;
    o.ghost->hi_m = ghost_lanes_[i].pieces[k].hi_m;
    ghosts_.push_back(std::move(o));
  }
}

TrackerFrameStats DynamicObstacleTracker::update(const DepthImage& image, const CameraModel& camera,
                                                 const OccupancyMap& map,
                                                 std::vector<std::uint8_t>& dynamic_mask) {
  const int w = camera.width();
  const int h = camera.height();
  if (image.width != w || image.height != h ||
      image.depth_m.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h)) {
    throw std::invalid_argument("DynamicObstacleTracker::update: image size differs from camera");
  }
  dynamic_mask.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  TrackerFrameStats stats;

  const double now = image.stamp_s;
  const Isometry3 T_wc = camera.cameraToWorld(image.body_pose);
  const Mat3 R = T_wc.linear();
  const Vec3 origin = T_wc.translation();
  const Isometry3 T_cw = T_wc.inverse();
  const double floor_z = map.bounds().min.z();
  const double top_z = map.bounds().max.z();
  const double z_min = floor_z + params_.floor_clearance_m;
  const double range2 = camera.range_m() * camera.range_m();
  const VoxelLattice& lattice = map.lattice();

  // Log-odds thresholds. A voxel at the lower clamp has seen as much free evidence as it can.
  const OccupancyMapParams& mp = map.params();
  const double n_miss = params_.free_observations * logit(mp.p_miss);
  const auto free_max = static_cast<float>(std::max(n_miss, logit(mp.p_clamp_min)) * (1.0 - 1e-4));
  const auto static_min = static_cast<float>(logit(params_.static_probability));

  const int stride =
      std::max(1, static_cast<int>(std::lround(static_cast<double>(w) / params_.sample_width_px)));
  const double behind_step = 0.25 * map.resolution();
  const int offset = stride / 2;
  FrameInfo frame;
  frame.camera_m = origin;
  frame.floor_z = floor_z;
  frame.top_z = top_z;
  frame.first_u = offset;
  frame.last_u = offset + (w - 1 - offset) / stride * stride;
  frame.first_v = offset;
  frame.last_v = offset + (h - 1 - offset) / stride * stride;

  // Where the live tracks may be now: returns inside these boxes belong to them.
  struct Gate {
    Aabb box;
    bool confirmed;
  };
  std::vector<Gate> gates;
  gates.reserve(tracks_.size());
  for (Track& t : tracks_) {
    t.observed_now = false;
    gates.push_back({predictedBox(t, now).inflated(params_.gate_margin_m), t.obs.confirmed});
  }

  // A recent frame to compare with (see seenThroughBefore()), if the history has one.
  const PastFrame* reference = nullptr;
  if (!history_.empty() &&
      (now < history_.back().stamp_s || history_.back().depth_m.size() != image.depth_m.size() ||
       !sameGeometry(history_.back().camera, camera.params()))) {
    history_.clear();  // time went back or the camera changed: the history no longer applies
  }
  for (const PastFrame& f : history_) {
    if (now - f.stamp_s >= params_.motion_reference_s - 1e-9) reference = &f;
  }

  // 1. Dynamic returns on the sample grid.
  points_.clear();
  for (int v = offset; v < h; v += stride) {
    for (int u = offset; u < w; u += stride) {
      const float d = image.at(u, v);
      if (!(d > 0.0f) || !std::isfinite(d)) continue;
      const Vec3 pc = static_cast<double>(d) * camera.pixelRay(u, v);
      if (pc.squaredNorm() > range2) continue;
      const Vec3 p = R * pc + origin;
      if (p.z() < z_min) continue;
      const VoxelIndex idx =
          lattice.indexOf(p + (OccupancyMap::kSurfaceBias_m / pc.norm()) * (p - origin));
      const VoxelState st = map.state(idx);
      // Known free space behind the return (see free_behind_m); evaluated only when needed.
      auto backed = [&] {
        if (params_.free_behind_m <= 0.0) return true;
        const Vec3 ray = p - origin;
        for (int a = 0; a < 3; ++a) {
          if (ray[a] == 0.0) continue;
          VoxelIndex n = idx;
          n[a] += ray[a] > 0.0 ? 1 : -1;
          if (map.state(n) == VoxelState::kUnknown) return false;
        }
        // Oblique views are what free partly filled voxels of walls: not evidence.
        Vec3 into;
        if (!surfaceInto(image, camera, R, u, v, p, origin, into)) return false;
        return freeBehind(map, p, into, params_.free_behind_m, behind_step);
      };
      bool dynamic =
          st == VoxelState::kFree && map.logOdds(idx) <= free_max &&
          clearAround(map, p, idx, params_.clearance_voxels, params_.unknown_clearance_m) &&
          backed();
      if (!dynamic && reference != nullptr &&
          (st != VoxelState::kOccupied || map.logOdds(idx) < static_min)) {
        dynamic = seenThroughBefore(*reference, camera, p);
      }
      for (std::size_t g = 0; !dynamic && g < gates.size(); ++g) {
        if (!gates[g].box.contains(p)) continue;
        dynamic = gates[g].confirmed
                      ? (st != VoxelState::kOccupied || map.logOdds(idx) < static_min)
                      : st == VoxelState::kFree && backed();
      }
      if (!dynamic) continue;
      // Cut at the image's side or by something in front, next to it in the image.
      bool cut = u == frame.first_u || u == frame.last_u;
      for (const int nu : {u - stride, u + stride}) {
        if (cut || nu < 0 || nu >= w) continue;
        const float dn = image.at(nu, v);
        cut = dn > 0.0f && static_cast<double>(dn) < static_cast<double>(d) - kOcclusionJump_m;
      }
      points_.push_back({p, u, v, cut});
    }
  }
  stats.dynamic_points = static_cast<int>(points_.size());

  // 2. Connected components on the sample grid: returns up to kClusterWindow samples apart in
  // the image (so one missing sample does not split a person) and within cluster_gap_m in space
  // (so a person in front of another, or of a wall, stays apart from it).
  measurements_.clear();
  {
    const int gw = (w - 1 - offset) / stride + 1;
    const int gh = (h - 1 - offset) / stride + 1;
    grid_.assign(static_cast<std::size_t>(gw) * static_cast<std::size_t>(gh), -1);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const int su = (points_[i].u - offset) / stride;
      const int sv = (points_[i].v - offset) / stride;
      grid_[static_cast<std::size_t>(sv) * gw + su] = static_cast<int>(i);
    }
    const double gap2 = params_.cluster_gap_m * params_.cluster_gap_m;
    std::vector<int> parent(points_.size());
    std::iota(parent.begin(), parent.end(), 0);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const int su = (points_[i].u - offset) / stride;
      const int sv = (points_[i].v - offset) / stride;
      for (int dv = 0; dv <= kClusterWindow && sv + dv < gh; ++dv) {
        for (int du = -kClusterWindow; du <= kClusterWindow; ++du) {
          if ((dv == 0 && du <= 0) || su + du < 0 || su + du >= gw) continue;
          const int j = grid_[static_cast<std::size_t>(sv + dv) * gw + (su + du)];
          if (j < 0 || (points_[i].p_m - points_[j].p_m).squaredNorm() > gap2) continue;
          const int a = findRoot(parent, static_cast<int>(i));
          const int b = findRoot(parent, j);
          if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
      }
    }
    // Components numbered by their first point (row-major): deterministic.
    std::vector<int> label(points_.size(), -1);
    std::vector<std::vector<int>> members;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const int root = findRoot(parent, static_cast<int>(i));
      if (label[root] < 0) {
        label[root] = static_cast<int>(members.size());
        members.emplace_back();
      }
      members[label[root]].push_back(static_cast<int>(i));
    }
    for (auto& pts : members) {
      if (static_cast<int>(pts.size()) < params_.min_cluster_points) continue;
      Measurement m;
      m.points = std::move(pts);
      if (!measure(m, frame)) continue;
      m.primary_points = m.points.size();
      measurements_.push_back(std::move(m));
    }
  }
  stats.clusters = static_cast<int>(measurements_.size());

  // 3. Greedy nearest-neighbour association inside each track's gate.
  std::vector<double> gate_radius(tracks_.size());
  std::vector<Vec3> predicted(tracks_.size());
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Track& t = tracks_[i];
    const double dt = std::max(0.0, now - t.obs.stamp_s);
    predicted[i] = t.obs.position_m + t.obs.velocity_mps * dt;
    gate_radius[i] = params_.gate_m + std::min(params_.uncertainty_growth_mps * dt,
                                               params_.max_uncertainty_growth_m);
  }
  // Distances are to the stretch between the last estimate and the prediction: an obstacle that
  // stopped or slowed down (at a waypoint, behind an occluder) is still found.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    for (std::size_t j = 0; j < measurements_.size(); ++j) {
      const double d =
          xySegmentDistance(measurements_[j].center_m, tracks_[i].obs.position_m, predicted[i]);
      if (d <= gate_radius[i]) pairs.emplace_back(d, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> cluster_track(measurements_.size(), -1);
  std::vector<int> track_cluster(tracks_.size(), -1);
  for (const auto& [d, i, j] : pairs) {
    if (track_cluster[i] >= 0 || cluster_track[j] >= 0) continue;
    track_cluster[i] = static_cast<int>(j);
    cluster_track[j] = static_cast<int>(i);
  }
  // A leftover cluster inside a gate is a piece of that track's obstacle (e.g. split by an
  // occluder): its points join the track's measurement. The nearest such track wins.
  std::vector<bool> spawn(measurements_.size(), false);
  for (std::size_t j = 0; j < measurements_.size(); ++j) {
    if (cluster_track[j] >= 0) continue;
    int best = -1;
    for (const auto& [d, i, jj] : pairs) {
      if (jj == j && track_cluster[i] >= 0) {
        best = track_cluster[i];
        break;  // pairs are sorted by distance
      }
    }
    if (best < 0) {
      spawn[j] = true;
      continue;
    }
    Measurement& target = measurements_[best];
    target.points.insert(target.points.end(), measurements_[j].points.begin(),
                         measurements_[j].points.end());
  }
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (track_cluster[i] < 0) continue;
    Measurement& m = measurements_[track_cluster[i]];
    if (m.points.size() > m.primary_points && !measure(m, frame)) {
      // The pieces together are too big for one obstacle: keep the matched cluster alone.
      m.points.resize(m.primary_points);
      measure(m, frame);
    }
    correct(tracks_[i], m, now);
    // The recent way it walked, for the lane of its ghost.
    std::deque<std::pair<double, Vec3>>& recent = tracks_[i].recent;
    recent.emplace_back(now, tracks_[i].obs.position_m);
    while (recent.size() > 1 && now - recent.front().first > kGhostWindow_s) recent.pop_front();
  }

  // 4. Tracks not observed: count frames in which the camera saw through their predicted centre,
  // then drop the stale ones.
  for (Track& t : tracks_) {
    if (t.observed_now) continue;
    const Vec3 c = predicted[&t - tracks_.data()];
    const Vec3 pc = T_cw * c;
    if (!camera.inFrustum(pc)) continue;
    const auto px = camera.project(pc);
    if (!px) continue;
    const auto u0 = static_cast<int>(std::lround(px->x()));
    const auto v0 = static_cast<int>(std::lround(px->y()));
    const double reach = std::hypot(t.obs.half_extent_m.x(), t.obs.half_extent_m.y()) + 0.1;
    bool through = true;
    bool any = false;
    for (int v = std::max(0, v0 - 1); through && v <= std::min(h - 1, v0 + 1); ++v) {
      for (int u = std::max(0, u0 - 1); through && u <= std::min(w - 1, u0 + 1); ++u) {
        any = true;
        through = seesBeyond(image.at(u, v), pc, reach, camera.range_m());
      }
    }
    if (any && through) ++t.seen_through;
  }
  const auto lost = [&](const Track& t) {
    if (t.observed_now) return false;
    const double unseen = now - t.obs.stamp_s;
    const double limit = t.obs.confirmed ? params_.coast_timeout_s : params_.tentative_timeout_s;
    return unseen > limit || t.seen_through >= params_.seen_through_frames;
  };
  for (const Track& t : tracks_) {
    if (params_.ghost_timeout_s > 0.0 && t.obs.confirmed && lost(t)) spawnGhost(t, now, map);
  }
  std::erase_if(tracks_, lost);

  // 5. New tentative tracks for clusters no track explains.
  for (std::size_t j = 0; j < measurements_.size(); ++j) {
    if (!spawn[j]) continue;
    const Measurement& m = measurements_[j];
    Track t;
    t.obs.id = next_id_++;
    t.obs.position_m = m.center_m;
    t.obs.half_extent_m = m.half_extent_m;
    t.obs.stamp_s = now;
    t.obs.first_seen_s = now;
    t.obs.observations = 1;
    t.full_observations = m.partial ? 0 : 1;
    t.person_observations = m.person_like ? 1 : 0;
    t.obs.confirmed = params_.confirm_observations <= 1 && params_.confirm_travel_m <= 0.0 &&
                      t.person_observations > 0;
    const double r = params_.measurement_stddev_m * params_.measurement_stddev_m;
    const double s = params_.initial_speed_stddev_mps * params_.initial_speed_stddev_mps;
    t.fx = {m.center_m.x(), 0.0, r, 0.0, s};
    t.fy = {m.center_m.y(), 0.0, r, 0.0, s};
    t.first_center_m = m.center_m;
    t.filter_time_s = now;
    t.observed_now = true;
    t.integrated_s = now;  // the first frame is masked; the period starts here
    t.mask_box = m.mask_box;
    tracks_.push_back(std::move(t));
  }

  // 6. Duplicates (two tracks on one obstacle): keep the confirmed, then the older one.
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    for (std::size_t j = i + 1; j < tracks_.size(); ++j) {
      if (xyDistance(tracks_[i].obs.position_m, tracks_[j].obs.position_m) >=
          params_.merge_distance_m) {
        continue;
      }
      const TrackedObstacle& a = tracks_[i].obs;
      const TrackedObstacle& b = tracks_[j].obs;
      const bool keep_a = std::tuple(a.confirmed, a.observations, -a.id) >=
                          std::tuple(b.confirmed, b.observations, -b.id);
      if (keep_a) {
        tracks_.erase(tracks_.begin() + static_cast<std::ptrdiff_t>(j));
        --j;
      } else {
        tracks_.erase(tracks_.begin() + static_cast<std::ptrdiff_t>(i));
        j = i;  // restart the inner loop for the track now at i
      }
    }
  }

  // 7. The mask: every pixel whose return lies in the box of a track observed now, except for
  // the periodic frames an unconfirmed track leaves to the map (see tentative_integrate_period_s).
  for (Track& t : tracks_) {
    if (!t.observed_now) continue;
    if (!t.obs.confirmed && now - t.integrated_s >= params_.tentative_integrate_period_s - 1e-9) {
      t.integrated_s = now;
      continue;
    }
    Aabb box = t.mask_box.inflated(params_.mask_margin_m);
    box.min.z() = z_min;  // people stand on the floor: cover the lowest returns too
    // Pixel rectangle of the box's projection (the whole image if a corner is near the camera).
    int u_lo = 0, u_hi = w - 1, v_lo = 0, v_hi = h - 1;
    bool near = false;
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    for (int k = 0; k < 8 && !near; ++k) {
      const Vec3 corner((k & 1) ? box.max.x() : box.min.x(), (k & 2) ? box.max.y() : box.min.y(),
                        (k & 4) ? box.max.z() : box.min.z());
      const Vec3 cc = T_cw * corner;
      if (cc.x() < kMinDepth_m) {
        near = true;
        break;
      }
      const auto px = camera.project(cc);
      umin = std::min(umin, px->x());
      umax = std::max(umax, px->x());
      vmin = std::min(vmin, px->y());
      vmax = std::max(vmax, px->y());
    }
    if (!near) {
      if (umax < -1.0 || vmax < -1.0 || umin > w || vmin > h) continue;
      u_lo = std::max(0, static_cast<int>(std::floor(umin)) - 1);
      u_hi = std::min(w - 1, static_cast<int>(std::ceil(umax)) + 1);
      v_lo = std::max(0, static_cast<int>(std::floor(vmin)) - 1);
      v_hi = std::min(h - 1, static_cast<int>(std::ceil(vmax)) + 1);
    }
    for (int v = v_lo; v <= v_hi; ++v) {
      for (int u = u_lo; u <= u_hi; ++u) {
        const std::size_t k = static_cast<std::size_t>(v) * w + u;
        if (dynamic_mask[k]) continue;
        const float d = image.depth_m[k];
        if (!(d > 0.0f) || !std::isfinite(d)) continue;
        const Vec3 pc = static_cast<double>(d) * camera.pixelRay(u, v);
        const Vec3 p = R * pc + origin;
        if (!box.contains(p)) continue;
        // Static structure inside the box stays in the map.
        const VoxelIndex idx =
            lattice.indexOf(p + (OccupancyMap::kSurfaceBias_m / pc.norm()) * (p - origin));
        if (map.state(idx) == VoxelState::kOccupied && map.logOdds(idx) >= static_min) continue;
        dynamic_mask[k] = 1;
        ++stats.masked_pixels;
      }
    }
  }

  // 8. Keep this frame for later comparisons, a few per reference interval.
  if (history_.empty() ||
      now - history_.back().stamp_s >= 0.5 * params_.motion_reference_s - 1e-9) {
    PastFrame f;
    if (!history_.empty() && now - history_.front().stamp_s > 2.0 * params_.motion_reference_s) {
      f = std::move(history_.front());  // reuse the oldest frame's storage
      history_.pop_front();
    }
    f.stamp_s = now;
    f.T_cw = T_cw;
    f.camera = camera.params();
    f.depth_m = image.depth_m;
    history_.push_back(std::move(f));
  }
  while (history_.size() > 1 && now - history_.front().stamp_s > 2.0 * params_.motion_reference_s) {
    history_.pop_front();
  }

  for (Track& t : tracks_) {
    if (t.obs.confirmed && !t.ever_confirmed) {
      t.ever_confirmed = true;
      ++confirmed_track_count_;
    }
    if (t.obs.confirmed) {
      t.peak_speed_mps = std::max(t.peak_speed_mps, t.obs.velocity_mps.head<2>().norm());
    }
  }
  updateGhosts(image, camera, T_cw, now);
  publish();
  stats.tracks = static_cast<int>(all_.size());
  stats.confirmed = static_cast<int>(confirmed_.size() - ghosts_.size());
  stats.ghosts = static_cast<int>(ghosts_.size());
  return stats;
}

}  // namespace dep
