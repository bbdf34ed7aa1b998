#include "dep/sim/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "dep/core/config_error.h"

namespace dep {
namespace {

// Voxel index range [lo, hi] (inclusive) along each axis, clipped to `range`; empty if any lo > hi.
struct IndexBox {
  VoxelIndex lo, hi;
  [[nodiscard]] bool empty() const { return (lo.array() > hi.array()).any(); }
};

IndexBox clip(const IndexBox& b, const VoxelBlockRange& range) {
  return {b.lo.cwiseMax(range.min), b.hi.cwiseMin(range.min + range.dims - VoxelIndex::Ones())};
}

// Voxels whose closed cube may touch the closed box [lo, hi]: one voxel of slack on each side so
// rounding in floor() never drops a touching voxel (the exact test decides).
IndexBox voxelsNear(const VoxelLattice& lattice, const Vec3& lo, const Vec3& hi) {
  return {lattice.indexOf(lo) - VoxelIndex::Ones(), lattice.indexOf(hi) + VoxelIndex::Ones()};
}

template <typename F>
void forEach(const IndexBox& b, F&& f) {
  for (int z = b.lo.z(); z <= b.hi.z(); ++z) {
    for (int y = b.lo.y(); y <= b.hi.y(); ++y) {
      for (int x = b.lo.x(); x <= b.hi.x(); ++x) f(VoxelIndex(x, y, z));
    }
  }
}

}  // namespace

GroundTruth::GroundTruth(const RayScene& scene, const RobotParams& robot, const Aabb& bounds,
                         double resolution_m)
    : scene_(scene), robot_(robot), bounds_(bounds) {
  requirePositive(resolution_m, "map_resolution_m");
  robot_.validate();
  for (int a = 0; a < 3; ++a) {
    requireFinite(bounds.min[a], "bounds.min");
    requireFinite(bounds.max[a], "bounds.max");
    if (!(bounds.min[a] < bounds.max[a])) {
      throw ConfigError("bounds", "expected min < max on every axis");
    }
  }
  grid_.lattice = VoxelLattice(resolution_m);
  grid_.range = VoxelBlockRange::covering(grid_.lattice, bounds);
  grid_.occupied.assign(static_cast<std::size_t>(grid_.range.count()), 0);
  const TriangleMesh& mesh = scene.staticMesh();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto tri = mesh.triangle(t);
    Aabb tb;
    for (const Vec3& v : tri) tb.extend(v);
    const IndexBox box = clip(voxelsNear(grid_.lattice, tb.min, tb.max), grid_.range);
    if (box.empty()) continue;
    forEach(box, [&](const VoxelIndex& i) {
      auto& cell = grid_.occupied[static_cast<std::size_t>(grid_.range.linear(i))];
      if (cell) return;
      if (triangleIntersectsBox(tri[0], tri[1], tri[2], grid_.lattice.voxelBox(i))) cell = 1;
    });
  }
}

