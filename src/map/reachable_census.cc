#include "dep/map/reachable_census.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace dep {
namespace {

// A grid with one cell of padding on every side, so that a flood needs no bounds checks.
struct Padded {
  std::int64_t nx, ny, nz;  // padded extents
  [[nodiscard]] std::int64_t count() const { return nx * ny * nz; }
  [[nodiscard]] std::int64_t at(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return (z * ny + y) * nx + x;
  }
};

// Dilates a 0/1 mask by r voxels along each axis (a box-shaped structuring element), using
// `tmp` as scratch. Rows along x are contiguous, so the y and z passes OR whole rows.
void dilate(std::vector<std::uint8_t>& mask, std::vector<std::uint8_t>& tmp, const Padded& g,
            const VoxelIndex& r) {
  const std::int64_t nx = g.nx;
  if (r.x() > 0) {
    tmp = mask;
    for (std::int64_t base = 0; base < g.count(); base += nx) {
      const std::uint8_t* in = tmp.data() + base;
      std::uint8_t* out = mask.data() + base;
      for (std::int64_t d = 1; d <= r.x() && d < nx; ++d) {
        for (std::int64_t x = d; x < nx; ++x) out[x] |= in[x - d];
        for (std::int64_t x = 0; x + d < nx; ++x) out[x] |= in[x + d];
      }
    }
  }
  const auto pass = [&](std::int64_t stride, std::int64_t extent, int radius) {
    if (radius <= 0) return;
    tmp = mask;
    const std::int64_t outer = g.count() / (stride * extent);
    for (std::int64_t o = 0; o < outer; ++o) {
      for (std::int64_t j = 0; j < extent; ++j) {
        std::uint8_t* out = mask.data() + o * stride * extent + j * stride;
        for (std::int64_t d = -radius; d <= radius; ++d) {
          if (d == 0 || j + d < 0 || j + d >= extent) continue;
          const std::uint8_t* in = tmp.data() + o * stride * extent + (j + d) * stride;
          for (std::int64_t i = 0; i < stride; ++i) out[i] |= in[i];
        }
      }
    }
  };
  pass(nx, g.ny, r.y());
  pass(nx * g.ny, g.nz, r.z());
}

// Per column, the first known voxel from the grid's bottom (or top); if it is occupied (with
// hit_caps: or free but once hit) and seen from the far side, the unknown run between it and the
// grid's end is marked in `blocked` (padded layout).
void closeColumnEnds(const OccupancyMap& map, const Padded& g, bool from_bottom, bool hit_caps,
                     int reach, std::vector<std::int32_t>& first, std::vector<std::int32_t>& wide,
                     std::vector<std::uint8_t>& blocked) {
  constexpr auto kUnknown = static_cast<std::uint8_t>(VoxelState::kUnknown);
  constexpr auto kOccupied = static_cast<std::uint8_t>(VoxelState::kOccupied);
  constexpr auto kFree = static_cast<std::uint8_t>(VoxelState::kFree);
  const VoxelBlockRange& range = map.range();
  const std::uint8_t* s = map.stateData();
  const std::uint8_t* hit = map.everHitData();
  const std::int64_t dx = range.dims.x(), dy = range.dims.y(), dz = range.dims.z();
  const std::int64_t layer = dx * dy;
  first.assign(static_cast<std::size_t>(layer), -1);  // steps from the end; -1: none known yet
  std::int64_t open_columns = layer;
  for (std::int64_t step = 0; step < dz && open_columns > 0; ++step) {
    const std::int64_t z = from_bottom ? step : dz - 1 - step;
    const std::uint8_t* row = s + z * layer;
    for (std::int64_t i = 0; i < layer; ++i) {
      std::int32_t& f = first[static_cast<std::size_t>(i)];
      if (f >= 0 || row[i] == kUnknown) continue;
      // The cap must be a surface seen from the run's far side: a top with a known free voxel
      // over it or over a neighbouring column (a roof with one under it). A ceiling over an
      // unseen room, or a floor under one, closes nothing.
      const std::int64_t beyond = from_bottom ? z + 1 : z - 1;
      const auto seenSide = [&] {
        if (beyond < 0 || beyond >= dz) return false;
        const std::int64_t x = i % dx, y = i / dx;
        for (std::int64_t yy = std::max<std::int64_t>(0, y - 1); yy <= std::min(dy - 1, y + 1);
             ++yy)
          for (std::int64_t xx = std::max<std::int64_t>(0, x - 1); xx <= std::min(dx - 1, x + 1);
               ++xx)
            if (s[beyond * layer + yy * dx + xx] == kFree) return true;
        return false;
      };
      // With hit_caps a free voxel some ray ended in caps the run too: a surface inside its
      // voxel layer, read free where rays grazing over it outnumber those ending on it.
      const bool surface =
          row[i] == kOccupied || (hit_caps && row[i] == kFree && hit[z * layer + i] != 0);
      f = surface && seenSide() ? static_cast<std::int32_t>(step) : 0;
      --open_columns;
    }
  }
  // A column unknown from the end up to a closed neighbour's cap within `reach` columns is
  // closed as far: the walkway's solid goes on under the unseen strip along the wall. Runs are
  // taken from the columns closed above only, so a closing never spreads further than `reach`.
  if (reach > 0) {
    // The longest run closed within `reach` columns, a separable maximum: along x into `wide`,
    // then along y in place (each column copied out first).
    wide.assign(first.size(), 0);
    for (std::int64_t y = 0; y < dy; ++y)
      for (std::int64_t x = 0; x < dx; ++x) {
        std::int32_t h = 0;
        for (std::int64_t xx = std::max<std::int64_t>(0, x - reach);
             xx <= std::min<std::int64_t>(dx - 1, x + reach); ++xx)
          h = std::max(h, first[y * dx + xx]);
        wide[y * dx + x] = h;
      }
    std::vector<std::int32_t> line(static_cast<std::size_t>(dy));
    for (std::int64_t x = 0; x < dx; ++x) {
      for (std::int64_t y = 0; y < dy; ++y) line[y] = wide[y * dx + x];
      for (std::int64_t y = 0; y < dy; ++y) {
        std::int32_t h = 0;
        for (std::int64_t yy = std::max<std::int64_t>(0, y - reach);
             yy <= std::min<std::int64_t>(dy - 1, y + reach); ++yy)
          h = std::max(h, line[yy]);
        wide[y * dx + x] = h;
      }
    }
    // A column without a run of its own is closed as far as it is unknown from the end, up to
    // that run's length.
    for (std::int64_t i = 0; i < layer; ++i) {
      if (first[i] > 0) continue;
      std::int32_t run = 0;
      while (run < wide[i] && s[(from_bottom ? run : dz - 1 - run) * layer + i] == kUnknown) ++run;
      first[i] = run;
    }
  }
  for (std::int64_t y = 0; y < dy; ++y)
    for (std::int64_t x = 0; x < dx; ++x) {
      const std::int32_t run = first[static_cast<std::size_t>(y * dx + x)];
      for (std::int64_t step = 0; step < run; ++step) {
        const std::int64_t z = from_bottom ? step : dz - 1 - step;
        blocked[static_cast<std::size_t>(g.at(x + 1, y + 1, z + 1))] = 1;
      }
    }
}

// The census proper; leaves the grown region in scratch.mask (padded layout, 1 = in it).
ReachableCensus regionOf(const OccupancyMap& map, const Vec3& robot_m, const Vec3& box_half_m,
                         CensusScratch& scratch, const CensusOptions& options) {
  ReachableCensus c;
  const VoxelBlockRange& range = map.range();
  if (range.count() == 0) return c;
  const Padded g{range.dims.x() + 2, range.dims.y() + 2, range.dims.z() + 2};
  if (g.count() > std::numeric_limits<std::int32_t>::max()) return c;  // 2^31 voxels: 2 GB each
  const double res = map.resolution();
  // Voxels beyond its own that a box centred on a voxel centre overlaps, per axis.
  VoxelIndex r;
  for (int a = 0; a < 3; ++a)
    r[a] = std::max(0, static_cast<int>(std::ceil(box_half_m[a] / res - 0.5 - 1e-9)));
  const std::uint8_t* s = map.stateData();
  constexpr auto kUnknown = static_cast<std::uint8_t>(VoxelState::kUnknown);
  constexpr auto kOccupied = static_cast<std::uint8_t>(VoxelState::kOccupied);
  constexpr auto kFree = static_cast<std::uint8_t>(VoxelState::kFree);
  const auto n = static_cast<std::size_t>(g.count());
  std::vector<std::uint8_t>& blocked = scratch.mask;
  std::vector<std::uint8_t>& tmp = scratch.tmp;
  blocked.assign(n, 0);
  std::int64_t k = 0;
  for (std::int64_t z = 1; z < g.nz - 1; ++z)
    for (std::int64_t y = 1; y < g.ny - 1; ++y) {
      std::uint8_t* out = blocked.data() + g.at(1, y, z);
      for (std::int64_t x = 0; x < g.nx - 2; ++x, ++k) out[x] = s[k] == kOccupied ? 1 : 0;
    }
  if (options.close_unknown_voxels > 0) {
    dilate(blocked, tmp, g, VoxelIndex::Constant(options.close_unknown_voxels));
    k = 0;
    for (std::int64_t z = 1; z < g.nz - 1; ++z)
      for (std::int64_t y = 1; y < g.ny - 1; ++y) {
        std::uint8_t* out = blocked.data() + g.at(1, y, z);
        for (std::int64_t x = 0; x < g.nx - 2; ++x, ++k)
          if (s[k] == kFree) out[x] = 0;  // only unknown voxels are closed
      }
  }
  if (options.close_feet)
    closeColumnEnds(map, g, /*from_bottom=*/true, options.hit_caps, options.close_reach_voxels,
                    scratch.first_known, scratch.first_known_wide, blocked);
  if (options.close_tops)
    closeColumnEnds(map, g, /*from_bottom=*/false, options.hit_caps, options.close_reach_voxels,
                    scratch.first_known, scratch.first_known_wide, blocked);
  // The padding walls the flood in. Set before the box dilation, it also keeps the box inside
  // the grid; cleared, it leaves the grid's edge open (the closing above may have marked it).
  const auto setPadding = [&](std::uint8_t v) {
    for (std::int64_t z = 0; z < g.nz; ++z) {
      for (std::int64_t y = 0; y < g.ny; ++y) {
        std::uint8_t* row = blocked.data() + g.at(0, y, z);
        if (z == 0 || z == g.nz - 1 || y == 0 || y == g.ny - 1) {
          std::fill(row, row + g.nx, v);
        } else {
          row[0] = row[g.nx - 1] = v;
        }
      }
    }
  };
  setPadding(options.box_inside_grid ? 1 : 0);
  dilate(blocked, tmp, g, r);
  setPadding(1);
  // Seed: the robot's voxel, or the nearest known free and clear one next to it.
  const VoxelIndex at = map.lattice().indexOf(robot_m);
  std::int64_t seed = -1;
  int best = 1 << 30;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const VoxelIndex v = at + VoxelIndex(dx, dy, dz);
        const int d = dx * dx + dy * dy + dz * dz;
        if (!range.contains(v) || d >= best) continue;
        const VoxelIndex l = v - range.min;
        const std::int64_t p = g.at(l.x() + 1, l.y() + 1, l.z() + 1);
        if (blocked[static_cast<std::size_t>(p)] || s[range.linear(v)] == kUnknown) continue;
        seed = p;
        best = d;
      }
  if (seed < 0) return c;
  // Scanline flood: each queued voxel is grown into its whole clear run along x, marked 2 in
  // `blocked`; the runs next to it in the four neighbouring rows are queued once each.
  std::vector<std::int32_t>& queue = scratch.queue;
  queue.clear();
  queue.push_back(static_cast<std::int32_t>(seed));
  std::uint8_t* b = blocked.data();
  const std::int64_t rows[4] = {g.nx, -g.nx, g.nx * g.ny, -g.nx * g.ny};
  while (!queue.empty()) {
    std::int64_t lo = queue.back();
    queue.pop_back();
    if (b[lo] != 0) continue;
    std::int64_t hi = lo;
    while (b[lo - 1] == 0) --lo;  // the padding stops both scans
    while (b[hi + 1] == 0) ++hi;
    std::fill(b + lo, b + hi + 1, std::uint8_t{2});
    c.reached += hi - lo + 1;
    for (const std::int64_t step : rows) {
      bool in_run = false;
      for (std::int64_t q = lo + step; q <= hi + step; ++q) {
        const bool clear = b[q] == 0;
        if (clear && !in_run) queue.push_back(static_cast<std::int32_t>(q));
        in_run = clear;
      }
    }
  }
  for (std::uint8_t& v : blocked) v = v == 2 ? 1 : 0;
  dilate(blocked, tmp, g, r + VoxelIndex::Ones());
  k = 0;
  for (std::int64_t z = 1; z < g.nz - 1; ++z)
    for (std::int64_t y = 1; y < g.ny - 1; ++y) {
      const std::uint8_t* in = blocked.data() + g.at(1, y, z);
      for (std::int64_t x = 0; x < g.nx - 2; ++x, ++k) {
        if (!in[x]) continue;
        ++c.region;
        c.unknown += s[k] == kUnknown ? 1 : 0;
      }
    }
  c.valid = true;
  return c;
}

}  // namespace

