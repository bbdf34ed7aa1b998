#include "dep/planning/gain_evaluator.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dep/core/config_error.h"
#include "dep/geometry/dda.h"
#include "dep/map/occupancy_map.h"

namespace dep {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kMaxReach = 64;

// The evaluation origin inside its voxel, in voxel units: the centre shifted by small offsets
// that are irrational multiples of the voxel (so for every ray from the origin to a voxel centre
// the lattice-plane crossings on different axes are far apart compared with rounding errors: a
// crossing of two planes at one point would need an integer relation between these offsets).
const Vec3 kOriginInVoxel(0.5 + (std::numbers::sqrt2 - 1.0) / 32.0,
                          0.5 + (std::numbers::sqrt3 - 1.0) / 32.0,
                          0.5 + (std::sqrt(5.0) - 2.0) / 16.0);

constexpr std::uint8_t kUnknownByte = static_cast<std::uint8_t>(VoxelState::kUnknown);
constexpr std::uint8_t kOccupiedByte = static_cast<std::uint8_t>(VoxelState::kOccupied);
constexpr std::uint8_t kOutsideByte =
    3;  // a template voxel outside the grid: neither counts nor blocks

enum : int { kNormal = 0, kFrontier = 1, kSurface = 2 };

}  // namespace

void GainParams::validate(const std::string& prefix) const {
  if (yaw_bins < 1 || yaw_bins > 360) {
    throw ConfigError(prefix + ".yaw_bins",
                      "expected an integer in [1, 360], got " + std::to_string(yaw_bins));
  }
  requireInRange(range_m, 1e-6, 20.0, prefix + ".range_m");
  requireNonNegative(weight_normal, prefix + ".weight_normal");
  requireNonNegative(weight_frontier, prefix + ".weight_frontier");
  requireNonNegative(weight_surface, prefix + ".weight_surface");
  if (fov_model != GainFovModel::kPinhole && fov_model != GainFovModel::kAngular) {
    throw ConfigError(prefix + ".fov_model", "expected pinhole or angular");
  }
}

GainEvaluator::GainEvaluator(const OccupancyMap& map, const CameraParams& camera,
                             const GainParams& params)
    : map_(map), params_(params) {
  params_.validate();
  camera.validate();
  if (params_.range_m > camera.range_m) {
    throw ConfigError("gain.range_m", "expected at most the sensor range (" +
                                          std::to_string(camera.range_m) + " m), got " +
                                          std::to_string(params_.range_m));
  }
  if (std::ceil(params_.range_m / map.resolution()) + 1 > kMaxReach) {
    throw ConfigError("gain.range_m", "the gain sphere is above " + std::to_string(kMaxReach) +
                                          " voxels of radius; use a smaller range or coarser map");
  }
  buildTemplate(camera);
}