ObservableSet GroundTruth::observableSet(const Vec3& start_m) const {
  const VoxelLattice& lattice = grid_.lattice;
  const VoxelBlockRange& range = grid_.range;
  const auto n = static_cast<std::size_t>(range.count());
  if (!bounds_.contains(start_m)) {
    throw ConfigError("start", "the start position lies outside the bounds");
  }
  if (collidesStatic(start_m)) {
    throw ConfigError("start", "the robot box at the start intersects the static geometry");
  }

  // blocked[i]: the robot box centred on voxel i's centre touches a static triangle.
  std::vector<std::uint8_t> blocked(n, 0);
  const Vec3 half = 0.5 * robot_.size_m;
  const TriangleMesh& mesh = scene_.staticMesh();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto tri = mesh.triangle(t);
    Aabb tb;
    for (const Vec3& v : tri) tb.extend(v);
    const IndexBox box = clip(voxelsNear(lattice, tb.min - half, tb.max + half), range);
    if (box.empty()) continue;
    forEach(box, [&](const VoxelIndex& i) {
      auto& cell = blocked[static_cast<std::size_t>(range.linear(i))];
      if (cell) return;
      if (triangleIntersectsBox(tri[0], tri[1], tri[2], robotBox(lattice.center(i)))) cell = 1;
    });
  }
  auto traversable = [&](const VoxelIndex& i) {
    return range.contains(i) && !blocked[static_cast<std::size_t>(range.linear(i))] &&
           bounds_.contains(lattice.center(i));
  };
  // A step between face neighbours sweeps the union of the two boxes exactly when the robot is at
  // least one voxel long on every axis; otherwise test the swept box itself.
  const bool check_sweep = (robot_.size_m.array() < lattice.resolution()).any();

  std::vector<std::uint8_t> reached(n, 0);
  std::deque<VoxelIndex> queue;
  auto seed = [&](const VoxelIndex& i) {
    reached[static_cast<std::size_t>(range.linear(i))] = 1;
    queue.push_back(i);
  };
  const VoxelIndex s = lattice.indexOf(start_m);
  if (traversable(s)) {
    seed(s);
  } else {
    const Aabb at_start = robotBox(start_m);
    forEach(IndexBox{s - VoxelIndex::Ones(), s + VoxelIndex::Ones()}, [&](const VoxelIndex& i) {
      if (i == s || !traversable(i)) return;
      Aabb hull = at_start;
      hull.extend(robotBox(lattice.center(i)));
      if (!scene_.staticIntersects(hull)) seed(i);
    });
  }
  if (queue.empty()) {
    throw ConfigError("start",
                      "the robot box fits at the start but cannot reach any voxel centre nearby");
  }
  while (!queue.empty()) {
    const VoxelIndex c = queue.front();
    queue.pop_front();
    for (int a = 0; a < 3; ++a) {
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        VoxelIndex nb = c;
        nb[a] += sgn;
        if (!traversable(nb)) continue;
        auto& r = reached[static_cast<std::size_t>(range.linear(nb))];
        if (r) continue;
        if (check_sweep) {
          Aabb swept = robotBox(lattice.center(c));
          swept.extend(robotBox(lattice.center(nb)));
          if (scene_.staticIntersects(swept)) continue;
        }
        r = 1;
        queue.push_back(nb);
      }
    }
  }

  ObservableSet out;
  out.start_m = start_m;
  out.lattice = lattice;
  out.range = range;
  out.member.assign(n, 0);
  // Free voxels the robot box covers (positive volume) at the reached centres.
  for (std::size_t k = 0; k < n; ++k) {
    if (!reached[k]) continue;
    const VoxelIndex c = range.fromLinear(static_cast<std::int64_t>(k));
    const VoxelBlockRange cov = VoxelBlockRange::covering(lattice, robotBox(lattice.center(c)));
    const IndexBox box = clip(IndexBox{cov.min, cov.min + cov.dims - VoxelIndex::Ones()}, range);
    forEach(box, [&](const VoxelIndex& i) {
      const auto li = static_cast<std::size_t>(range.linear(i));
      if (!grid_.occupied[li]) out.member[li] = 1;
    });
  }
  // Occupied voxels 26-adjacent to a free member.
  std::vector<std::uint8_t> free_member = out.member;
  for (std::size_t k = 0; k < n; ++k) {
    if (!free_member[k]) continue;
    const VoxelIndex c = range.fromLinear(static_cast<std::int64_t>(k));
    forEach(clip(IndexBox{c - VoxelIndex::Ones(), c + VoxelIndex::Ones()}, range),
            [&](const VoxelIndex& i) {
              const auto li = static_cast<std::size_t>(range.linear(i));
              if (grid_.occupied[li]) out.member[li] = 1;
            });
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!out.member[k]) continue;
    out.voxels.push_back(range.fromLinear(static_cast<std::int64_t>(k)));
    if (grid_.occupied[k]) {
      ++out.occupied_count;
    } else {
      ++out.free_count;
    }
  }
  return out;
}

bool GroundTruth::collidesStatic(const Vec3& p) const {
  return scene_.staticIntersects(robotBox(p));
}

bool GroundTruth::collidesWalker(const Vec3& p, const std::vector<Walker>& walkers) const {
  const Aabb body = robotBox(p);
  return std::any_of(walkers.begin(), walkers.end(),
                     [&](const Walker& w) { return body.intersects(w.box()); });
}

double GroundTruth::staticClearance(const Vec3& p, double max_m) const {
  return scene_.distanceToStatic(robotBox(p), max_m);
}

double GroundTruth::walkerClearance(const Vec3& p, const std::vector<Walker>& walkers) const {
  const Aabb body = robotBox(p);
  double best = std::numeric_limits<double>::infinity();
  for (const Walker& w : walkers) best = std::min(best, body.distance(w.box()));
  return best;
}

}  // namespace dep
