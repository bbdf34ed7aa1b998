#include "dep/map/esdf.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dep/core/config_error.h"

namespace dep {
namespace {

constexpr std::uint8_t kOccupiedByte = static_cast<std::uint8_t>(VoxelState::kOccupied);
constexpr std::uint8_t kFreeByte = static_cast<std::uint8_t>(VoxelState::kFree);

// Lower envelope of the parabolas (i - q)^2 + f[q] over the sites q in [0, n) with f[q] < cap
// (Felzenszwalb & Huttenlocher 2012); writes min(cap, envelope(i)) to out[i - lo] for i in
// [lo, hi). All values are integers, so the result is exact. v and z need n and n + 1 entries.
void envelope1d(const std::int32_t* f, int n, int lo, int hi, std::int32_t cap, std::int32_t* out,
                int* v, double* z) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const std::int32_t fq = f[q];
    if (fq >= cap) continue;
    const double hq = static_cast<double>(fq) + static_cast<double>(q) * q;
    double s = -std::numeric_limits<double>::infinity();
    while (k >= 0) {
      const int p = v[k];
      s = (hq - (static_cast<double>(f[p]) + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -std::numeric_limits<double>::infinity() : s;
  }
  if (k < 0) {
    std::fill(out, out + (hi - lo), cap);
    return;
  }
  z[k + 1] = std::numeric_limits<double>::infinity();
  int j = 0;
  for (int i = lo; i < hi; ++i) {
    while (z[j + 1] < i) ++j;
    const std::int64_t d = static_cast<std::int64_t>(i - v[j]) * (i - v[j]) + f[v[j]];
    out[i - lo] = d < cap ? static_cast<std::int32_t>(d) : cap;
  }
}

VoxelBlockRange intersectRanges(const VoxelBlockRange& a, const VoxelBlockRange& b) {
  const VoxelIndex lo = a.min.cwiseMax(b.min);
  const VoxelIndex hi = (a.min + a.dims).cwiseMin(b.min + b.dims);
  if ((hi.array() <= lo.array()).any()) return {};
  return {lo, hi - lo};
}

VoxelBlockRange inflateRange(const VoxelBlockRange& r, int margin) {
  return {r.min - VoxelIndex::Constant(margin), r.dims + VoxelIndex::Constant(2 * margin)};
}

}  // namespace

void EsdfParams::validate(const std::string& prefix) const {
  requireInRange(max_distance_m, 0.0, 100.0, prefix + ".max_distance_m");
  if (!(max_distance_m > 0.0)) {
    throw ConfigError(prefix + ".max_distance_m", "expected a number > 0, got 0");
  }
}

Esdf::Esdf(const OccupancyMap& map, const EsdfParams& params)
    : params_(params), lattice_(map.lattice()), range_(map.range()) {
  params_.validate("esdf");
  const double res = lattice_.resolution();
  const double cap_vox = params_.max_distance_m / res;
  if (cap_vox > 500.0) {
    throw ConfigError("esdf.max_distance_m", "expected at most 500 voxels (" +
                                                 std::to_string(500.0 * res) +
                                                 " m at this map's "
                                                 "resolution)");
  }
  // The smallest n with sqrt(n) * res >= max_distance_m, adjusted for rounding either way.
  auto n = static_cast<std::int64_t>(std::ceil(cap_vox * cap_vox));
  while (n > 0 && std::sqrt(static_cast<double>(n - 1)) * res >= params_.max_distance_m) --n;
  while (std::sqrt(static_cast<double>(n)) * res < params_.max_distance_m) ++n;
  cap_sq_ = static_cast<std::int32_t>(n);
  // The largest per-axis offset of a voxel closer than the cap: floor(sqrt(cap_sq_ - 1)).
  margin_vox_ = static_cast<int>(std::sqrt(static_cast<double>(cap_sq_ - 1)));
  while (static_cast<std::int64_t>(margin_vox_ + 1) * (margin_vox_ + 1) <= cap_sq_ - 1) {
    ++margin_vox_;
  }
  while (static_cast<std::int64_t>(margin_vox_) * margin_vox_ > cap_sq_ - 1) --margin_vox_;
  margin_vox_ = std::max(margin_vox_, 1);
  sqrt_lut_.resize(static_cast<std::size_t>(cap_sq_) + 1);
  for (std::int32_t i = 0; i <= cap_sq_; ++i) {
    sqrt_lut_[i] = std::min(std::sqrt(static_cast<double>(i)) * res, params_.max_distance_m);
  }
  sq_.assign(static_cast<std::size_t>(range_.count()), cap_sq_);
  recompute(map);
}

void Esdf::checkGrid(const OccupancyMap& map) const {
  if (map.range().min != range_.min || map.range().dims != range_.dims ||
      map.lattice().resolution() != lattice_.resolution()) {
    throw std::invalid_argument(
        "Esdf: the map's grid differs from the one the field was built for");
  }
}

void Esdf::recompute(const OccupancyMap& map) {
  checkGrid(map);
  computeRegion(map, range_);
}

VoxelBlockRange Esdf::update(const OccupancyMap& map, const MapUpdate& update) {
  checkGrid(map);
  VoxelBlockRange changed;
  if (params_.unknown_as_occupied) {
    changed = update.changed;
  } else if (!update.occupancy_flips.empty()) {
    VoxelIndex lo = update.occupancy_flips.front();
    VoxelIndex hi = lo;
    for (const VoxelIndex& i : update.occupancy_flips) {
      lo = lo.cwiseMin(i);
      hi = hi.cwiseMax(i);
    }
    changed = {lo, hi - lo + VoxelIndex::Ones()};
  }
  if (changed.count() == 0) return {};
  const VoxelBlockRange out = intersectRanges(inflateRange(changed, margin_vox_), range_);
  if (out.count() == 0) return {};
  computeRegion(map, out);
  return out;
}

void Esdf::computeRegion(const OccupancyMap& map, const VoxelBlockRange& out) {
  // Obstacles farther than margin_vox_ on any axis cannot be nearer than the cap, so reading the
  // map over `out` inflated by the margin gives exact capped values inside `out`.
  const VoxelBlockRange win = intersectRanges(inflateRange(out, margin_vox_), range_);
  const std::uint8_t* states = map.stateData();
  const bool unknown_obstacle = params_.unknown_as_occupied;
  const int wx = win.dims.x(), wy = win.dims.y(), wz = win.dims.z();
  const int ux = out.dims.x(), uy = out.dims.y(), uz = out.dims.z();
  const VoxelIndex o = out.min - win.min;  // offset of `out` inside `win`
  const auto nwin = static_cast<std::size_t>(win.count());

  obstacle_.resize(nwin);
  std::int64_t obstacles = 0;
  std::int64_t obstacles_in_out = 0;
  for (int z = 0; z < wz; ++z) {
    for (int y = 0; y < wy; ++y) {
      const std::int64_t src = range_.linear(win.min + VoxelIndex(0, y, z));
      std::uint8_t* dst = obstacle_.data() + (static_cast<std::size_t>(z) * wy + y) * wx;
      const bool row_in_out = y >= o.y() && y < o.y() + uy && z >= o.z() && z < o.z() + uz;
      for (int x = 0; x < wx; ++x) {
        const std::uint8_t s = states[src + x];
        const bool obs = unknown_obstacle ? s != kFreeByte : s == kOccupiedByte;
        dst[x] = obs ? 1 : 0;
        obstacles += obs;
        if (row_in_out && x >= o.x() && x < o.x() + ux) obstacles_in_out += obs;
      }
    }
  }

  const int max_len = std::max({wx, wy, wz});
  line_f_.resize(max_len);
  line_out_.resize(max_len);
  env_v_.resize(max_len);
  env_z_.resize(max_len + 1);
  pass1_.resize(static_cast<std::size_t>(ux) * wy * wz);
  pass2_.resize(static_cast<std::size_t>(ux) * uy * wz);
  out_pos_.resize(static_cast<std::size_t>(out.count()));
  const std::int32_t cap = cap_sq_;
  const int margin = margin_vox_;

  // One signed pass: `sites_are_obstacles` gives the distance of every voxel to the nearest
  // obstacle (the positive side), otherwise to the nearest non-obstacle (the negative side).
  const auto transform = [&](bool sites_are_obstacles, std::int32_t* result) {
    const std::uint8_t site_value = sites_are_obstacles ? 1 : 0;
    // Pass 1, along x: distance to the nearest site in the row (two sweeps), kept for out's x.
    for (int z = 0; z < wz; ++z) {
      for (int y = 0; y < wy; ++y) {
        const std::uint8_t* row = obstacle_.data() + (static_cast<std::size_t>(z) * wy + y) * wx;
        std::int32_t* f = line_f_.data();
        int dist = margin + 1;
        for (int x = 0; x < wx; ++x) {
          dist = row[x] == site_value ? 0 : std::min(dist + 1, margin + 1);
          f[x] = dist;
        }
        dist = margin + 1;
        std::int32_t* dst = pass1_.data() + (static_cast<std::size_t>(z) * wy + y) * ux;
        for (int x = wx - 1; x >= 0; --x) {
          dist = row[x] == site_value ? 0 : std::min(dist + 1, margin + 1);
          const int d = std::min(dist, f[x]);
          if (x >= o.x() && x < o.x() + ux) dst[x - o.x()] = d <= margin ? d * d : cap;
        }
      }
    }
    // Pass 2, along y, for out's x; kept for out's y.
    for (int z = 0; z < wz; ++z) {
      for (int x = 0; x < ux; ++x) {
        const std::int32_t* src = pass1_.data() + static_cast<std::size_t>(z) * wy * ux + x;
        for (int y = 0; y < wy; ++y) line_f_[y] = src[static_cast<std::size_t>(y) * ux];
        envelope1d(line_f_.data(), wy, o.y(), o.y() + uy, cap, line_out_.data(), env_v_.data(),
                   env_z_.data());
        std::int32_t* dst = pass2_.data() + static_cast<std::size_t>(z) * uy * ux + x;
        for (int y = 0; y < uy; ++y) dst[static_cast<std::size_t>(y) * ux] = line_out_[y];
      }
    }
    // Pass 3, along z, for out's x and y; kept for out's z.
    for (int y = 0; y < uy; ++y) {
      for (int x = 0; x < ux; ++x) {
        const std::int32_t* src = pass2_.data() + static_cast<std::size_t>(y) * ux + x;
        const std::size_t stride = static_cast<std::size_t>(ux) * uy;
        for (int z = 0; z < wz; ++z) line_f_[z] = src[z * stride];
        envelope1d(line_f_.data(), wz, o.z(), o.z() + uz, cap, line_out_.data(), env_v_.data(),
                   env_z_.data());
        std::int32_t* dst = result + static_cast<std::size_t>(y) * ux + x;
        for (int z = 0; z < uz; ++z) dst[z * stride] = line_out_[z];
      }
    }
  };

  if (obstacles > 0) {
    transform(true, out_pos_.data());
  } else {
    std::fill(out_pos_.begin(), out_pos_.end(), cap);
  }
  // The negative side is only read at obstacle voxels. Most of them (surfaces) have a
  // non-obstacle face neighbour, i.e. are exactly one voxel deep; only if some do not is the full
  // transform needed.
  bool all_shallow = true;
  if (obstacles_in_out > 0) {
    const std::int64_t sy = wx;
    const std::int64_t sz = static_cast<std::int64_t>(wx) * wy;
    for (int z = o.z(); z < o.z() + uz && all_shallow; ++z) {
      for (int y = o.y(); y < o.y() + uy && all_shallow; ++y) {
        const std::int64_t row = z * sz + y * sy;
        for (int x = o.x(); x < o.x() + ux; ++x) {
          const std::int64_t k = row + x;
          if (!obstacle_[k]) continue;
          // Neighbours outside the window are outside the grid (the window holds out's
          // neighbours otherwise), where there is no non-obstacle voxel.
          const bool shallow = (x > 0 && !obstacle_[k - 1]) || (x + 1 < wx && !obstacle_[k + 1]) ||
                               (y > 0 && !obstacle_[k - sy]) ||
                               (y + 1 < wy && !obstacle_[k + sy]) ||
                               (z > 0 && !obstacle_[k - sz]) || (z + 1 < wz && !obstacle_[k + sz]);
          if (!shallow) {
            all_shallow = false;
            break;
          }
        }
      }
    }
    out_neg_.resize(out_pos_.size());
    if (all_shallow) {
      std::fill(out_neg_.begin(), out_neg_.end(), std::min<std::int32_t>(1, cap));
    } else {
      transform(false, out_neg_.data());
    }
  }
  for (int z = 0; z < uz; ++z) {
    for (int y = 0; y < uy; ++y) {
      const std::int64_t dst = range_.linear(out.min + VoxelIndex(0, y, z));
      const std::uint8_t* obs =
          obstacle_.data() + (static_cast<std::size_t>(z + o.z()) * wy + (y + o.y())) * wx + o.x();
      const std::size_t src = (static_cast<std::size_t>(z) * uy + y) * ux;
      for (int x = 0; x < ux; ++x) {
        sq_[dst + x] = obs[x] ? -out_neg_[src + x] : out_pos_[src + x];
      }
    }
  }
}

VoxelIndex Esdf::clampIndex(const VoxelIndex& index) const {
  return index.cwiseMax(range_.min).cwiseMin(range_.min + range_.dims - VoxelIndex::Ones());
}

double Esdf::valueAt(const VoxelIndex& clamped) const {
  const std::int32_t s = sq_[range_.linear(clamped)];
  return s >= 0 ? sqrt_lut_[s] : -sqrt_lut_[-s];
}

std::int32_t Esdf::squaredVoxels(const VoxelIndex& index) const {
  return sq_[range_.linear(clampIndex(index))];
}

double Esdf::distance(const VoxelIndex& index) const { return valueAt(clampIndex(index)); }

double Esdf::distanceAndGradient(const Vec3& point_m, Vec3& gradient) const {
  const double inv_res = 1.0 / lattice_.resolution();
  const Vec3 g = point_m * inv_res - Vec3::Constant(0.5);
  const Vec3 base = g.array().floor();
  const Vec3 t = g - base;
  const VoxelIndex b = base.cast<int>();
  double c[2][2][2];
  for (int dz = 0; dz < 2; ++dz) {
    for (int dy = 0; dy < 2; ++dy) {
      for (int dx = 0; dx < 2; ++dx) {
        c[dx][dy][dz] = valueAt(clampIndex(b + VoxelIndex(dx, dy, dz)));
      }
    }
  }
  const double tx = t.x(), ty = t.y(), tz = t.z();
  // Interpolate along x, then y, then z, keeping the partial derivatives.
  double cx[2][2], dcx[2][2];
  for (int dz = 0; dz < 2; ++dz) {
    for (int dy = 0; dy < 2; ++dy) {
      cx[dy][dz] = c[0][dy][dz] + tx * (c[1][dy][dz] - c[0][dy][dz]);
      dcx[dy][dz] = c[1][dy][dz] - c[0][dy][dz];
    }
  }
  double cxy[2], dcxy_x[2], dcxy_y[2];
  for (int dz = 0; dz < 2; ++dz) {
    cxy[dz] = cx[0][dz] + ty * (cx[1][dz] - cx[0][dz]);
    dcxy_x[dz] = dcx[0][dz] + ty * (dcx[1][dz] - dcx[0][dz]);
    dcxy_y[dz] = cx[1][dz] - cx[0][dz];
  }
  const double value = cxy[0] + tz * (cxy[1] - cxy[0]);
  gradient = Vec3(dcxy_x[0] + tz * (dcxy_x[1] - dcxy_x[0]),
                  dcxy_y[0] + tz * (dcxy_y[1] - dcxy_y[0]), cxy[1] - cxy[0]) *
             inv_res;
  return value;
}

double Esdf::distance(const Vec3& point_m) const {
  Vec3 unused;
  return distanceAndGradient(point_m, unused);
}

Vec3 Esdf::gradient(const Vec3& point_m) const {
  Vec3 grad;
  distanceAndGradient(point_m, grad);
  return grad;
}

}  // namespace dep