ReachableCensus censusReachable(const OccupancyMap& map, const Vec3& robot_m,
                                const Vec3& box_half_m, const CensusOptions& options) {
  CensusScratch scratch;
  return censusReachable(map, robot_m, box_half_m, scratch, options);
}

ReachableCensus censusReachable(const OccupancyMap& map, const Vec3& robot_m,
                                const Vec3& box_half_m, CensusScratch& scratch,
                                const CensusOptions& options) {
  // Only the closing is a guess; the grid rule is the collision checker's own (no robot box
  // leaves the grid), so the open census keeps it.
  const bool narrowed = options.close_unknown_voxels > 0 ||
                        (!options.open_keeps_columns && (options.close_feet || options.close_tops));
  if (!options.report_sealed || !narrowed) {
    ReachableCensus c = regionOf(map, robot_m, box_half_m, scratch, options);
    if (options.report_sealed) {
      c.open_region = c.region;
      c.open_unknown = c.unknown;
    }
    return c;
  }
  CensusOptions open = options;
  open.close_unknown_voxels = 0;
  if (!options.open_keeps_columns) {
    open.close_feet = false;
    open.close_tops = false;
  }
  const ReachableCensus wide = regionOf(map, robot_m, box_half_m, scratch, open);
  scratch.open.swap(scratch.mask);
  ReachableCensus c = regionOf(map, robot_m, box_half_m, scratch, options);
  if (!wide.valid || !c.valid) return c;
  c.open_region = wide.region;
  c.open_unknown = wide.unknown;
  // What the closing cut off: in the open region, not in this one.
  const VoxelBlockRange& range = map.range();
  const std::uint8_t* s = map.stateData();
  constexpr auto kFree = static_cast<std::uint8_t>(VoxelState::kFree);
  const std::int64_t nx = range.dims.x() + 2, ny = range.dims.y() + 2;
  std::int64_t k = 0;
  for (std::int64_t z = 1; z <= range.dims.z(); ++z)
    for (std::int64_t y = 1; y <= range.dims.y(); ++y) {
      const std::int64_t row = (z * ny + y) * nx + 1;
      const std::uint8_t* a = scratch.open.data() + row;
      const std::uint8_t* b = scratch.mask.data() + row;
      for (std::int64_t x = 0; x < range.dims.x(); ++x, ++k) {
        if (!a[x] || b[x]) continue;
        ++c.sealed;
        c.sealed_free += s[k] == kFree ? 1 : 0;
      }
    }
  return c;
}

}  // namespace dep