void GainEvaluator::buildTemplate(const CameraParams& camera) {
  const double r = params_.range_m / map_.resolution();  // voxel units
  const int m = static_cast<int>(std::ceil(r)) + 1;
  const int w = 2 * m + 1;
  const int n_bins = params_.yaw_bins;
  const double tan_h = std::tan(0.5 * camera.hfov_deg * kDeg);
  const double tan_v = std::tan(0.5 * camera.vfov_deg * kDeg);
  const double half_h = 0.5 * camera.hfov_deg * kDeg;
  std::vector<double> cos_b(static_cast<std::size_t>(n_bins)), sin_b(cos_b.size());
  for (int b = 0; b < n_bins; ++b) {
    cos_b[static_cast<std::size_t>(b)] = std::cos(binYaw_rad(b));
    sin_b[static_cast<std::size_t>(b)] = std::sin(binYaw_rad(b));
  }

  auto key = [&](const VoxelIndex& v) {
    return (static_cast<std::size_t>(v.z() + m) * w + static_cast<std::size_t>(v.y() + m)) * w +
           static_cast<std::size_t>(v.x() + m);
  };
  std::vector<std::int32_t> slot_of(static_cast<std::size_t>(w) * w * w, -1);
  std::vector<VoxelIndex> slots;
  auto slotFor = [&](const VoxelIndex& v) {
    std::int32_t& s = slot_of[key(v)];
    if (s < 0) {
      s = static_cast<std::int32_t>(slots.size());
      slots.push_back(v);
    }
    return s;
  };

  const VoxelLattice unit(1.0);
  std::vector<VoxelIndex> ray;
  std::vector<char> in_bin(static_cast<std::size_t>(n_bins));
  path_begin_.assign(1, 0);
  run_begin_.assign(1, 0);
  for (int z = -m; z <= m; ++z) {
    for (int y = -m; y <= m; ++y) {
      for (int x = -m; x <= m; ++x) {
        const VoxelIndex off(x, y, z);
        const Vec3 c = off.cast<double>() + Vec3::Constant(0.5);
        const Vec3 d = c - kOriginInVoxel;
        if (d.squaredNorm() > r * r) continue;
        const double rho = std::hypot(d.x(), d.y());
        if (std::abs(d.z()) > tan_v * rho) continue;
        for (int b = 0; b < n_bins; ++b) {
          const auto bi = static_cast<std::size_t>(b);
          bool in = false;
          if (params_.fov_model == GainFovModel::kPinhole) {
            const double xc = d.x() * cos_b[bi] + d.y() * sin_b[bi];
            const double yc = -d.x() * sin_b[bi] + d.y() * cos_b[bi];
            in = xc > 0.0 && std::abs(yc) <= tan_h * xc && std::abs(d.z()) <= tan_v * xc;
          } else {
            in = std::abs(wrapAngle(std::atan2(d.y(), d.x()) - binYaw_rad(b))) <= half_h;
          }
          in_bin[bi] = in ? 1 : 0;
        }
        for (int b = 0; b < n_bins;) {
          if (!in_bin[static_cast<std::size_t>(b)]) {
            ++b;
            continue;
          }
          int e = b;
          while (e < n_bins && in_bin[static_cast<std::size_t>(e)]) ++e;
          run_first_.push_back(static_cast<std::uint16_t>(b));
          run_end_.push_back(static_cast<std::uint16_t>(e));
          b = e;
        }
        run_begin_.push_back(static_cast<std::int32_t>(run_first_.size()));

        cand_slot_.push_back(slotFor(off));
        ray.clear();
        traverseSegment(unit, kOriginInVoxel, c, [&ray](const VoxelIndex& v) { ray.push_back(v); });
        ray.pop_back();  // the target itself does not occlude
        for (const VoxelIndex& v : ray) path_slots_.push_back(slotFor(v));
        path_begin_.push_back(static_cast<std::int32_t>(path_slots_.size()));
      }
    }
  }

  // Renumber the slots in the map's memory order (z, y, x), so gathering reads forwards.
  std::vector<std::int32_t> order(slots.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::int32_t>(i);
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
    return key(slots[static_cast<std::size_t>(a)]) < key(slots[static_cast<std::size_t>(b)]);
  });
  std::vector<std::int32_t> renumber(slots.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    renumber[static_cast<std::size_t>(order[i])] = static_cast<std::int32_t>(i);
  }
  for (auto& s : cand_slot_) s = renumber[static_cast<std::size_t>(s)];
  for (auto& s : path_slots_) s = renumber[static_cast<std::size_t>(s)];
  const VoxelBlockRange& g = map_.range();
  const std::int64_t sy = g.dims.x();
  const std::int64_t sz = sy * g.dims.y();
  slot_offset_.resize(slots.size());
  slot_linear_.resize(slots.size());
  reach_ = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const VoxelIndex& v = slots[static_cast<std::size_t>(order[i])];
    slot_offset_[i] = v;
    slot_linear_[i] = v.z() * sz + v.y() * sy + v.x();
    reach_ = std::max(reach_, v.cwiseAbs().maxCoeff());
  }

  // Influence: the template voxels and the 6-neighbours of the candidates (they decide the class).
  // A point of the node's voxel and a point of voxel v are at most (|v| + 1) voxels apart per axis.
  double worst = 0.0;
  auto consider = [&worst](const VoxelIndex& v) {
    worst = std::max(worst, (v.cwiseAbs().cast<double>() + Vec3::Ones()).norm());
  };
  for (const VoxelIndex& v : slot_offset_) consider(v);
  for (const std::int32_t s : cand_slot_) {
    for (int a = 0; a < 3; ++a) {
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        VoxelIndex v = slot_offset_[static_cast<std::size_t>(s)];
        v[a] += sgn;
        consider(v);
      }
    }
  }
  influence_radius_m_ = worst * map_.resolution();
}

