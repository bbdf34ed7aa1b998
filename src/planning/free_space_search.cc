#include "dep/planning/free_space_search.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

#include "dep/geometry/dda.h"
#include "dep/map/occupancy_map.h"
#include "dep/planning/collision_checker.h"

namespace dep {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

struct Entry {
  float dist;
  std::int32_t k;
};

// Dijkstra's open set as a radix heap: its keys (distance, then linear index) never fall below the
// last one taken, because every step is longer than zero, so each entry moves down the 65 buckets
// (by the highest bit in which it differs from the last key) a few times at most, instead of being
// sifted through a binary heap. The keys are unique and taken smallest first, as a heap ordered by
// (distance, index) would: the searches settle the same voxels in the same order.
class RadixQueue {
 public:
  [[nodiscard]] bool empty() const { return size_ == 0; }
  void push(const Entry& e) {
    const std::uint64_t key = keyOf(e);
    buckets_[bucketOf(key)].push_back(key);
    ++size_;
  }
  Entry pop() {
    if (buckets_[0].empty()) {
      std::size_t i = 1;
      while (buckets_[i].empty()) ++i;
      last_ = *std::min_element(buckets_[i].begin(), buckets_[i].end());
      for (const std::uint64_t key : buckets_[i]) buckets_[bucketOf(key)].push_back(key);
      buckets_[i].clear();
    }
    const std::uint64_t key = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    return {std::bit_cast<float>(static_cast<std::uint32_t>(key >> 32)),
            static_cast<std::int32_t>(key & 0xffffffffu)};
  }

 private:
  // Non-negative floats order as their bit patterns do.
  static std::uint64_t keyOf(const Entry& e) {
    return (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(e.dist)) << 32) |
           static_cast<std::uint32_t>(e.k);
  }
  [[nodiscard]] std::size_t bucketOf(std::uint64_t key) const {
    return key == last_ ? 0 : static_cast<std::size_t>(64 - std::countl_zero(key ^ last_));
  }
  std::array<std::vector<std::uint64_t>, 65> buckets_;
  std::uint64_t last_ = 0;
  std::size_t size_ = 0;
};

// Per-voxel flags of one search.
constexpr std::uint8_t kDone = 1;       // settled
constexpr std::uint8_t kFitsKnown = 2;  // the box fit at the centre has been checked
constexpr std::uint8_t kFits = 4;       // ... and it fits
constexpr std::uint8_t kTarget = 8;     // one of the targets the search stops after

}  // namespace

FreeSpaceSearch::FreeSpaceSearch(Buffers, const CollisionChecker& checker, const Vec3& start)
    : map_(checker.map()),
      start_(start),
      range_(checker.map().range()),
      dist_(static_cast<std::size_t>(range_.count()), kInf),
      parent_(dist_.size(), -1),
      flags_(dist_.size(), 0) {}

FreeSpaceSearch::FreeSpaceSearch(const CollisionChecker& checker, const Vec3& start,
                                 const StopAt& stop_at, double max_distance_m)
    : FreeSpaceSearch(Buffers{}, checker, start) {
  run(checker, stop_at, max_distance_m, -1);
}

FreeSpaceSearch::FreeSpaceSearch(const CollisionChecker& checker, const Vec3& start,
                                 const std::vector<VoxelIndex>& targets, double max_distance_m)
    : FreeSpaceSearch(Buffers{}, checker, start) {
  std::int64_t left = 0;
  for (const VoxelIndex& t : targets) {
    if (!range_.contains(t)) continue;
    std::uint8_t& f = flags_[static_cast<std::size_t>(range_.linear(t))];
    if ((f & kTarget) != 0) continue;
    f = static_cast<std::uint8_t>(f | kTarget);
    ++left;
  }
  run(checker, {}, max_distance_m, left);
}

