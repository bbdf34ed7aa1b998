#include "dep/planning/collision_checker.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "dep/core/config_error.h"
#include "dep/map/esdf.h"
#include "dep/map/occupancy_map.h"

namespace dep {

void CollisionParams::validate(const std::string& prefix) const {
  requireInRange(safety_margin_m, 0.0, 10.0, prefix + ".safety_margin_m");
  requireInRange(vertical_extra_m, 0.0, 10.0, prefix + ".vertical_extra_m");
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Crossings closer than this (in units of the segment parameter) count as simultaneous.
constexpr double kTieTolerance = 1e-9;

// Calls slab(lo, hi) for the box's footprint at the start and then, in sweep order, for each slab
// of voxels a leading face of the box enters while its centre moves from A to B (all in voxel
// units, H = half extents). Each voxel the sweep touches is in exactly one slab. Returns false as
// soon as slab() does.
template <class Slab>
bool sweepBox(const Vec3& A, const Vec3& B, const Vec3& H, Slab&& slab) {
  int lo[3], hi[3];
  double lead[3], trail[3], inv_d[3];
  int dir[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<int>(std::floor(A[a] - H[a]));
    hi[a] = static_cast<int>(std::ceil(A[a] + H[a])) - 1;
    const double d = B[a] - A[a];
    dir[a] = d > 0.0 ? 1 : (d < 0.0 ? -1 : 0);
    inv_d[a] = dir[a] != 0 ? 1.0 / d : 0.0;
    // The face moving ahead and the face behind, at t = 0.
    lead[a] = dir[a] >= 0 ? A[a] + H[a] : A[a] - H[a];
    trail[a] = dir[a] >= 0 ? A[a] - H[a] : A[a] + H[a];
  }
  if (!slab(lo, hi)) return false;
  // Parameter at which a face reaches lattice plane `plane` on axis a.
  auto at = [&](int a, double face, int plane) { return (plane - face) * inv_d[a]; };
  auto nextEnter = [&](int a) {
    if (dir[a] == 0) return kInf;
    return dir[a] > 0 ? at(a, lead[a], hi[a] + 1) : at(a, lead[a], lo[a]);
  };
  auto nextLeave = [&](int a) {
    if (dir[a] == 0) return kInf;
    return dir[a] > 0 ? at(a, trail[a], lo[a] + 1) : at(a, trail[a], hi[a]);
  };
  double t_enter[3], t_leave[3];
  for (int a = 0; a < 3; ++a) {
    t_enter[a] = nextEnter(a);
    t_leave[a] = nextLeave(a);
  }
  for (;;) {
    int ea = 0, la = 0;
    for (int a = 1; a < 3; ++a) {
      if (t_enter[a] < t_enter[ea]) ea = a;
      if (t_leave[a] < t_leave[la]) la = a;
    }
    if (!(t_enter[ea] < 1.0)) return true;  // nothing else enters before the end
    if (t_leave[la] <= t_enter[ea] + kTieTolerance) {
      // Shrink first so a simultaneous entry on another axis does not pull in a voxel that the
      // box only touches at one instant.
      if (dir[la] > 0) {
        ++lo[la];
      } else {
        --hi[la];
      }
      t_leave[la] = nextLeave(la);
      continue;
    }
    int slo[3] = {lo[0], lo[1], lo[2]};
    int shi[3] = {hi[0], hi[1], hi[2]};
    if (dir[ea] > 0) {
      slo[ea] = shi[ea] = ++hi[ea];
    } else {
      slo[ea] = shi[ea] = --lo[ea];
    }
    if (!slab(slo, shi)) return false;
    t_enter[ea] = nextEnter(ea);
  }
}

}  // namespace

CollisionChecker::CollisionChecker(const OccupancyMap& map, const RobotParams& robot,
                                   const CollisionParams& params, const Esdf* esdf)
    : map_(map), esdf_(esdf), params_(params) {
  robot.validate();
  params_.validate();
  half_m_ = 0.5 * robot.size_m + Vec3::Constant(params_.safety_margin_m);
  clear_half_m_ = half_m_;
  clear_half_m_.z() += params_.vertical_extra_m;
  bounds_ = map.bounds();
  inv_res_ = 1.0 / map.resolution();
  half_vox_ = half_m_ * inv_res_;
  clear_half_vox_ = clear_half_m_ * inv_res_;
}

namespace {

// True if every voxel state of the box [lo, hi], which must lie inside the grid, passes `ok`.
template <class Ok>
inline bool allVoxels(const OccupancyMap& map, const int lo[3], const int hi[3], Ok&& ok) {
  const VoxelBlockRange& r = map.range();
  const std::uint8_t* data = map.stateData();
  const std::int64_t sy = r.dims.x();
  const std::int64_t sz = sy * r.dims.y();
  const int nx = hi[0] - lo[0] + 1;
  std::int64_t plane = r.linear(VoxelIndex(lo[0], lo[1], lo[2]));
  for (int z = lo[2]; z <= hi[2]; ++z, plane += sz) {
    const std::uint8_t* row = data + plane;
    for (int y = lo[1]; y <= hi[1]; ++y, row += sy) {
      for (int x = 0; x < nx; ++x) {
        if (!ok(row[x])) return false;
      }
    }
  }
  return true;
}

// True if every voxel of the box [lo, hi] is inside the grid and known free.
inline bool boxFree(const OccupancyMap& map, const int lo[3], const int hi[3]) {
  const VoxelBlockRange& r = map.range();
  for (int a = 0; a < 3; ++a) {
    if (lo[a] < r.min[a] || hi[a] >= r.min[a] + r.dims[a]) return false;
  }
  constexpr auto kFree = static_cast<std::uint8_t>(VoxelState::kFree);
  return allVoxels(map, lo, hi, [](std::uint8_t state) { return state == kFree; });
}

// True if no voxel of the box [lo, hi] that lies inside the grid is occupied.
inline bool noneOccupied(const OccupancyMap& map, const int lo_in[3], const int hi_in[3]) {
  const VoxelBlockRange& r = map.range();
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(lo_in[a], r.min[a]);
    hi[a] = std::min(hi_in[a], r.min[a] + r.dims[a] - 1);
    if (lo[a] > hi[a]) return true;
  }
  constexpr auto kOccupied = static_cast<std::uint8_t>(VoxelState::kOccupied);
  return allVoxels(map, lo, hi, [](std::uint8_t state) { return state != kOccupied; });
}

// True if the box of half extents H (voxel units) centred on A + t (B - A) overlaps voxel v with
// positive volume for some t in [0, 1].
inline bool sweepTouches(const Vec3& A, const Vec3& B, const Vec3& H, const int v[3]) {
  double t_lo = 0.0, t_hi = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double lo = v[a] - H[a], hi = v[a] + 1 + H[a];  // centre positions that overlap
    const double d = B[a] - A[a];
    if (d == 0.0) {
      if (!(lo < A[a] && A[a] < hi)) return false;
      continue;
    }
    double e0 = (lo - A[a]) / d, e1 = (hi - A[a]) / d;
    if (d < 0.0) std::swap(e0, e1);
    t_lo = std::max(t_lo, e0);
    t_hi = std::min(t_hi, e1);
  }
  return t_lo < t_hi;
}

}  // namespace

