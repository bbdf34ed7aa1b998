#include "dep/planners/oracle/oracle_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <stdexcept>

#include "../param_fields.h"
#include "dep/core/clock.h"
#include "dep/core/config_error.h"
#include "dep/geometry/camera_model.h"
#include "dep/geometry/dda.h"
#include "dep/planners/motion_checks.h"
#include "dep/planning/free_space_search.h"
#include "dep/sim/ground_truth.h"

namespace dep {
namespace {

void visit(OracleParams& p, const detail::ParamFields& f) {
  f.real("coverage_target", p.coverage_target);
  f.real("finish_coverage", p.finish_coverage);
  f.real("viewpoint_spacing_m", p.viewpoint_spacing_m);
  f.real("viewpoint_height_spacing_m", p.viewpoint_height_spacing_m);
  f.integer("yaw_bins", p.yaw_bins);
  f.integer("pixel_stride", p.pixel_stride);
  f.integer("min_new_voxels", p.min_new_voxels);
  f.integer("max_improvement_passes", p.max_improvement_passes);
  f.flag("replan_every_leg", p.replan_every_leg);
  f.real("motion.corner_tolerance_m", p.motion.corner_tolerance_m);
}

constexpr float kInf = std::numeric_limits<float>::infinity();

}  // namespace

void OracleParams::validate(const std::string& prefix) const {
  const std::string f = prefix + ".";
  requireInRange(coverage_target, 0.0, 1.0, f + "coverage_target");
  requireInRange(finish_coverage, 0.0, 1.0, f + "finish_coverage");
  requireInRange(viewpoint_spacing_m, 1e-3, 100.0, f + "viewpoint_spacing_m");
  requireInRange(viewpoint_height_spacing_m, 1e-3, 100.0, f + "viewpoint_height_spacing_m");
  detail::requireIntInRange(yaw_bins, 1, 360, f + "yaw_bins");
  detail::requireIntInRange(pixel_stride, 1, 1000, f + "pixel_stride");
  detail::requireIntInRange(min_new_voxels, 1, 1000000, f + "min_new_voxels");
  detail::requireIntInRange(max_improvement_passes, 0, 100000, f + "max_improvement_passes");
  motion.validate(f + "motion");
}

OracleParams OracleParams::fromParams(const ParamSet& params) {
  return detail::readParams<OracleParams>(params, "oracle", visit);
}

ParamSet OracleParams::toParams() const { return detail::writeParams(*this, visit); }

SetCoverIndex::SetCoverIndex(std::vector<std::vector<std::uint32_t>> sets, std::size_t universe)
    : universe_(universe), covered_(universe, 0), removed_(sets.size(), 0) {
  if (sets.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("SetCoverIndex: more than 2^32 sets");
  }
  set_begin_.reserve(sets.size() + 1);
  set_begin_.push_back(0);
  gain_.reserve(sets.size());
  element_begin_.assign(universe + 1, 0);
  std::size_t total = 0;
  for (const std::vector<std::uint32_t>& s : sets) total += s.size();
  elems_.reserve(total);
  for (std::vector<std::uint32_t>& s : sets) {
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
    s.erase(std::lower_bound(s.begin(), s.end(),
                             static_cast<std::uint32_t>(std::min<std::size_t>(
                                 universe, std::numeric_limits<std::uint32_t>::max()))),
            s.end());
    for (const std::uint32_t e : s) ++element_begin_[e + 1];
    elems_.insert(elems_.end(), s.begin(), s.end());
    set_begin_.push_back(elems_.size());
    gain_.push_back(static_cast<std::int32_t>(s.size()));
    std::vector<std::uint32_t>().swap(s);  // keep the peak memory near one copy
  }
  for (std::size_t e = 0; e < universe; ++e) element_begin_[e + 1] += element_begin_[e];
  element_sets_.resize(elems_.size());
  std::vector<std::size_t> next(element_begin_.begin(), element_begin_.end() - 1);
  for (std::size_t i = 0; i + 1 < set_begin_.size(); ++i) {
    for (std::size_t k = set_begin_[i]; k < set_begin_[i + 1]; ++k) {
      element_sets_[next[elems_[k]]++] = static_cast<std::uint32_t>(i);
    }
  }
}

std::span<const std::uint32_t> SetCoverIndex::set(std::size_t i) const {
  if (removed_[i] != 0) return {};
  return {elems_.data() + set_begin_[i], set_begin_[i + 1] - set_begin_[i]};
}

void SetCoverIndex::cover(const std::vector<std::uint8_t>& covered) {
  if (covered.size() != universe_) {
    throw std::invalid_argument("SetCoverIndex::cover: expected one flag per element");
  }
  for (std::size_t e = 0; e < universe_; ++e) {
    if (covered[e] == 0 || covered_[e] != 0) continue;
    covered_[e] = 1;
    ++covered_count_;
    for (std::size_t k = element_begin_[e]; k < element_begin_[e + 1]; ++k)
      --gain_[element_sets_[k]];
  }
}

std::vector<std::size_t> SetCoverIndex::greedy(std::int64_t target, std::int64_t min_gain) const {
  // Gains only fall during a cover, so the heap holds upper bounds; a popped set whose bound is
  // its gain is the maximum (ties to the lower index: the heap orders by -index).
  std::vector<std::int32_t> gain = gain_;
  std::vector<std::uint8_t> taken(universe_, 0);
  using Item = std::pair<std::int64_t, std::int64_t>;
  std::vector<Item> items;
  for (std::size_t i = 0; i < gain.size(); ++i) {
    if (removed_[i] == 0 && gain[i] > 0) items.push_back({gain[i], -static_cast<std::int64_t>(i)});
  }
  std::priority_queue<Item> heap(std::less<Item>(), std::move(items));
  std::int64_t count = covered_count_;
  std::vector<std::size_t> chosen;
  while (count < target && !heap.empty()) {
    const auto [bound, neg] = heap.top();
    heap.pop();
    const auto i = static_cast<std::size_t>(-neg);
    const std::int64_t g = gain[i];
    if (g <= 0) continue;
    if (g < bound) {
      heap.push({g, neg});
      continue;
    }
    if (g < min_gain) break;
    chosen.push_back(i);
    for (std::size_t k = set_begin_[i]; k < set_begin_[i + 1]; ++k) {
      const std::uint32_t e = elems_[k];
      if (covered_[e] != 0 || taken[e] != 0) continue;
      taken[e] = 1;
      ++count;
      for (std::size_t m = element_begin_[e]; m < element_begin_[e + 1]; ++m)
        --gain[element_sets_[m]];
    }
  }
  return chosen;
}

std::vector<std::size_t> greedySetCover(const std::vector<std::vector<std::uint32_t>>& sets,
                                        std::size_t universe, std::int64_t target,
                                        std::int64_t min_gain,
                                        const std::vector<std::uint8_t>& covered) {
  SetCoverIndex index(sets, universe);
  if (covered.size() == universe) index.cover(covered);
  return index.greedy(target, min_gain);
}

double openTourCost(const std::vector<double>& cost, std::size_t n,
                    const std::vector<std::size_t>& tour) {
  double c = 0.0;
  for (std::size_t i = 1; i < tour.size(); ++i) c += cost[tour[i - 1] * n + tour[i]];
  return c;
}

std::vector<std::size_t> shortOpenTour(const std::vector<double>& cost, std::size_t n,
                                       int max_passes) {
  std::vector<std::size_t> tour;
  if (n == 0) return tour;
  // Nearest neighbour from node 0.
  std::vector<std::uint8_t> used(n, 0);
  tour.push_back(0);
  used[0] = 1;
  for (std::size_t step = 1; step < n; ++step) {
    const std::size_t at = tour.back();
    std::size_t best = n;
    for (std::size_t j = 0; j < n; ++j) {
      if (used[j] == 0 && (best == n || cost[at * n + j] < cost[at * n + best])) best = j;
    }
    used[best] = 1;
    tour.push_back(best);
  }
  const auto c = [&](std::size_t a, std::size_t b) { return cost[tour[a] * n + tour[b]]; };
  constexpr double kEps = 1e-9;
  for (int pass = 0; pass < max_passes; ++pass) {
    bool improved = false;
    // 2-opt: reverse tour[i..j]; the open end has no edge after it.
    for (std::size_t i = 1; i + 1 < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const double before = c(i - 1, i) + (j + 1 < n ? c(j, j + 1) : 0.0);
        const double after = c(i - 1, j) + (j + 1 < n ? c(i, j + 1) : 0.0);
        if (after < before - kEps) {
          std::reverse(tour.begin() + static_cast<std::ptrdiff_t>(i),
                       tour.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          improved = true;
        }
      }
    }
    // Or-opt: move the run tour[i..i+len-1] between positions p and p+1 (p outside the run),
    // forwards or reversed.
    for (std::size_t len = 1; len <= 3; ++len) {
      for (std::size_t i = 1; i + len <= n; ++i) {
        const std::size_t last = i + len - 1;
        const double removed = c(i - 1, i) + (last + 1 < n ? c(last, last + 1) : 0.0) -
                               (last + 1 < n ? c(i - 1, last + 1) : 0.0);
        bool moved = false;
        for (std::size_t p = 0; p < n && !moved; ++p) {
          if (p + 1 >= i && p <= last) continue;  // inside the run or right before it
          const bool at_end = p + 1 >= n;
          const double base = at_end ? 0.0 : c(p, p + 1);
          const double fwd = c(p, i) + (at_end ? 0.0 : c(last, p + 1)) - base;
          const double rev = c(p, last) + (at_end ? 0.0 : c(i, p + 1)) - base;
          const bool reversed = rev < fwd;
          if (std::min(fwd, rev) < removed - kEps) {
            std::vector<std::size_t> run(tour.begin() + static_cast<std::ptrdiff_t>(i),
                                         tour.begin() + static_cast<std::ptrdiff_t>(last) + 1);
            if (reversed) std::reverse(run.begin(), run.end());
            const std::size_t anchor = tour[p];
            tour.erase(tour.begin() + static_cast<std::ptrdiff_t>(i),
                       tour.begin() + static_cast<std::ptrdiff_t>(last) + 1);
            const auto at = std::find(tour.begin(), tour.end(), anchor);
            tour.insert(at + 1, run.begin(), run.end());
            moved = true;
            improved = true;
          }
        }
      }
    }
    if (!improved) break;
  }
  return tour;
}

OraclePlanner::OraclePlanner(const OracleParams& params) : params_(params) {
  params_.validate("oracle");
}

PlannerSpecs OraclePlanner::specs() const {
  PlannerSpecs s;
  s.reads_ground_truth = true;
  s.draws_random = false;
  return s;
}

void OraclePlanner::clear() {
  ready_ = false;
  truth_checker_.reset();
  truth_bare_.reset();
  truth_map_.reset();
  traversable_.clear();
  views_.clear();
  seen_.reset();
  rows_.clear();
  steps_.clear();
  step_mask_.clear();
  tour_.clear();
  next_ = 0;
  candidate_coverage_ = tour_model_coverage_ = tour_cost_s_ = 0.0;
  precompute_cpu_s_ = 0.0;
  reported_precompute_ = false;
  tours_built_ = 0;
  last_path_.clear();
}

std::vector<std::pair<std::int64_t, float>> OraclePlanner::sourcesAt(const Vec3& p) const {
  // The robot's voxel, or (when it stands closer to a surface than the checked box allows) the
  // traversable voxels around it that a straight segment reaches: FreeSpaceSearch's rule.
  std::vector<std::pair<std::int64_t, float>> sources;
  const VoxelLattice& lat = truth_map_->lattice();
  const VoxelBlockRange& range = truth_map_->range();
  const VoxelIndex at = lat.indexOf(p);
  if (range.contains(at) && traversable_[static_cast<std::size_t>(range.linear(at))] != 0) {
    sources.emplace_back(range.linear(at), static_cast<float>((lat.center(at) - p).norm()));
    return sources;
  }
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const VoxelIndex v = at + VoxelIndex(dx, dy, dz);
        if (!range.contains(v) || traversable_[static_cast<std::size_t>(range.linear(v))] == 0) {
          continue;
        }
        sources.emplace_back(range.linear(v), static_cast<float>((lat.center(v) - p).norm()));
      }
    }
  }
  return sources;
}

