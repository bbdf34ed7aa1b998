#pragma once
// A walled room on a hand-made map with known answers, for the baseline planners' tests.

#include <memory>

#include "dep/map/occupancy_map.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/exploration_planner.h"

namespace dep::test {

// Sets every voxel whose centre lies in [lo, hi] to `state`.
inline void fill(OccupancyMap& map, const Vec3& lo, const Vec3& hi, VoxelState state) {
  const VoxelBlockRange& r = map.range();
  for (std::int64_t k = 0; k < r.count(); ++k) {
    const VoxelIndex v = r.fromLinear(k);
    const Vec3 c = map.lattice().center(v);
    if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) {
      (void)map.setState(v, state);
    }
  }
}

// A 12 x 6 x 3 m grid, all unknown but a walled room x 1-8, y 1-4, z 0-3 that is known: free
// inside, occupied walls, floor and ceiling. A full-height partition at x = 2.9-3.1 cuts off its
// west end (x < 2.9). `east_opening` opens the east wall (x = 8) over y 2-3, z 0.8-2.0 onto the
// unknown beyond; the west end always has an opening in its west wall (x = 1) over the same span.
struct RoomMap {
  Aabb bounds{Vec3(0, 0, 0), Vec3(12, 6, 3)};
  OccupancyMap map{OccupancyMapParams{}, bounds};
  std::unique_ptr<CollisionChecker> collision;
  Rng rng{1};
  PlanningContext context;

  explicit RoomMap(double east_opening_height = 1.2) {
    fill(map, {0.9, 0.9, 0.0}, {8.1, 4.1, 3.0}, VoxelState::kOccupied);
    fill(map, {1.1, 1.1, 0.2}, {7.9, 3.9, 2.8}, VoxelState::kFree);
    fill(map, {2.9, 0.9, 0.0}, {3.1, 4.1, 3.0}, VoxelState::kOccupied);
    fill(map, {0.85, 2.0, 0.8}, {0.95, 3.0, 2.0}, VoxelState::kUnknown);
    if (east_opening_height > 0) {
      fill(map, {8.05, 2.0, 0.8}, {8.15, 3.0, 0.8 + east_opening_height}, VoxelState::kUnknown);
    }
    collision = std::make_unique<CollisionChecker>(map, RobotParams{}, CollisionParams{0.1, 0.0});
    context.map = &map;
    context.collision = collision.get();
    context.rng = &rng;
    context.bounds = bounds;
  }
  static PlanningRequest at(const Vec3& p, double time_s = 0.0) {
    PlanningRequest r;
    r.current = {p, 0.0};
    r.time_s = time_s;
    return r;
  }
};

}  // namespace dep::test
