#pragma once
// Scenes for test_trajectory_optimizer and bench_optimizer: a map with its ESDF and collision
// checker built from occupied boxes or from a random hall (planning_maps.h), and DEP-like paths
// (roadmap-length segments with a wandering heading) drawn through known free space.

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/core/rng.h"
#include "dep/map/esdf.h"
#include "dep/map/occupancy_map.h"
#include "dep/planning/collision_checker.h"
#include "planning_maps.h"

namespace dep::test {

// A map, its ESDF and a collision checker of the default robot on it.
struct OptimizerScene {
  std::unique_ptr<OccupancyMap> map;
  std::unique_ptr<Esdf> esdf;
  std::unique_ptr<CollisionChecker> collision;

  // Builds the ESDF and the checker once the map's voxels are set.
  void finish(const RobotParams& robot = {}) {
    esdf = std::make_unique<Esdf>(*map);
    collision = std::make_unique<CollisionChecker>(*map, robot, CollisionParams{}, esdf.get());
  }
};

// Every voxel of `bounds` free except those whose centre lies in one of `obstacles` (occupied).
inline OptimizerScene boxScene(const Aabb& bounds, const std::vector<Aabb>& obstacles) {
  OptimizerScene s;
  s.map = std::make_unique<OccupancyMap>(OccupancyMapParams{}, bounds);
  const VoxelBlockRange& r = s.map->range();
  for (std::int64_t k = 0; k < r.count(); ++k) {
    const VoxelIndex i = r.fromLinear(k);
    const Vec3 c = s.map->lattice().center(i);
    bool occ = false;
    for (const Aabb& o : obstacles) occ = occ || o.contains(c);
    s.map->setState(i, occ ? VoxelState::kOccupied : VoxelState::kFree);
  }
  s.finish();
  return s;
}

// A random hall (walls, floor, ceiling, `n_boxes` boxes) known within `reveal_m` of `viewpoints`
// (everything when `viewpoints` is empty).
inline OptimizerScene hallScene(const Aabb& bounds, int n_boxes, Rng& rng,
                                const std::vector<Vec3>& viewpoints = {}, double reveal_m = 0.0) {
  OptimizerScene s;
  s.map = std::make_unique<OccupancyMap>(OccupancyMapParams{}, bounds);
  const std::vector<char> truth = hallTruth(*s.map, n_boxes, rng);
  if (viewpoints.empty()) {
    revealAround(*s.map, truth, {bounds.center()}, 1e9);
  } else {
    revealAround(*s.map, truth, viewpoints, reveal_m);
  }
  s.finish();
  return s;
}

// Appends to `path` up to `n` waypoints from a random free start: segments of 0.8-1.5 m (DEP's
// node distances), heading wandering by N(0, turn_sigma_rad) per step, elevation within
// +-max_elevation_rad,
// each segment collision-free and each new waypoint >= 0.8 m from the earlier ones. Yaws follow
// the direction of travel; the goal's yaw is random. Returns false if it could not reach n.
inline bool randomPath(const CollisionChecker& cc, Rng& rng, int n, double turn_sigma_rad,
                       std::vector<Pose>& path, double max_elevation_rad = 0.5) {
  path.clear();
  const Aabb& b = cc.bounds();
  Vec3 p;
  bool found = false;
  for (int tries = 0; tries < 2000 && !found; ++tries) {
    p = Vec3(rng.uniform(b.min.x(), b.max.x()), rng.uniform(b.min.y(), b.max.y()),
             rng.uniform(b.min.z(), b.max.z()));
    found = cc.isFree(p);
  }
  if (!found) return false;
  double heading = rng.uniform(-std::numbers::pi, std::numbers::pi);
  path.push_back({p, heading});
  while (static_cast<int>(path.size()) < n) {
    bool ok = false;
    for (int tries = 0; tries < 300 && !ok; ++tries) {
      const double h = heading + rng.normal(0.0, turn_sigma_rad);
      const double elev = rng.uniform(-max_elevation_rad, max_elevation_rad);
      const double len = rng.uniform(0.8, 1.5);
      const Vec3 d(std::cos(h) * std::cos(elev), std::sin(h) * std::cos(elev), std::sin(elev));
      const Vec3 q = p + len * d;
      bool spaced = true;
      for (const Pose& w : path) spaced = spaced && (w.position_m - q).norm() >= 0.8;
      if (spaced && cc.segmentFree(p, q)) {
        path.back().yaw_rad = std::atan2(d.y(), d.x());
        path.push_back({q, h});
        p = q;
        heading = h;
        ok = true;
      }
    }
    if (!ok) return false;
  }
  path.back().yaw_rad = rng.uniform(-std::numbers::pi, std::numbers::pi);
  return true;
}

}  // namespace dep::test