std::vector<float> OraclePlanner::distances(
    const std::vector<std::pair<std::int64_t, float>>& sources) const {
  // Dijkstra with integer lengths (1/kScale of a voxel) on a bucket queue (Dial's algorithm): the
  // three step lengths are fixed, so a circular array of buckets one longest step wide replaces
  // the heap. Rounding the diagonal lengths to 1/1000 of a voxel changes a path length by under
  // 0.03 %.
  constexpr std::int64_t kScale = 1000;
  const VoxelBlockRange& range = truth_map_->range();
  const double res = truth_map_->resolution();
  const auto n = static_cast<std::size_t>(range.count());
  constexpr std::uint32_t kUnreached = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> dist(n, kUnreached);
  const std::uint32_t longest = steps_.empty() ? 1 : steps_.back().length;
  std::vector<std::vector<std::int64_t>> buckets(longest + 1);
  std::uint32_t lowest = kUnreached;
  std::size_t pending = 0;
  for (const auto& [k, d] : sources) {
    const auto di = static_cast<std::uint32_t>(std::lround(d / res * kScale));
    if (di < dist[static_cast<std::size_t>(k)]) {
      dist[static_cast<std::size_t>(k)] = di;
      lowest = std::min(lowest, di);
    }
  }
  // Sources may lie up to a voxel and a half apart: seed them in order of distance.
  std::vector<std::pair<std::uint32_t, std::int64_t>> seeds;
  for (const auto& [k, d] : sources) {
    if (dist[static_cast<std::size_t>(k)] != kUnreached) {
      seeds.emplace_back(dist[static_cast<std::size_t>(k)], k);
    }
  }
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  std::size_t next_seed = 0;
  std::uint32_t at = lowest;
  while (pending > 0 || next_seed < seeds.size()) {
    while (next_seed < seeds.size() && seeds[next_seed].first <= at) {
      const auto [d, k] = seeds[next_seed++];
      if (d == dist[static_cast<std::size_t>(k)]) {
        buckets[d % buckets.size()].push_back(k);
        ++pending;
      }
    }
    std::vector<std::int64_t>& bucket = buckets[at % buckets.size()];
    for (std::size_t q = 0; q < bucket.size(); ++q) {
      const std::int64_t k = bucket[q];
      --pending;
      if (dist[static_cast<std::size_t>(k)] != at) continue;  // settled earlier, shorter
      const std::uint32_t allowed = step_mask_[static_cast<std::size_t>(k)];
      for (std::size_t s = 0; s < steps_.size(); ++s) {
        if ((allowed >> s & 1u) == 0) continue;
        const std::int64_t j = k + steps_[s].offset;
        const std::uint32_t nd = at + steps_[s].length;
        if (nd >= dist[static_cast<std::size_t>(j)]) continue;
        dist[static_cast<std::size_t>(j)] = nd;
        buckets[nd % buckets.size()].push_back(j);
        ++pending;
      }
    }
    bucket.clear();
    ++at;
  }
  std::vector<float> out(n, kInf);
  for (std::size_t k = 0; k < n; ++k) {
    if (dist[k] != kUnreached) {
      out[k] = static_cast<float>(static_cast<double>(dist[k]) * res / kScale);
    }
  }
  return out;
}

