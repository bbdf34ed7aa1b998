// bench_planners: DEP's plan() as the session calls it, on a 24 x 16 x 3 m hall with 20 random
// boxes whose truth is revealed within 4 m of two viewpoints (tests/planning/planning_maps.h):
// - BM_DepFirstPlan: the first iteration (the roadmap grows from nothing: local and global
//   sampling, connection, every gain, search, refinement);
// - BM_DepNextPlan: a later iteration on the same map (the roadmap is saturated: sampling fails
//   fast, only gains near the last path are re-evaluated);
// - BM_DepReplan: a replan with a person walking at the robot (no sampling, no gains; the
//   threat-aware search and, when every goal is threatened, the escape search).

#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "dep/core/rng.h"
#include "dep/map/esdf.h"
#include "dep/map/occupancy_map.h"
#include "dep/planners/dep/dep_planner.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/obstacle_predictor.h"
#include "planning_maps.h"

namespace dep {
namespace {

// Obstacles moving as scripted, boxes growing like the tracker's (0.5 m/s, at most 1 m).
class ScriptedObstacles final : public ObstaclePredictor {
 public:
  std::vector<TrackedObstacle> list;
  [[nodiscard]] const std::vector<TrackedObstacle>& obstacles() const override { return list; }
  [[nodiscard]] Aabb predictBox(const TrackedObstacle& o, double time_s) const override {
    const double dt = std::max(0.0, time_s - o.stamp_s);
    const Vec3 c = o.position_m + o.velocity_mps * dt;
    const double g = std::min(0.5 * dt, 1.0);
    const Vec3 half = o.half_extent_m + Vec3(g, g, 0.0);
    return {c - half, c + half};
  }
};

struct Hall {
  const Vec3 start{6, 8, 1.2};
  Aabb bounds{Vec3(0, 0, 0), Vec3(24, 16, 3)};
  OccupancyMap map{OccupancyMapParams{}, bounds};
  std::unique_ptr<Esdf> esdf;
  std::unique_ptr<CollisionChecker> collision;
  Rng rng{7};
  ScriptedObstacles obstacles;
  PlanningContext context;

  Hall() {
    Rng boxes(3);
    std::vector<char> truth = test::hallTruth(map, 20, boxes);
    // Keep the start clear of the random boxes.
    const VoxelBlockRange& r = map.range();
    for (std::int64_t k = 0; k < r.count(); ++k) {
      const VoxelIndex l = r.fromLinear(k) - r.min;
      const bool wall = l.x() == 0 || l.y() == 0 || l.z() == 0 || l.x() == r.dims.x() - 1 ||
                        l.y() == r.dims.y() - 1 || l.z() == r.dims.z() - 1;
      if (!wall && (map.lattice().center(r.fromLinear(k)) - start).norm() < 1.0)
        truth[static_cast<std::size_t>(k)] = 0;
    }
    test::revealAround(map, truth, {start, Vec3(12, 8, 1.5)}, 4.0);
    esdf = std::make_unique<Esdf>(map);
    esdf->recompute(map);
    CollisionParams cp;
    cp.safety_margin_m = 0.1;  // as the session's default
    collision = std::make_unique<CollisionChecker>(map, RobotParams{}, cp, esdf.get());
    context.map = &map;
    context.esdf = esdf.get();
    context.collision = collision.get();
    context.obstacles = &obstacles;
    context.rng = &rng;
    context.bounds = bounds;
  }

  [[nodiscard]] PlanningRequest request(bool replan = false) const {
    PlanningRequest r;
    r.current = {start, 0.0};
    r.replan = replan;
    return r;
  }
};

void BM_DepFirstPlan(benchmark::State& state) {
  Hall hall;
  for (auto _ : state) {
    state.PauseTiming();
    DepPlanner planner;
    hall.rng = Rng(7);
    planner.setup(hall.context);
    state.ResumeTiming();
    const PlanningResult r = planner.plan(hall.request(), {});
    if (r.status != PlanningStatus::kTrajectory) state.SkipWithError("no trajectory");
    benchmark::DoNotOptimize(r.trajectory.waypoints.data());
  }
}
BENCHMARK(BM_DepFirstPlan)->Unit(benchmark::kMillisecond);

void BM_DepNextPlan(benchmark::State& state) {
  Hall hall;
  DepPlanner planner;
  planner.setup(hall.context);
  if (planner.plan(hall.request(), {}).status != PlanningStatus::kTrajectory) {
    state.SkipWithError("no first trajectory");
    return;
  }
  for (auto _ : state) {
    const PlanningResult r = planner.plan(hall.request(), {});
    benchmark::DoNotOptimize(r.trajectory.waypoints.data());
  }
  state.counters["nodes"] = static_cast<double>(planner.roadmap().nodeCount());
}
BENCHMARK(BM_DepNextPlan)->Unit(benchmark::kMillisecond);

void BM_DepReplan(benchmark::State& state) {
  Hall hall;
  DepPlanner planner;
  planner.setup(hall.context);
  if (planner.plan(hall.request(), {}).status != PlanningStatus::kTrajectory) {
    state.SkipWithError("no first trajectory");
    return;
  }
  TrackedObstacle o;
  o.id = 1;
  o.position_m = hall.start + Vec3(2.5, 0.0, -0.3);
  o.velocity_mps = Vec3(-0.9, 0.0, 0.0);
  o.half_extent_m = Vec3(0.25, 0.25, 0.9);
  o.confirmed = true;
  hall.obstacles.list = {o};
  for (auto _ : state) {
    const PlanningResult r = planner.plan(hall.request(true), {});
    benchmark::DoNotOptimize(r.trajectory.waypoints.data());
  }
  state.counters["nodes"] = static_cast<double>(planner.roadmap().nodeCount());
}
BENCHMARK(BM_DepReplan)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dep
