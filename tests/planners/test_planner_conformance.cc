// Conformance suite every built-in planner passes (DEP now, the baselines as they arrive):
// typed statuses, trajectories that start at the robot and fly only known-free space, stable
// behaviour after clear() + setup(), determinism, prompt return when told to stop, an in-flight
// completion check that neither ends a fresh run nor changes its plan, and ConfigError for
// unknown parameters. The Oracle is not in it: it flies the true free space, not
// the known one, and needs a ground-truth view; test_oracle_planner.cc covers it.

#include <gtest/gtest.h>

#include "../planning/planning_maps.h"
#include "dep/core/config_error.h"
#include "dep/map/esdf.h"
#include "dep/planners/builtin_planners.h"
#include "dep/planning/collision_checker.h"

namespace dep {
namespace {

struct Fixture {
  Aabb bounds{Vec3(0, 0, 0), Vec3(10, 8, 3)};
  OccupancyMap map{OccupancyMapParams{}, bounds};
  std::unique_ptr<Esdf> esdf;
  std::unique_ptr<CollisionChecker> collision;
  Rng rng{5};
  PlanningContext context;
  Fixture() {
    Rng boxes(9);
    std::vector<char> truth = test::hallTruth(map, 4, boxes);
    test::clearAround(map, truth, {start()}, 1.2);
    test::revealAround(map, truth, {start()}, 3.0);
    esdf = std::make_unique<Esdf>(map);
    esdf->recompute(map);
    collision =
        std::make_unique<CollisionChecker>(map, RobotParams{}, CollisionParams{}, esdf.get());
    context.map = &map;
    context.esdf = esdf.get();
    context.collision = collision.get();
    context.rng = &rng;
    context.bounds = bounds;
  }
  static Vec3 start() { return {4, 4, 1.3}; }
  static PlanningRequest request() {
    PlanningRequest r;
    r.current = {start(), 0.0};
    return r;
  }
};

PlannerRegistry builtins() {
  PlannerRegistry r;
  registerBuiltinPlanners(r);
  return r;
}

class PlannerConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(PlannerConformance, TrajectoryStartsAtRobotAndStaysInKnownFreeSpace) {
  Fixture f;
  auto planner = builtins().create(GetParam(), {});
  EXPECT_EQ(planner->name(), GetParam());
  planner->setup(f.context);
  const PlanningResult r = planner->plan(Fixture::request(), {});
  ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << toString(r.status) << ": " << r.message;
  const auto& w = r.trajectory.waypoints;
  ASSERT_GE(w.size(), 2u);
  EXPECT_LT((w.front().position_m - Fixture::start()).norm(), 1e-9);
  for (std::size_t i = 1; i < w.size(); ++i) {
    EXPECT_TRUE(f.bounds.contains(w[i].position_m));
    EXPECT_TRUE(std::isfinite(w[i].yaw_rad));
    if (i >= 2) {
      EXPECT_TRUE(f.collision->segmentFree(w[i - 1].position_m, w[i].position_m)) << i;
    }
  }
  EXPECT_TRUE(f.collision->isFree(w.back().position_m));
  EXPECT_GT(r.trajectory.expected_time_s, 0.0);
  PlannerData data;
  planner->plannerData(data);
  for (const auto& [a, b] : data.edges) {
    EXPECT_LT(a, data.nodes.size());
    EXPECT_LT(b, data.nodes.size());
  }
  for (std::size_t c : data.candidates) EXPECT_LT(c, data.nodes.size());
}

TEST_P(PlannerConformance, DeterministicAndRepeatableAfterClear) {
  std::vector<Pose> first;
  for (int run = 0; run < 2; ++run) {
    Fixture f;
    auto planner = builtins().create(GetParam(), {});
    planner->setup(f.context);
    const PlanningResult r = planner->plan(Fixture::request(), {});
    ASSERT_EQ(r.status, PlanningStatus::kTrajectory);
    if (run == 0) {
      first = r.trajectory.waypoints;
    } else {
      ASSERT_EQ(r.trajectory.waypoints.size(), first.size());
      for (std::size_t i = 0; i < first.size(); ++i) {
        EXPECT_EQ(r.trajectory.waypoints[i].position_m, first[i].position_m);
        EXPECT_EQ(r.trajectory.waypoints[i].yaw_rad, first[i].yaw_rad);
      }
    }
    planner->clear();
    f.rng = Rng(5);
    planner->setup(f.context);
    const PlanningResult again = planner->plan(Fixture::request(), {});
    ASSERT_EQ(again.status, PlanningStatus::kTrajectory);
    ASSERT_EQ(again.trajectory.waypoints.size(), first.size());
  }
}

TEST_P(PlannerConformance, APlannerThatDrawsNothingAtRandomPlansTheSameWithoutAnRng) {
  // The session gives such a planner no Rng, and bench copies its runs across seeds: its plan
  // must not need one, nor depend on the seed of one it is given.
  if (builtins().create(GetParam(), {})->specs().draws_random) {
    GTEST_SKIP() << GetParam() << " draws from its Rng";
  }
  std::vector<Pose> plans[3];
  for (int k = 0; k < 3; ++k) {
    Fixture f;
    Rng other(1234);
    f.context.rng = k == 0 ? nullptr : (k == 1 ? &f.rng : &other);
    auto planner = builtins().create(GetParam(), {});
    planner->setup(f.context);
    const PlanningResult r = planner->plan(Fixture::request(), {});
    ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
    plans[k] = r.trajectory.waypoints;
  }
  for (int k = 1; k < 3; ++k) {
    ASSERT_EQ(plans[k].size(), plans[0].size());
    for (std::size_t i = 0; i < plans[0].size(); ++i) {
      EXPECT_EQ(plans[k][i].position_m, plans[0][i].position_m);
      EXPECT_EQ(plans[k][i].yaw_rad, plans[0][i].yaw_rad);
    }
  }
}

TEST_P(PlannerConformance, ReturnsWhenToldToStop) {
  Fixture f;
  auto planner = builtins().create(GetParam(), {});
  planner->setup(f.context);
  const PlanningResult r =
      planner->plan(Fixture::request(), TerminationCondition([] { return true; }));
  // Any typed status is acceptable; it must come back (this test would hang otherwise).
  EXPECT_FALSE(std::string(toString(r.status)).empty());
}

TEST_P(PlannerConformance, TheInFlightCheckDoesNotEndAFreshRunNorChangeItsPlan) {
  // Most of the hall is unknown: no planner may call it complete, and asking must not change
  // the plan that follows.
  std::vector<Pose> plain;
  for (const bool ask : {false, true}) {
    Fixture f;
    auto planner = builtins().create(GetParam(), {});
    planner->setup(f.context);
    if (ask) {
      const PlanningResult c = planner->checkComplete(Fixture::request());
      EXPECT_NE(c.status, PlanningStatus::kComplete) << c.message;
    }
    const PlanningResult r = planner->plan(Fixture::request(), {});
    ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
    if (!ask) {
      plain = r.trajectory.waypoints;
      continue;
    }
    ASSERT_EQ(r.trajectory.waypoints.size(), plain.size());
    for (std::size_t i = 0; i < plain.size(); ++i) {
      EXPECT_EQ(r.trajectory.waypoints[i].position_m, plain[i].position_m) << i;
    }
  }
}

TEST_P(PlannerConformance, UnknownParameterIsAConfigError) {
  ParamSet p;
  p.set("no_such_parameter", "1", "test.yaml:1");
  EXPECT_THROW((void)builtins().create(GetParam(), p), ConfigError);
}

INSTANTIATE_TEST_SUITE_P(Builtin, PlannerConformance,
                         ::testing::Values("dep", "frontier", "rhnbv", "aep"),
                         [](const auto& param_info) { return param_info.param; });

}  // namespace
}  // namespace dep