void OraclePlanner::buildSteps() {
  // The 26 neighbour steps, shortest first; a step is allowed when every voxel of the cube it
  // spans is traversable (the boxes at those centres, each at least a voxel wide, then cover the
  // swept box). Border voxels are never traversable, so neighbours stay inside the grid.
  const VoxelBlockRange& range = truth_map_->range();
  const std::int64_t sy = range.dims.x();
  const std::int64_t sz = sy * range.dims.y();
  constexpr double kScale = 1000.0;
  std::vector<std::vector<std::int64_t>> cubes;
  steps_.clear();
  for (int axes = 1; axes <= 3; ++axes) {
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (std::abs(dx) + std::abs(dy) + std::abs(dz) != axes) continue;
          steps_.push_back({dx + dy * sy + dz * sz,
                            static_cast<std::uint32_t>(std::lround(kScale * std::sqrt(axes)))});
          std::vector<std::int64_t> cube;
          for (int cz = 0; cz <= std::abs(dz); ++cz) {
            for (int cy = 0; cy <= std::abs(dy); ++cy) {
              for (int cx = 0; cx <= std::abs(dx); ++cx) {
                cube.push_back(cx * dx + cy * dy * sy + cz * dz * sz);
              }
            }
          }
          cubes.push_back(std::move(cube));
        }
      }
    }
  }
  const auto n = static_cast<std::size_t>(range.count());
  step_mask_.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (traversable_[k] == 0) continue;
    std::uint32_t mask = 0;
    for (std::size_t s = 0; s < cubes.size(); ++s) {
      bool free = true;
      for (const std::int64_t o : cubes[s]) {
        if (traversable_[static_cast<std::size_t>(static_cast<std::int64_t>(k) + o)] == 0) {
          free = false;
          break;
        }
      }
      if (free) mask |= 1u << s;
    }
    step_mask_[k] = mask;
  }
}

