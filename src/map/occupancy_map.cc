#include "dep/map/occupancy_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "dep/core/config_error.h"
#include "dep/geometry/dda.h"

namespace dep {
namespace {

// Per-frame voxel flags, stored in the low bits of OccupancyMap::mark_.
constexpr std::uint32_t kMarkBits = 4;
constexpr std::uint32_t kFlagMask = (1u << kMarkBits) - 1u;
constexpr std::uint32_t kEndpoint = 1u;  // in endpoints_ this frame
constexpr std::uint32_t kHit = 2u;       // some ray ends here: updated as a hit
constexpr std::uint32_t kFreed = 4u;     // already updated as a miss this frame
constexpr std::uint32_t kPassFree = 8u;  // a ray leaves the grid through this voxel
constexpr std::uint32_t kMaxFrame = (std::numeric_limits<std::uint32_t>::max() >> kMarkBits) - 1u;

// kSampled ray selection (see integrate()).
constexpr int kBulkSub = 2;     // full rays: one per 2x2x2 sub-cell of an end voxel
constexpr int kTailSub = 8;     // tails: one per 8x8x8 sub-cell of an end voxel
constexpr int kTailVoxels = 2;  // voxels a tail frees in front of its end voxel
constexpr int kTailShift = 3;   // log2(kTailSub)
static_assert(kTailSub == 1 << kTailShift && kBulkSub == 1 << (kTailShift - 2),
              "sub-cells are found by shifting the fine cell index");
// Per end voxel: one word for the bulk sub-cells, kTailSub^3 / 64 words for the tail sub-cells.
constexpr std::size_t kMaskWords = 1 + (kTailSub * kTailSub * kTailSub) / 64;

// floor() for |x| < 2^31 without a libm call (the default x86-64 target lacks roundsd).
inline int floorToInt(double x) {
  const int i = static_cast<int>(x);
  return i - (static_cast<double>(i) > x ? 1 : 0);
}

constexpr std::uint8_t kUnknownByte = static_cast<std::uint8_t>(VoxelState::kUnknown);
constexpr std::uint8_t kFreeByte = static_cast<std::uint8_t>(VoxelState::kFree);
constexpr std::uint8_t kOccupiedByte = static_cast<std::uint8_t>(VoxelState::kOccupied);

// OctoMap computes log-odds in float; doing the same keeps decisions at the threshold identical.
float logOddsOf(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

std::string show(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void requireOpen(double value, double lo, double hi, const std::string& field) {
  requireFinite(value, field);
  if (!(value > lo && value < hi)) {
    throw ConfigError(field, "expected a number in the open interval (" + show(lo) + ", " +
                                 show(hi) + "), got " + show(value));
  }
}

bool sameRays(const CameraParams& a, const CameraParams& b) {
  return a.width_px == b.width_px && a.height_px == b.height_px && a.hfov_deg == b.hfov_deg &&
         a.vfov_deg == b.vfov_deg;
}

// Parameter interval [t0, t1] of the segment from + t (to - from), t in [0, 1], inside `box`.
bool clipSegment(const Aabb& box, const Vec3& from, const Vec3& to, double& t0, double& t1) {
  t0 = 0.0;
  t1 = 1.0;
  const Vec3 d = to - from;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (from[a] < box.min[a] || from[a] > box.max[a]) return false;
      continue;
    }
    double ta = (box.min[a] - from[a]) / d[a];
    double tb = (box.max[a] - from[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

std::string_view toString(VoxelState state) {
  switch (state) {
    case VoxelState::kUnknown:
      return "unknown";
    case VoxelState::kFree:
      return "free";
    case VoxelState::kOccupied:
      return "occupied";
  }
  return "?";
}

std::string_view toString(VoxelClass voxel_class) {
  switch (voxel_class) {
    case VoxelClass::kFree:
      return "free";
    case VoxelClass::kOccupied:
      return "occupied";
    case VoxelClass::kUnknownNormal:
      return "unknown_normal";
    case VoxelClass::kUnknownFrontier:
      return "unknown_frontier";
    case VoxelClass::kUnknownSurface:
      return "unknown_surface";
  }
  return "?";
}

void OccupancyMapParams::validate(const std::string& prefix) const {
  requireInRange(resolution_m, 0.01, 10.0, prefix + ".resolution_m");
  requireOpen(p_hit, 0.5, 1.0, prefix + ".p_hit");
  requireOpen(p_miss, 0.0, 0.5, prefix + ".p_miss");
  requireOpen(p_occupied, 0.0, 1.0, prefix + ".p_occupied");
  requireOpen(p_clamp_min, 0.0, p_occupied, prefix + ".p_clamp_min");
  requireOpen(p_clamp_max, p_occupied, 1.0, prefix + ".p_clamp_max");
}

void MapUpdate::clear() {
  changed = VoxelBlockRange{};
  changed_box = Aabb{};
  state_changes = 0;
  newly_known = 0;
  voxels_updated = 0;
  occupancy_flips.clear();
}

namespace {
VoxelBlockRange unite(const VoxelBlockRange& a, const VoxelBlockRange& b) {
  if (a.count() == 0) return b;
  if (b.count() == 0) return a;
  const VoxelIndex lo = a.min.cwiseMin(b.min);
  const VoxelIndex hi = (a.min + a.dims).cwiseMax(b.min + b.dims);
  return {lo, hi - lo};
}
}  // namespace

void MapUpdate::merge(const MapUpdate& other) {
  changed = unite(changed, other.changed);
  changed_box.extend(other.changed_box);
  state_changes += other.state_changes;
  newly_known += other.newly_known;
  voxels_updated += other.voxels_updated;
  occupancy_flips.insert(occupancy_flips.end(), other.occupancy_flips.begin(),
                         other.occupancy_flips.end());
}

void MapUpdate::record(const VoxelLattice& lattice, const VoxelIndex& index, VoxelState before,
                       VoxelState after) {
  if (before == after) return;
  ++state_changes;
  if (before == VoxelState::kUnknown) ++newly_known;
  if ((before == VoxelState::kOccupied) != (after == VoxelState::kOccupied)) {
    occupancy_flips.push_back(index);
  }
  changed = unite(changed, VoxelBlockRange{index, VoxelIndex::Ones()});
  changed_box.extend(lattice.voxelBox(index));
}

OccupancyMap::OccupancyMap(const OccupancyMapParams& params, const Aabb& bounds)
    : params_(params), lattice_(params.resolution_m), bounds_(bounds) {
  params_.validate("map");
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(bounds.min[a]) || !std::isfinite(bounds.max[a]) ||
        !(bounds.max[a] > bounds.min[a])) {
      throw ConfigError("bounds", "expected a box with finite corners and min < max on every axis");
    }
    // Keep indices on the lattice refined 8 times (integrate()) inside int range.
    const double limit = 1e8 * params_.resolution_m;
    if (std::abs(bounds.min[a]) > limit || std::abs(bounds.max[a]) > limit) {
      throw ConfigError("bounds", "corner coordinates must be below " + show(limit) + " m");
    }
  }
  range_ = VoxelBlockRange::covering(lattice_, bounds);
  if (range_.count() <= 0 || range_.count() > std::numeric_limits<std::int32_t>::max()) {
    throw ConfigError("bounds", "the box must cover between 1 and 2^31 voxels at resolution " +
                                    show(params_.resolution_m) + " m, got " +
                                    std::to_string(range_.count()));
  }
  grid_box_ = Aabb(range_.min.cast<double>() * lattice_.resolution(),
                   (range_.min + range_.dims).cast<double>() * lattice_.resolution());
  hit_ = logOddsOf(params_.p_hit);
  miss_ = logOddsOf(params_.p_miss);
  clamp_min_ = logOddsOf(params_.p_clamp_min);
  clamp_max_ = logOddsOf(params_.p_clamp_max);
  threshold_ = logOddsOf(params_.p_occupied);
  const auto n = static_cast<std::size_t>(range_.count());
  log_odds_.assign(n, 0.0f);
  state_.assign(n, kUnknownByte);
  ever_hit_.assign(n, 0);
  mark_.assign(n, 0u);
  slot_.assign(n, 0);
}

float OccupancyMap::logOdds(const VoxelIndex& index) const {
  if (!contains(index)) return 0.0f;
  const std::int64_t k = range_.linear(index);
  return state_[k] == kUnknownByte ? 0.0f : log_odds_[k];
}

VoxelClass OccupancyMap::classify(const VoxelIndex& index) const {
  if (!contains(index)) return VoxelClass::kUnknownNormal;
  const std::int64_t k = range_.linear(index);
  const std::uint8_t s = state_[k];
  if (s == kFreeByte) return VoxelClass::kFree;
  if (s == kOccupiedByte) return VoxelClass::kOccupied;
  // Bit 0: a free neighbour, bit 1: an occupied neighbour (VoxelState values 1 and 2).
  unsigned seen = 0;
  const VoxelIndex l = index - range_.min;
  const std::int64_t sy = range_.dims.x();
  const std::int64_t sz = sy * range_.dims.y();
  if (l.x() > 0) seen |= state_[k - 1];
  if (l.x() + 1 < range_.dims.x()) seen |= state_[k + 1];
  if (l.y() > 0) seen |= state_[k - sy];
  if (l.y() + 1 < range_.dims.y()) seen |= state_[k + sy];
  if (l.z() > 0) seen |= state_[k - sz];
  if (l.z() + 1 < range_.dims.z()) seen |= state_[k + sz];
  if (seen == 3u) return VoxelClass::kUnknownSurface;
  if (seen & 1u) return VoxelClass::kUnknownFrontier;
  return VoxelClass::kUnknownNormal;
}

double OccupancyMap::knownVolume_m3() const {
  const double r = lattice_.resolution();
  return static_cast<double>(known_count_) * r * r * r;
}

void OccupancyMap::setLogOdds(std::int64_t k, float value, MapUpdate& update) {
  log_odds_[k] = value;
  const std::uint8_t before = state_[k];
  const std::uint8_t after = value >= threshold_ ? kOccupiedByte : kFreeByte;
  ++update.voxels_updated;
  if (before == after) return;
  state_[k] = after;
  if (before == kUnknownByte) ++known_count_;
  if (before == kOccupiedByte) --occupied_count_;
  if (after == kOccupiedByte) ++occupied_count_;
  update.record(lattice_, range_.fromLinear(k), static_cast<VoxelState>(before),
                static_cast<VoxelState>(after));
}

void OccupancyMap::applyMiss(std::int64_t k, MapUpdate& update) {
  const float prior = state_[k] == kUnknownByte ? 0.0f : log_odds_[k];
  setLogOdds(k, std::clamp(prior + miss_, clamp_min_, clamp_max_), update);
}

void OccupancyMap::applyHit(std::int64_t k, MapUpdate& update) {
  ever_hit_[k] = 1;
  const float prior = state_[k] == kUnknownByte ? 0.0f : log_odds_[k];
  setLogOdds(k, std::clamp(prior + hit_, clamp_min_, clamp_max_), update);
}

bool OccupancyMap::setState(const VoxelIndex& index, VoxelState state) {
  MapUpdate scratch;
  return setState(index, state, scratch);
}

bool OccupancyMap::setState(const VoxelIndex& index, VoxelState state, MapUpdate& update) {
  if (!contains(index)) return false;
  const std::int64_t k = range_.linear(index);
  const auto before = static_cast<VoxelState>(state_[k]);
  if (before == state) return false;
  if (state == VoxelState::kUnknown) {
    state_[k] = kUnknownByte;
    log_odds_[k] = 0.0f;
    ever_hit_[k] = 0;
    --known_count_;
    if (before == VoxelState::kOccupied) --occupied_count_;
    update.record(lattice_, index, before, state);
  } else {
    const std::int64_t updated = update.voxels_updated;
    if (state == VoxelState::kOccupied) ever_hit_[k] = 1;
    setLogOdds(k, state == VoxelState::kOccupied ? clamp_max_ : clamp_min_, update);
    update.voxels_updated = updated;  // a direct write is not a sensor update
  }
  return true;
}

void OccupancyMap::clear() {
  std::fill(log_odds_.begin(), log_odds_.end(), 0.0f);
  std::fill(state_.begin(), state_.end(), kUnknownByte);
  std::fill(ever_hit_.begin(), ever_hit_.end(), std::uint8_t{0});
  known_count_ = 0;
  occupied_count_ = 0;
}

void OccupancyMap::prepareRays(const CameraModel& camera) {
  if (rays_valid_ && sameRays(rays_for_, camera.params())) return;
  const int w = camera.width();
  const int h = camera.height();
  ray_dirs_cam_.resize(static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      ray_dirs_cam_[static_cast<std::size_t>(v) * w + u] = camera.pixelRay(u, v);
    }
  }
  endpoints_.reserve(ray_dirs_cam_.size());
  rays_for_ = camera.params();
  rays_valid_ = true;
}

MapUpdate OccupancyMap::integrate(const DepthImage& image, const CameraModel& camera) {
  MapUpdate update;
  integrate(image, camera, update);
  return update;
}

void OccupancyMap::integrate(const DepthImage& image, const CameraModel& camera,
                             MapUpdate& update) {
  update.clear();
  if (image.width != camera.width() || image.height != camera.height() ||
      image.depth_m.size() != static_cast<std::size_t>(image.width) * image.height) {
    throw std::invalid_argument("OccupancyMap::integrate: image size does not match the camera");
  }
  prepareRays(camera);
  if (++frame_ > kMaxFrame) {
    std::fill(mark_.begin(), mark_.end(), 0u);
    frame_ = 1;
  }
  const std::uint32_t stamp = frame_ << kMarkBits;
  const auto flagsOf = [&](std::int64_t k) -> std::uint32_t {
    const std::uint32_t m = mark_[k];
    return (m & ~kFlagMask) == stamp ? (m & kFlagMask) : 0u;
  };

  const Isometry3 t_world_cam = camera.cameraToWorld(image.body_pose);
  if (!t_world_cam.matrix().allFinite()) {
    throw std::invalid_argument("OccupancyMap::integrate: the image's body pose is not finite");
  }
  const Mat3 rot = t_world_cam.linear();
  const Vec3 origin = t_world_cam.translation();
  const double range_m = camera.range_m();
  const double range2 = range_m * range_m;
  const double inv_res = 1.0 / lattice_.resolution();
  const bool per_pixel = params_.ray_sampling == RaySampling::kPerPixel;
  const int dx = range_.dims.x();
  const int dy = range_.dims.y();
  const int dz = range_.dims.z();
  const std::int64_t sy = dx;
  const std::int64_t sz = sy * dy;

  // Pass 1: per pixel, the end point and its voxel; record which voxels are hits and choose the
  // rays to cast. In kSampled mode a pixel casts a full ray only if no earlier pixel of this
  // frame ended in the same 1/kBulkSub sub-cell of its end voxel, otherwise a short tail ray if
  // none ended in the same 1/kTailSub sub-cell. Image-border pixels always cast full rays: they
  // bound the frustum, where no neighbouring ray covers for them.
  endpoints_.clear();
  rays_.clear();
  tails_.clear();
  // The end point's cell on the lattice refined kTailSub times: its voxel is cell >> kTailShift,
  // its tail and bulk sub-cells the low bits. Consecutive pixels often share a cell, which then
  // needs no further work.
  const double fine_scale = inv_res * kTailSub;
  const Aabb& gb = grid_box_;
  int prev_cell[3] = {0, 0, 0};
  std::uint32_t prev_kind = ~0u;
  const auto collect = [&](const Vec3& end, std::uint32_t kind, bool full) -> bool {
    // In double first, so the integer conversion below cannot overflow.
    if (!(end.x() >= gb.min.x() && end.x() <= gb.max.x() && end.y() >= gb.min.y() &&
          end.y() <= gb.max.y() && end.z() >= gb.min.z() && end.z() <= gb.max.z())) {
      return false;
    }
    const int cx = floorToInt(end.x() * fine_scale);
    const int cy = floorToInt(end.y() * fine_scale);
    const int cz = floorToInt(end.z() * fine_scale);
    const int lx = (cx >> kTailShift) - range_.min.x();
    const int ly = (cy >> kTailShift) - range_.min.y();
    const int lz = (cz >> kTailShift) - range_.min.z();
    if (static_cast<unsigned>(lx) >= static_cast<unsigned>(dx) ||
        static_cast<unsigned>(ly) >= static_cast<unsigned>(dy) ||
        static_cast<unsigned>(lz) >= static_cast<unsigned>(dz)) {
      return false;  // on the grid's upper faces
    }
    if (!full && !per_pixel && kind == prev_kind && cx == prev_cell[0] && cy == prev_cell[1] &&
        cz == prev_cell[2]) {
      return true;
    }
    prev_cell[0] = cx;
    prev_cell[1] = cy;
    prev_cell[2] = cz;
    prev_kind = kind;
    const std::int64_t k = lz * sz + ly * sy + lx;
    const std::uint32_t old = flagsOf(k);
    std::size_t slot;
    if (!(old & kEndpoint)) {
      slot = endpoints_.size();
      slot_[k] = static_cast<std::int32_t>(slot);
      endpoints_.push_back(k);
      if (masks_.size() < endpoints_.size() * kMaskWords) {
        masks_.resize(std::max(masks_.size() * 2, endpoints_.size() * kMaskWords));
      }
      std::fill_n(masks_.begin() + static_cast<std::ptrdiff_t>(slot * kMaskWords), kMaskWords, 0u);
    } else {
      slot = static_cast<std::size_t>(slot_[k]);
    }
    mark_[k] = stamp | old | kEndpoint | kind;
    if (per_pixel) {
      rays_.push_back({end, k});
      return true;
    }
    constexpr int kLow = kTailSub - 1;
    constexpr int kBulkShift = kTailShift - 1;  // tail sub-cell -> bulk sub-cell (0..1)
    const int tx = cx & kLow, ty = cy & kLow, tz = cz & kLow;  // tail sub-cell, 0..7 per axis
    std::uint64_t* mask = masks_.data() + slot * kMaskWords;
    const int tail_bit = (tz * kTailSub + ty) * kTailSub + tx;
    const std::uint64_t tail_mask = std::uint64_t{1} << (tail_bit & 63);
    std::uint64_t& tail_word = mask[1 + (tail_bit >> 6)];
    const std::uint64_t bulk_mask =
        std::uint64_t{1} << (((tz >> kBulkShift) * kBulkSub + (ty >> kBulkShift)) * kBulkSub +
                             (tx >> kBulkShift));
    if (full || !(mask[0] & bulk_mask)) {
      mask[0] |= bulk_mask;
      tail_word |= tail_mask;
      rays_.push_back({end, k});
    } else if (!(tail_word & tail_mask)) {
      tail_word |= tail_mask;
      tails_.push_back({end, k});
    }
    return true;
  };

  const int w = image.width;
  const int h = image.height;
  for (int v = 0; v < h; ++v) {
    const bool border_row = v == 0 || v == h - 1;
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const double depth = image.depth_m[i];
      if (!(depth > 0.0)) continue;  // NaN or non-positive: no information
      const Vec3 ray = rot * ray_dirs_cam_[i];
      const double ray_norm2 = ray.squaredNorm();
      Vec3 end;
      std::uint32_t kind;
      if (depth * depth * ray_norm2 <= range2) {
        // A return lies on a surface; nudge it kSurfaceBias_m along the ray, into the surface,
        // so a surface lying on a voxel face marks the voxel behind it (the solid side), not
        // the empty one in front. Without this, every top face and every +x/+y face on a face
        // of the lattice (common in built scenes) grows its obstacle by one empty voxel.
        end = origin + (depth + OccupancyMap::kSurfaceBias_m / std::sqrt(ray_norm2)) * ray;
        kind = kHit;
      } else {
        // No return within range: free up to the range limit, its voxel untouched (OctoMap).
        end = origin + (range_m / std::sqrt(ray_norm2)) * ray;
        kind = 0u;
      }
      const bool full = border_row || u == 0 || u == w - 1;
      if (collect(end, kind, full)) continue;
      // The end point is outside the grid: free up to and including the voxel where the ray
      // leaves the grid.
      double t0 = 0.0;
      double t1 = 1.0;
      if (!clipSegment(grid_box_, origin, end, t0, t1)) continue;
      // A point on the grid's upper faces belongs to the next voxel: pull it inside.
      const Vec3 exit_point =
          (origin + t1 * (end - origin)).cwiseMin(grid_box_.max - Vec3::Constant(1e-9 / inv_res));
      collect(exit_point, kPassFree, full);
    }
  }

  // Pass 2: free space. A voxel that is a hit this frame is skipped (occupied wins); any other
  // voxel is updated at most once, by whichever ray reaches it first.
  const auto freeVoxel = [&](std::int64_t k) {
    const std::uint32_t f = flagsOf(k);
    if (f & (kHit | kFreed)) return;
    mark_[k] = stamp | f | kFreed;
    applyMiss(k, update);
  };
  const bool origin_inside = grid_box_.contains(origin);
  for (const Ray& ray : rays_) {
    const std::int64_t target = ray.voxel;
    const auto visit = [&](std::int64_t k) {
      if (k != target) freeVoxel(k);
    };
    Vec3 from = origin;
    if (!origin_inside) {
      double t0 = 0.0;
      double t1 = 1.0;
      if (!clipSegment(grid_box_, origin, ray.end, t0, t1)) continue;
      from = origin + t0 * (ray.end - origin);
    }
    traverseSegmentInBlock(lattice_, range_, from, ray.end, visit);
  }
  // Tails: the last kTailVoxels voxels before the end voxel, walked back from the end point
  // towards the sensor (a DDA of kTailVoxels steps; it stops at the sensor's voxel and at the
  // grid's faces).
  const int ox = floorToInt(origin.x() * inv_res);
  const int oy = floorToInt(origin.y() * inv_res);
  const int oz = floorToInt(origin.z() * inv_res);
  const double res = lattice_.resolution();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const Ray& ray : tails_) {
    const Vec3 g = ray.end * inv_res;
    const int e[3] = {floorToInt(g.x()), floorToInt(g.y()), floorToInt(g.z())};
    const int o[3] = {ox, oy, oz};
    const int dims[3] = {dx, dy, dz};
    const std::int64_t stride[3] = {1, sy, sz};
    const Vec3 d = origin - ray.end;
    int l[3], left[3];
    std::int64_t lin[3];
    double t[3], dt[3];
    for (int a = 0; a < 3; ++a) {
      l[a] = e[a] - range_.min[a];
      left[a] = std::abs(o[a] - e[a]);
      if (left[a] == 0) {
        t[a] = kInf;
        dt[a] = kInf;
        lin[a] = 0;
      } else if (o[a] > e[a]) {
        t[a] = ((e[a] + 1) * res - ray.end[a]) / d[a];
        dt[a] = res / d[a];
        lin[a] = stride[a];
      } else {
        t[a] = (e[a] * res - ray.end[a]) / d[a];
        dt[a] = -res / d[a];
        lin[a] = -stride[a];
      }
    }
    std::int64_t k = ray.voxel;
    for (int n = 0; n < kTailVoxels; ++n) {
      const int a = t[0] <= t[1] ? (t[0] <= t[2] ? 0 : 2) : (t[1] <= t[2] ? 1 : 2);
      if (t[a] == kInf) break;  // reached the sensor's voxel
      l[a] += lin[a] > 0 ? 1 : -1;
      if (static_cast<unsigned>(l[a]) >= static_cast<unsigned>(dims[a])) break;  // left the grid
      k += lin[a];
      t[a] = --left[a] == 0 ? kInf : t[a] + dt[a];
      freeVoxel(k);
    }
  }
  for (const std::int64_t target : endpoints_) {
    if ((flagsOf(target) & kPassFree)) freeVoxel(target);
  }

  // Pass 3: the hits.
  for (const std::int64_t target : endpoints_) {
    if (flagsOf(target) & kHit) applyHit(target, update);
  }
}

}  // namespace dep