void FreeSpaceSearch::run(const CollisionChecker& checker, const StopAt& stop_at,
                          double max_distance_m, std::int64_t targets_left) {
  const Vec3& start = start_;
  const VoxelLattice& lattice = map_.lattice();
  auto fitsAt = [&](std::int64_t k) {
    std::uint8_t& f = flags_[static_cast<std::size_t>(k)];
    if ((f & kFitsKnown) == 0) {
      const bool fits = checker.isFree(lattice.center(range_.fromLinear(k)));
      f = static_cast<std::uint8_t>(f | kFitsKnown | (fits ? kFits : 0));
    }
    return (f & kFits) != 0;
  };

  RadixQueue open;
  const VoxelIndex s = lattice.indexOf(start);
  if (range_.contains(s) && fitsAt(range_.linear(s))) {
    const auto k = static_cast<std::int32_t>(range_.linear(s));
    dist_[static_cast<std::size_t>(k)] = static_cast<float>((lattice.center(s) - start).norm());
    open.push({dist_[static_cast<std::size_t>(k)], k});
  } else {
    // The robot stands where its checked box does not fit: closer to a surface than the margin,
    // or with voxels in its box the camera has never seen (straight above or below it, out of
    // the vertical field of view; the robot being there proves them free). Begin at the voxels
    // next to it where the box fits, or, if there are none, at those two voxels away whose
    // centre line from the robot crosses no occupied voxel.
    for (int ring = 1; ring <= 2 && open.empty(); ++ring) {
      for (int dz = -ring; dz <= ring; ++dz) {
        for (int dy = -ring; dy <= ring; ++dy) {
          for (int dx = -ring; dx <= ring; ++dx) {
            if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != ring) continue;
            // Two voxels up or down would put the box in the unseen space over or under the
            // robot; the second ring is horizontal.
            if (std::abs(dz) > 1) continue;
            const VoxelIndex v = s + VoxelIndex(dx, dy, dz);
            if (!range_.contains(v)) continue;
            const auto k = static_cast<std::int32_t>(range_.linear(v));
            if (!fitsAt(k)) continue;
            const Vec3 c = lattice.center(v);
            if (ring > 1) {
              bool clear = true;
              traverseSegment(lattice, start, c, [&](const VoxelIndex& w) {
                clear = map_.state(w) != VoxelState::kOccupied;
                return clear;
              });
              if (!clear) continue;
            }
            dist_[static_cast<std::size_t>(k)] = static_cast<float>((c - start).norm());
            open.push({dist_[static_cast<std::size_t>(k)], k});
          }
        }
      }
    }
  }

  const double res = lattice.resolution();
  const bool cube_rule = (2.0 * checker.halfExtent_m().array() >= res).all();
  // The 26 steps in the order the search tries them, with their lengths and, for a diagonal
  // step, the voxels of the cube it spans, as index steps and (for voxels off the grid's faces,
  // whose cube is on the grid) as linear offsets.
  struct Step {
    VoxelIndex d;
    int axes;
    std::int64_t offset;
    int cube_count;
    std::array<VoxelIndex, 8> cube_d;
    std::array<std::int64_t, 8> cube;
  };
  const std::int64_t sy = range_.dims.x();
  const std::int64_t sz = sy * range_.dims.y();
  std::array<float, 4> length{};
  for (int a = 1; a <= 3; ++a)
    length[a] = static_cast<float>(res * std::sqrt(static_cast<double>(a)));
  std::vector<Step> steps;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        Step st{VoxelIndex(dx, dy, dz),
                std::abs(dx) + std::abs(dy) + std::abs(dz),
                dx + dy * sy + dz * sz,
                0,
                {},
                {}};
        if (st.axes == 0) continue;
        for (int cz = 0; cz <= std::abs(dz); ++cz) {
          for (int cy = 0; cy <= std::abs(dy); ++cy) {
            for (int cx = 0; cx <= std::abs(dx); ++cx) {
              const auto i = static_cast<std::size_t>(st.cube_count++);
              st.cube_d[i] = VoxelIndex(cx * dx, cy * dy, cz * dz);
              st.cube[i] = cx * dx + cy * dy * sy + cz * dz * sz;
            }
          }
        }
        steps.push_back(st);
      }
    }
  }
  const VoxelIndex inner_hi = range_.dims - VoxelIndex::Constant(2);
  while (!open.empty()) {
    const Entry e = open.pop();
    std::uint8_t& flags = flags_[static_cast<std::size_t>(e.k)];
    if ((flags & kDone) != 0 || e.dist > dist_[static_cast<std::size_t>(e.k)]) continue;
    flags = static_cast<std::uint8_t>(flags | kDone);
    ++settled_;
    const VoxelIndex v = range_.fromLinear(e.k);
    if (targets_left >= 0 &&
        (targets_left == 0 || ((flags & kTarget) != 0 && --targets_left == 0))) {
      stopped_ = v;
      return;
    }
    if (stop_at && stop_at(v, e.dist)) {
      stopped_ = v;
      return;
    }
    if (e.dist > max_distance_m) continue;
    const Vec3 c = lattice.center(v);
    const VoxelIndex l = v - range_.min;
    // Off the grid's faces every neighbour and cube voxel is on the grid.
    const bool inner = (l.array() >= 1).all() && (l.array() <= inner_hi.array()).all();
    for (const Step& st : steps) {
      std::int64_t kw = 0;
      if (inner) {
        kw = e.k + st.offset;
      } else {
        const VoxelIndex w = v + st.d;
        if (!range_.contains(w)) continue;
        kw = range_.linear(w);
      }
      const auto k = static_cast<std::int32_t>(kw);
      if ((flags_[static_cast<std::size_t>(k)] & kDone) != 0) continue;
      const float nd = e.dist + length[static_cast<std::size_t>(st.axes)];
      if (nd >= dist_[static_cast<std::size_t>(k)]) continue;
      if (!fitsAt(k)) continue;
      // A face step sweeps exactly the union of the two boxes (the step is shorter than the
      // box); a diagonal one also sweeps corners outside both. Those lie inside the boxes at
      // the other centres of the cube the step spans (together they fill the sweep's bounding
      // box when the box is at least a voxel wide), so when all of those fit the step is
      // free; otherwise the sweep is checked exactly.
      if (st.axes > 1) {
        bool cube_fits = cube_rule;
        for (std::size_t i = 0; i < static_cast<std::size_t>(st.cube_count) && cube_fits; ++i) {
          if (inner) {
            cube_fits = fitsAt(e.k + st.cube[i]);
          } else {
            const VoxelIndex u = v + st.cube_d[i];
            cube_fits = range_.contains(u) && fitsAt(range_.linear(u));
          }
        }
        if (!cube_fits && !checker.segmentFree(c, lattice.center(v + st.d))) continue;
      }
      dist_[static_cast<std::size_t>(k)] = nd;
      parent_[static_cast<std::size_t>(k)] = e.k;
      open.push({nd, k});
    }
  }
}