void OraclePlanner::setup(const PlanningContext& context) {
  if (context.map == nullptr || context.collision == nullptr) {
    throw std::invalid_argument("OraclePlanner::setup: the context needs a map and a checker");
  }
  if (context.truth_grid == nullptr || context.truth_observable == nullptr) {
    throw std::invalid_argument(
        "OraclePlanner::setup: the Oracle reads the ground truth, and the context has none (the "
        "session provides it to planners whose specs() declare reads_ground_truth)");
  }
  const TruthGrid& grid = *context.truth_grid;
  const ObservableSet& observable = *context.truth_observable;
  if (std::abs(grid.lattice.resolution() - context.map->resolution()) > 1e-12 ||
      std::abs(observable.lattice.resolution() - context.map->resolution()) > 1e-12) {
    throw std::invalid_argument(
        "OraclePlanner::setup: the ground truth is not on the map's lattice");
  }
  clear();
  const CpuStopwatch watch;
  context_ = context;

  // The truth as a fully known map: occupied where the grid is (or outside it), free elsewhere.
  truth_map_ = std::make_unique<OccupancyMap>(context.map->params(), context.map->bounds());
  OccupancyMap& tm = *truth_map_;
  const VoxelBlockRange& range = tm.range();
  const VoxelLattice& lat = tm.lattice();
  const std::int64_t n = range.count();
  for (std::int64_t k = 0; k < n; ++k) {
    const VoxelIndex v = range.fromLinear(k);
    const bool occupied = !grid.range.contains(v) || grid.isOccupied(v);
    (void)tm.setState(v, occupied ? VoxelState::kOccupied : VoxelState::kFree);
  }
  truth_checker_ =
      std::make_unique<CollisionChecker>(tm, context.robot, context.collision->params());
  truth_bare_ = std::make_unique<CollisionChecker>(
      tm, context.robot, CollisionParams{0.0, context.collision->params().vertical_extra_m});

  // Where the box fits, away from the grid's border layer (see distances()).
  traversable_.assign(static_cast<std::size_t>(n), 0);
  for (std::int64_t k = 0; k < n; ++k) {
    const VoxelIndex l = range.fromLinear(k) - range.min;
    if ((l.array() <= 0).any() || (l.array() >= range.dims.array() - 1).any()) continue;
    const Vec3 c = lat.center(range.fromLinear(k));
    if (context.bounds.contains(c) && truth_checker_->isFree(c)) {
      traversable_[static_cast<std::size_t>(k)] = 1;
    }
  }
  buildSteps();

  // Observable voxels: their position in the observable set, per truth-map voxel.
  std::vector<std::int32_t> member(static_cast<std::size_t>(n), -1);
  for (std::size_t i = 0; i < observable.voxels.size(); ++i) {
    const VoxelIndex& v = observable.voxels[i];
    if (range.contains(v)) member[static_cast<std::size_t>(range.linear(v))] = static_cast<int>(i);
  }

  // Candidate positions: the lattice through the start voxel, where the robot can go.
  const Vec3 start = observable.start_m;
  const std::vector<float> from_start = distances(sourcesAt(start));
  const int kx =
      std::max(1, static_cast<int>(std::lround(params_.viewpoint_spacing_m / lat.resolution())));
  const int kz = std::max(
      1, static_cast<int>(std::lround(params_.viewpoint_height_spacing_m / lat.resolution())));
  const VoxelIndex anchor = lat.indexOf(start);
  const auto onLattice = [](int a, int b, int k) { return ((a - b) % k + k) % k == 0; };

  const CameraModel camera(context.sensor);
  const double range_m = camera.range_m();
  std::vector<Vec3> rays;  // unit directions, camera frame
  for (int v = 0; v < camera.height(); v += params_.pixel_stride) {
    for (int u = 0; u < camera.width(); u += params_.pixel_stride) {
      rays.push_back(camera.pixelRay(u, v).normalized());
    }
  }
  std::vector<std::uint32_t> stamp(observable.voxels.size(), 0);
  std::uint32_t view_stamp = 0;
  std::vector<std::uint8_t> seen_any(observable.voxels.size(), 0);
  std::vector<std::vector<std::uint32_t>> sets;  // per view
  for (std::int64_t k = 0; k < n; ++k) {
    if (!std::isfinite(from_start[static_cast<std::size_t>(k)])) continue;
    const VoxelIndex v = range.fromLinear(k);
    if (!onLattice(v.x(), anchor.x(), kx) || !onLattice(v.y(), anchor.y(), kx) ||
        !onLattice(v.z(), anchor.z(), kz)) {
      continue;
    }
    for (int b = 0; b < params_.yaw_bins; ++b) {
      View view;
      std::vector<std::uint32_t> seen;
      view.pose = {lat.center(v), wrapAngle(2.0 * std::numbers::pi * b / params_.yaw_bins)};
      view.voxel = k;
      const Isometry3 t_wc = camera.cameraToWorld(view.pose);
      const Vec3 origin = t_wc.translation();
      ++view_stamp;
      for (const Vec3& ray : rays) {
        const Vec3 end = origin + range_m * (t_wc.linear() * ray);
        traverseSegment(lat, origin, end, [&](const VoxelIndex& w) {
          if (!range.contains(w)) return false;
          const std::int64_t j = range.linear(w);
          const std::int32_t m = member[static_cast<std::size_t>(j)];
          if (m >= 0 && stamp[static_cast<std::size_t>(m)] != view_stamp) {
            stamp[static_cast<std::size_t>(m)] = view_stamp;
            seen.push_back(static_cast<std::uint32_t>(m));
          }
          return tm.state(w) != VoxelState::kOccupied;
        });
      }
      if (static_cast<std::int64_t>(seen.size()) < params_.min_new_voxels) continue;
      std::sort(seen.begin(), seen.end());
      for (const std::uint32_t m : seen) seen_any[m] = 1;
      views_.push_back(view);
      sets.push_back(std::move(seen));
    }
  }
  std::int64_t seeable = 0;
  for (const std::uint8_t s : seen_any) seeable += s;
  candidate_coverage_ =
      observable.voxels.empty()
          ? 1.0
          : static_cast<double>(seeable) / static_cast<double>(observable.voxels.size());
  seen_.emplace(std::move(sets), observable.voxels.size());
  rows_.assign(views_.size(), {});
  ready_ = true;
  buildTour(Pose{start, 0.0}, {}, false);
  precompute_cpu_s_ = watch.elapsed_s();
}