bool CollisionChecker::isFree(const Vec3& p) const {
  if (!bounds_.contains(p)) return false;
  const Vec3 c = p * inv_res_;
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<int>(std::floor(c[a] - half_vox_[a]));
    hi[a] = static_cast<int>(std::ceil(c[a] + half_vox_[a])) - 1;
  }
  if (!boxFree(map_, lo, hi)) return false;
  if (params_.vertical_extra_m <= 0.0) return true;
  // The layers above and below the box that the vertical extra reaches must not be occupied.
  const int below = static_cast<int>(std::floor(c.z() - clear_half_vox_.z()));
  const int above = static_cast<int>(std::ceil(c.z() + clear_half_vox_.z())) - 1;
  const int lo_below[3] = {lo[0], lo[1], below}, hi_below[3] = {hi[0], hi[1], lo[2] - 1};
  const int lo_above[3] = {lo[0], lo[1], hi[2] + 1}, hi_above[3] = {hi[0], hi[1], above};
  return noneOccupied(map_, lo_below, hi_below) && noneOccupied(map_, lo_above, hi_above);
}

bool CollisionChecker::segmentFree(const Vec3& a, const Vec3& b) const {
  // The bounds are convex, so both ends inside keeps the whole segment inside.
  if (!bounds_.contains(a) || !bounds_.contains(b)) return false;
  const Vec3 A = a * inv_res_, B = b * inv_res_;
  if (params_.vertical_extra_m <= 0.0) {
    return sweepBox(A, B, half_vox_,
                    [this](const int lo[3], const int hi[3]) { return boxFree(map_, lo, hi); });
  }
  // One sweep of the box grown on z: a voxel the bare sweep also touches must be known free, one
  // only the vertical extra reaches must not be occupied (unknown is fine there).
  constexpr auto kFree = static_cast<std::uint8_t>(VoxelState::kFree);
  constexpr auto kOccupied = static_cast<std::uint8_t>(VoxelState::kOccupied);
  const VoxelBlockRange& r = map_.range();
  const std::uint8_t* data = map_.stateData();
  return sweepBox(A, B, clear_half_vox_, [&](const int lo[3], const int hi[3]) {
    int v[3];
    for (v[2] = lo[2]; v[2] <= hi[2]; ++v[2]) {
      for (v[1] = lo[1]; v[1] <= hi[1]; ++v[1]) {
        for (v[0] = lo[0]; v[0] <= hi[0]; ++v[0]) {
          const VoxelIndex i(v[0], v[1], v[2]);
          const std::uint8_t state = r.contains(i) ? data[r.linear(i)] : 0xFF;
          if (state == kFree) continue;
          if (state == kOccupied || sweepTouches(A, B, half_vox_, v)) return false;
        }
      }
    }
    return true;
  });
}