bool FreeSpaceSearch::reached(const VoxelIndex& voxel) const {
  return range_.contains(voxel) &&
         (flags_[static_cast<std::size_t>(range_.linear(voxel))] & kDone) != 0;
}

double FreeSpaceSearch::distance_m(const VoxelIndex& voxel) const {
  if (!reached(voxel)) return std::numeric_limits<double>::infinity();
  return dist_[static_cast<std::size_t>(range_.linear(voxel))];
}

std::vector<Vec3> FreeSpaceSearch::pathTo(const VoxelIndex& voxel) const {
  if (!reached(voxel)) return {};
  std::vector<Vec3> reversed;
  for (std::int64_t k = range_.linear(voxel); k >= 0; k = parent_[static_cast<std::size_t>(k)]) {
    reversed.push_back(map_.lattice().center(range_.fromLinear(k)));
  }
  reversed.push_back(start_);
  return {reversed.rbegin(), reversed.rend()};
}

std::vector<Vec3> shortcutPath(const CollisionChecker& checker, const std::vector<Vec3>& path) {
  if (path.size() <= 2) return path;
  std::vector<Vec3> out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t j = i + 1;
    while (j + 1 < path.size() && checker.segmentFree(path[i], path[j + 1])) ++j;
    out.push_back(path[j]);
    i = j;
  }
  return out;
}

}  // namespace dep