Vec3 GainEvaluator::evaluationOrigin(const Vec3& position_m) const {
  const VoxelIndex base = map_.lattice().indexOf(position_m);
  return (base.cast<double>() + kOriginInVoxel) * map_.resolution();
}

double GainEvaluator::binYaw_rad(int b) const {
  return kTwoPi * static_cast<double>(b) / static_cast<double>(params_.yaw_bins);
}

NodeGain GainEvaluator::evaluate(const Vec3& position_m) const {
  NodeGain g;
  evaluate(position_m, g);
  return g;
}

void GainEvaluator::evaluate(const Vec3& position_m, NodeGain& out) const {
  const auto n_bins = static_cast<std::size_t>(params_.yaw_bins);
  if (!position_m.allFinite()) {
    out = NodeGain{};
    out.yaw_gains.assign(n_bins, 0.0);
    return;
  }
  const VoxelBlockRange& g = map_.range();
  const std::uint8_t* data = map_.stateData();
  const VoxelIndex base = map_.lattice().indexOf(position_m);
  const std::size_t n_slots = slot_offset_.size();
  const std::int64_t sy = g.dims.x();
  const std::int64_t sz = sy * g.dims.y();

  // Gather the template's states. "Interior": the template and its 6-neighbour ring lie inside the
  // grid, so neither the gather nor the classification needs bounds checks.
  const VoxelIndex ring = VoxelIndex::Constant(reach_ + 1);
  const bool interior = ((base - ring).array() >= g.min.array()).all() &&
                        ((base + ring).array() < (g.min + g.dims).array()).all();
  std::vector<std::uint8_t> local(n_slots);
  bool any_occupied = false;
  std::int64_t base_linear = 0;
  if (interior) {
    base_linear = g.linear(base);
    const std::uint8_t* at = data + base_linear;
    std::uint8_t seen = 0;
    for (std::size_t s = 0; s < n_slots; ++s) {
      local[s] = at[slot_linear_[s]];
      seen |= local[s];
    }
    any_occupied = (seen & kOccupiedByte) != 0;
  } else {
    for (std::size_t s = 0; s < n_slots; ++s) {
      const VoxelIndex v = base + slot_offset_[s];
      local[s] = g.contains(v) ? data[g.linear(v)] : kOutsideByte;
      any_occupied = any_occupied || local[s] == kOccupiedByte;
    }
  }

  // Per class: 360-degree count and a difference array over the bins.
  std::int64_t count[3] = {0, 0, 0};
  std::vector<std::int32_t> diff(3 * (n_bins + 1), 0);
  const std::size_t n_cand = cand_slot_.size();
  for (std::size_t i = 0; i < n_cand; ++i) {
    const auto s = static_cast<std::size_t>(cand_slot_[i]);
    if (local[s] != kUnknownByte) continue;
    if (any_occupied) {
      const std::int32_t* p = path_slots_.data() + path_begin_[i];
      const std::int32_t* end = path_slots_.data() + path_begin_[i + 1];
      while (p != end && local[static_cast<std::size_t>(*p)] != kOccupiedByte) ++p;
      if (p != end) continue;
    }
    int cls;
    if (interior) {
      const std::int64_t k = base_linear + slot_linear_[s];
      const unsigned seen =
          data[k - 1] | data[k + 1] | data[k - sy] | data[k + sy] | data[k - sz] | data[k + sz];
      cls = seen == 3u ? kSurface : ((seen & 1u) != 0 ? kFrontier : kNormal);
    } else {
      const VoxelClass c = map_.classify(base + slot_offset_[s]);
      cls = c == VoxelClass::kUnknownSurface
                ? kSurface
                : (c == VoxelClass::kUnknownFrontier ? kFrontier : kNormal);
    }
    ++count[cls];
    std::int32_t* d = diff.data() + static_cast<std::size_t>(cls) * (n_bins + 1);
    for (std::int32_t r = run_begin_[i]; r < run_begin_[i + 1]; ++r) {
      ++d[run_first_[static_cast<std::size_t>(r)]];
      --d[run_end_[static_cast<std::size_t>(r)]];
    }
  }

  const double w[3] = {params_.weight_normal, params_.weight_frontier, params_.weight_surface};
  out.normal = count[kNormal];
  out.frontier = count[kFrontier];
  out.surface = count[kSurface];
  out.total = w[kNormal] * static_cast<double>(count[kNormal]) +
              w[kFrontier] * static_cast<double>(count[kFrontier]) +
              w[kSurface] * static_cast<double>(count[kSurface]);
  out.yaw_gains.assign(n_bins, 0.0);
  std::int64_t run[3] = {0, 0, 0};
  for (std::size_t b = 0; b < n_bins; ++b) {
    for (int c = 0; c < 3; ++c) run[c] += diff[static_cast<std::size_t>(c) * (n_bins + 1) + b];
    out.yaw_gains[b] = w[kNormal] * static_cast<double>(run[kNormal]) +
                       w[kFrontier] * static_cast<double>(run[kFrontier]) +
                       w[kSurface] * static_cast<double>(run[kSurface]);
  }
}