std::vector<std::uint8_t> OraclePlanner::knownObservable() const {
  const ObservableSet& observable = *context_.truth_observable;
  std::vector<std::uint8_t> known(observable.voxels.size(), 0);
  for (std::size_t i = 0; i < observable.voxels.size(); ++i) {
    known[i] = context_.map->state(observable.voxels[i]) != VoxelState::kUnknown ? 1 : 0;
  }
  return known;
}

std::int64_t OraclePlanner::unseenBy(std::size_t i, const std::vector<std::uint8_t>& known) const {
  std::int64_t n = 0;
  for (const std::uint32_t m : seen_->set(i)) n += known[m] == 0 ? 1 : 0;
  return n;
}

void OraclePlanner::buildTour(const Pose& from, const std::vector<std::uint8_t>& covered,
                              bool everything) {
  ++tours_built_;
  tour_.clear();
  next_ = 0;
  const std::size_t universe = context_.truth_observable->voxels.size();
  const double fraction =
      everything ? 1.0 : std::max(params_.coverage_target, params_.finish_coverage);
  const auto target =
      static_cast<std::int64_t>(std::ceil(fraction * static_cast<double>(universe) - 1e-9));
  if (covered.size() == universe) seen_->cover(covered);
  std::vector<std::size_t> chosen = seen_->greedy(target, params_.min_new_voxels);
  // Path lengths: one Dijkstra from the robot and one from each chosen viewpoint.
  const std::vector<float> from_robot = distances(sourcesAt(from.position_m));
  std::erase_if(chosen, [&](std::size_t i) {
    return !std::isfinite(from_robot[static_cast<std::size_t>(views_[i].voxel)]);
  });
  std::vector<std::uint8_t> union_cov = covered;
  if (union_cov.size() != universe) union_cov.assign(universe, 0);
  for (const std::size_t i : chosen) {
    for (const std::uint32_t m : seen_->set(i)) union_cov[m] = 1;
  }
  std::int64_t c = 0;
  for (const std::uint8_t u : union_cov) c += u;
  tour_model_coverage_ =
      universe == 0 ? 1.0 : static_cast<double>(c) / static_cast<double>(universe);

  const std::size_t n = chosen.size() + 1;
  const double v = context_.robot.max_speed_mps;
  const double w = context_.robot.max_yaw_rate_radps;
  std::vector<Pose> poses{from};
  for (const std::size_t i : chosen) poses.push_back(views_[i].pose);
  std::vector<double> cost(n * n, 0.0);
  const auto turn_s = [&](std::size_t a, std::size_t b) {
    return std::abs(wrapAngle(poses[a].yaw_rad - poses[b].yaw_rad)) / w;
  };
  for (std::size_t a = 1; a < n; ++a) {
    const double d = from_robot[static_cast<std::size_t>(views_[chosen[a - 1]].voxel)];
    cost[a] = cost[a * n] = d / v + turn_s(0, a);
  }
  for (std::size_t a = 1; a + 1 < n; ++a) {
    const std::vector<float>& row = viewRow(chosen[a - 1]);
    for (std::size_t b = a + 1; b < n; ++b) {
      cost[a * n + b] = cost[b * n + a] = row[chosen[b - 1]] / v + turn_s(a, b);
    }
  }
  const std::vector<std::size_t> order = shortOpenTour(cost, n, params_.max_improvement_passes);
  tour_cost_s_ = openTourCost(cost, n, order);
  for (std::size_t k = 1; k < order.size(); ++k) tour_.push_back(chosen[order[k] - 1]);
  const std::string msg = "oracle: tour " + std::to_string(tours_built_) + " of " +
                          std::to_string(tour_.size()) + " viewpoints, model coverage " +
                          std::to_string(tour_model_coverage_) + ", estimated " +
                          std::to_string(tour_cost_s_) + " s";
  if (tours_built_ == 1) {
    context_.log.info(msg);
  } else {
    context_.log.debug(msg);
  }
}

