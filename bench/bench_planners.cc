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
#include "scripted_obstacles.h"

namespace dep {
namespace {

struct Hall {
  const Vec3 start{6, 8, 1.2};
  Aabb bounds{Vec3(0, 0, 0), Vec3(24, 16, 3)};
  OccupancyMap map{OccupancyMapParams{}, bounds};
  std::unique_ptr<Esdf> esdf;
  std::unique_ptr<CollisionChecker> collision;
  Rng rng{7};
  test::ScriptedObstacles obstacles{{}, 0.5};  // boxes grow like the tracker's
  PlanningContext context;

  Hall() {
    Rng boxes(3);
    std::vector<char> truth = test::hallTruth(map, 20, boxes);
    test::clearAround(map, truth, {start}, 1.0);  // keep the start clear of the random boxes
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

// Sets the planner up in `hall` and runs its first iteration; false (benchmark skipped) if that
// gives no trajectory.
bool firstPlan(benchmark::State& state, Hall& hall, DepPlanner& planner) {
  planner.setup(hall.context);
  if (planner.plan(hall.request(), {}).status == PlanningStatus::kTrajectory) return true;
  state.SkipWithError("no first trajectory");
  return false;
}

void BM_DepNextPlan(benchmark::State& state) {
  Hall hall;
  DepPlanner planner;
  if (!firstPlan(state, hall, planner)) return;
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
  if (!firstPlan(state, hall, planner)) return;
  hall.obstacles.list = {
      test::walkerTrack(1, hall.start + Vec3(2.5, 0.0, -0.3), Vec3(-0.9, 0.0, 0.0))};
  for (auto _ : state) {
    const PlanningResult r = planner.plan(hall.request(true), {});
    benchmark::DoNotOptimize(r.trajectory.waypoints.data());
  }
  state.counters["nodes"] = static_cast<double>(planner.roadmap().nodeCount());
}
BENCHMARK(BM_DepReplan)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dep