void GainEvaluator::evaluateNode(Roadmap& roadmap, NodeId id, double time_s) const {
  NodeGain g;
  evaluate(roadmap.node(id).position_m, g);
  roadmap.setGain(id, std::move(g.yaw_gains), g.total, time_s);
}

std::vector<NodeId> GainEvaluator::nodesAffectedBy(const Roadmap& roadmap,
                                                   const Aabb& changed_box) const {
  std::vector<NodeId> out;
  if (changed_box.empty() || roadmap.nodeCount() == 0) return out;
  // A ball around the box centre that contains the box's influence region, then the exact
  // box-distance test.
  const double reach = influence_radius_m_ + 0.5 * changed_box.size().norm();
  const std::vector<Neighbor> near = roadmap.index().radius(changed_box.center(), reach);
  for (const Neighbor& n : near) {
    if (changed_box.distance(roadmap.node(n.id).position_m) <= influence_radius_m_) {
      out.push_back(n.id);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t GainEvaluator::markNodesAffectedBy(Roadmap& roadmap, const MapUpdate& update) const {
  if (update.changed.count() == 0) return 0;
  const std::vector<NodeId> ids = nodesAffectedBy(roadmap, update.changed_box);
  for (const NodeId id : ids) roadmap.markNeedsUpdate(id);
  return ids.size();
}

double interpolateYawGain(const std::vector<double>& yaw_gains, double yaw_rad) {
  if (yaw_gains.empty() || !std::isfinite(yaw_rad)) return 0.0;
  const auto n = static_cast<std::int64_t>(yaw_gains.size());
  double x = std::fmod(yaw_rad, kTwoPi) / kTwoPi * static_cast<double>(n);
  if (x < 0.0) x += static_cast<double>(n);
  const double fl = std::floor(x);
  const double f = x - fl;
  // x may round up to exactly n just below 2*pi: the modulo keeps both bins valid.
  const std::int64_t i = static_cast<std::int64_t>(fl) % n;
  const std::int64_t j = (i + 1) % n;
  return (1.0 - f) * yaw_gains[static_cast<std::size_t>(i)] +
         f * yaw_gains[static_cast<std::size_t>(j)];
}

double gainAtYaw(const RoadmapNode& node, double yaw_rad) {
  return interpolateYawGain(node.yaw_gains, yaw_rad);
}

YawGain bestYawBin(const std::vector<double>& yaw_gains) {
  YawGain best;
  if (yaw_gains.empty()) return best;
  for (std::size_t b = 1; b < yaw_gains.size(); ++b) {
    if (yaw_gains[b] > yaw_gains[static_cast<std::size_t>(best.bin)])
      best.bin = static_cast<int>(b);
  }
  best.gain = yaw_gains[static_cast<std::size_t>(best.bin)];
  best.yaw_rad = kTwoPi * best.bin / static_cast<double>(yaw_gains.size());
  return best;
}

}  // namespace dep