const std::vector<float>& OraclePlanner::viewRow(std::size_t i) {
  std::vector<float>& row = rows_[i];
  if (row.empty()) {
    const std::vector<float> dist = distances({{views_[i].voxel, 0.0F}});
    row.resize(views_.size());
    for (std::size_t j = 0; j < views_.size(); ++j) {
      row[j] = dist[static_cast<std::size_t>(views_[j].voxel)];
    }
  }
  return row;
}

std::vector<Pose> OraclePlanner::tour() const {
  std::vector<Pose> out;
  for (const std::size_t i : tour_) out.push_back(views_[i].pose);
  return out;
}

void OraclePlanner::plannerData(PlannerData& data) const {
  data = {};
  for (std::size_t k = 0; k < tour_.size(); ++k) {
    data.nodes.push_back(
        {views_[tour_[k]].pose.position_m, static_cast<double>(seen_->set(tour_[k]).size())});
    if (k > 0) data.edges.emplace_back(k - 1, k);
    if (k >= next_) data.candidates.push_back(k);
  }
  data.last_path = last_path_;
}

PlanningResult OraclePlanner::plan(const PlanningRequest& request,
                                   const TerminationCondition& stop) {
  PlanningResult result;
  if (!ready_) {
    result.status = PlanningStatus::kInvalidStart;
    result.message = "oracle: setup() was not called";
    return result;
  }
  if (!reported_precompute_) {
    reported_precompute_ = true;
    result.stats.emplace_back("precompute_cpu_s", precompute_cpu_s_);
    result.stats.emplace_back("candidate_viewpoints", static_cast<double>(views_.size()));
    result.stats.emplace_back("candidate_coverage", candidate_coverage_);
    result.stats.emplace_back("tour_viewpoints", static_cast<double>(tour_.size()));
    result.stats.emplace_back("tour_model_coverage", tour_model_coverage_);
    result.stats.emplace_back("tour_estimated_s", tour_cost_s_);
  }
  const std::vector<std::uint8_t> known = knownObservable();
  std::int64_t known_count = 0;
  for (const std::uint8_t k : known) known_count += k;
  const double coverage =
      known.empty() ? 1.0 : static_cast<double>(known_count) / static_cast<double>(known.size());
  char buf[160];
  if (coverage >= params_.finish_coverage) {
    std::snprintf(buf, sizeof(buf), "oracle: %.4f of the observable set is known", coverage);
    result.status = PlanningStatus::kComplete;
    result.message = buf;
    return result;
  }
  const Vec3 here = request.current.position_m;
  const VoxelBlockRange& range = truth_map_->range();
  // Rebuilds so far this call: 1 = a cover to the target, 2 = a cover of everything left.
  int rebuilt = 0;
  if (params_.replan_every_leg && !stop()) {
    buildTour(request.current, known, false);
    rebuilt = 1;
  }
  while (true) {
    while (next_ < tour_.size() && unseenBy(tour_[next_], known) < params_.min_new_voxels) ++next_;
    if (next_ == tour_.size()) {
      // Below finish_coverage with nothing left to fly to (the map marked less than the model
      // predicted): cover to the target again, then everything that can still be seen.
      if (rebuilt == 2 || stop()) break;
      buildTour(request.current, known, rebuilt == 1);
      ++rebuilt;
      continue;
    }
    const std::size_t chosen = tour_[next_++];
    const std::int64_t gain = unseenBy(chosen, known);
    const View& view = views_[chosen];
    // Tried once: flown to, it shows what it will ever show (the sensor may see less than the
    // model predicts); out of reach or unsafe to fly to now, it is dropped too. Either way no
    // later cover may choose it again, so the Oracle cannot circle between viewpoints.
    seen_->remove(chosen);
    const VoxelIndex goal = range.fromLinear(view.voxel);
    const FreeSpaceSearch search(*truth_checker_, here,
                                 [&](const VoxelIndex& v, double) { return v == goal; });
    if (!search.stoppedAt()) {
      context_.log.debug("oracle: a viewpoint is out of reach from here; next one");
      continue;
    }
    std::vector<Vec3> points = shortcutPath(*truth_checker_, search.pathTo(goal));
    if (points.size() < 2) points.push_back(view.pose.position_m);
    std::vector<Pose> poses = travelPoses(request.current, points);
    poses.back().yaw_rad = view.pose.yaw_rad;
    if (poses.size() == 2 && (poses[1].position_m - poses[0].position_m).norm() < 1e-6 &&
        std::abs(wrapAngle(poses[1].yaw_rad - poses[0].yaw_rad)) < 1e-6) {
      continue;  // already there
    }
    const TrajectoryProfile profile = flownProfile(context_, params_.motion, request, poses);
    if (profileLeavesFreeSpace(*truth_bare_, profile, here, context_.robot.max_speed_mps)) {
      context_.log.debug("oracle: the flown motion to a viewpoint leaves free space; next one");
      continue;
    }
    result.status = PlanningStatus::kTrajectory;
    result.trajectory.waypoints = poses;
    result.trajectory.expected_time_s = profile.duration_s();
    result.trajectory.score = static_cast<double>(gain);
    result.stats.emplace_back("goal_distance_m", search.distance_m(goal));
    last_path_ = poses;
    return result;
  }
  if (stop() && rebuilt < 2) {
    result.status = PlanningStatus::kTimeout;
    return result;
  }
  std::snprintf(buf, sizeof(buf),
                "oracle: no viewpoint sees %d more observable voxels (%.4f of the set known)",
                params_.min_new_voxels, coverage);
  result.status = PlanningStatus::kComplete;
  result.message = buf;
  return result;
}

}  // namespace dep