bool CollisionChecker::pathFree(const std::vector<Vec3>& points) const {
  if (points.empty()) return false;
  if (points.size() == 1) return isFree(points.front());
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (!segmentFree(points[i - 1], points[i])) return false;
  }
  return true;
}

void CollisionChecker::sweptVoxels(const Vec3& a, const Vec3& b,
                                   std::vector<VoxelIndex>& out) const {
  out.clear();
  if (!a.allFinite() || !b.allFinite()) return;
  sweepBox(a * inv_res_, b * inv_res_, half_vox_, [&out](const int lo[3], const int hi[3]) {
    for (int z = lo[2]; z <= hi[2]; ++z) {
      for (int y = lo[1]; y <= hi[1]; ++y) {
        for (int x = lo[0]; x <= hi[0]; ++x) out.emplace_back(x, y, z);
      }
    }
    return true;
  });
}

void CollisionChecker::footprintVoxels(const Vec3& p, std::vector<VoxelIndex>& out) const {
  sweptVoxels(p, p, out);
}

double CollisionChecker::clearance_m(const Vec3& p) const {
  return esdf_ != nullptr ? esdf_->distance(p) : kInf;
}

double CollisionChecker::segmentClearance_m(const Vec3& a, const Vec3& b) const {
  if (esdf_ == nullptr) return kInf;
  const double step = 0.5 * map_.resolution();
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  double best = kInf;
  for (int i = 0; i <= n; ++i) {
    const Vec3 p = a + (b - a) * (static_cast<double>(i) / n);
    best = std::min(best, esdf_->distance(p));
  }
  return best;
}

}  // namespace dep
