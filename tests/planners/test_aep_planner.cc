// The AEP baseline's rules on hand-made maps: the local stage's first edge and best-sector yaw,
// the Gaussian process taking over from ray casting, the frontier stage's goals, its end, and
// people in the way.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "../planning/scripted_obstacles.h"
#include "dep/core/config_error.h"
#include "dep/planners/aep/aep_planner.h"
#include "room_map.h"

namespace dep {
namespace {

using test::RoomMap;

const Vec3 kStart{6.0, 2.5, 1.4};  // 2.1 m from the east opening (x = 8.1)

double stat(const PlanningResult& r, const std::string& name) {
  for (const auto& [k, v] : r.stats) {
    if (k == name) return v;
  }
  return std::nan("");
}

TEST(AepPlanner, LocalStageFliesOneEdgeFacingTheUnknown) {
  int facing = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    RoomMap m;
    m.rng = Rng(seed);
    // The test room's opening shows less than the default 25 m^3 to any tree.
    AepParams p;
    p.zero_gain = 2.0;
    AepPlanner planner(p);
    planner.setup(m.context);
    const PlanningResult r = planner.plan(RoomMap::at(kStart), {});
    ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
    EXPECT_EQ(stat(r, "stage_local"), 1.0);
    const auto& w = r.trajectory.waypoints;
    ASSERT_EQ(w.size(), 2u);
    EXPECT_LE((w[1].position_m - w[0].position_m).norm(), 1.0 + 1e-9);
    EXPECT_TRUE(m.collision->segmentFree(w[0].position_m, w[1].position_m));
    // The node's yaw is its best sector's: towards the opening, east.
    facing += std::abs(wrapAngle(w[1].yaw_rad)) < 0.6 ? 1 : 0;
  }
  EXPECT_GE(facing, 8);
}

TEST(AepPlanner, TheGaussianProcessReplacesRayCastingWhereCachedNodesAreDense) {
  RoomMap m;
  AepParams p;
  p.zero_gain = 2.0;
  AepPlanner planner(p);
  planner.setup(m.context);
  const PlanningResult first = planner.plan(RoomMap::at(kStart), {});
  ASSERT_EQ(first.status, PlanningStatus::kTrajectory);
  const double casts = stat(first, "gain_casts");
  const PlanningResult again = planner.plan(RoomMap::at(kStart, 1.0), {});
  ASSERT_EQ(again.status, PlanningStatus::kTrajectory);
  // The second tree grows among the first one's cached nodes: some gains are predicted, and
  // fewer new casts are needed than nodes grown.
  EXPECT_GT(stat(again, "gp_predictions"), 0.0);
  EXPECT_LT(stat(again, "gain_casts") - casts, stat(again, "tree_nodes"));
}

TEST(AepPlanner, FrontierStageVisitsCachedNodesUntilNoneHasGain) {
  RoomMap m;
  AepParams p;
  p.zero_gain = 1e9;  // the local stage never suffices: every plan goes to the frontiers
  AepPlanner planner(p);
  planner.setup(m.context);
  std::set<std::pair<long, long>> goals;
  PlanningStatus last = PlanningStatus::kTrajectory;
  int calls = 0;
  for (; calls < 200 && last == PlanningStatus::kTrajectory; ++calls) {
    const PlanningResult r = planner.plan(RoomMap::at(kStart, 10.0 * calls), {});
    last = r.status;
    if (r.status != PlanningStatus::kTrajectory) break;
    EXPECT_EQ(stat(r, "stage_local"), 0.0);
    const auto& w = r.trajectory.waypoints;
    for (std::size_t k = 1; k < w.size(); ++k) {
      EXPECT_TRUE(m.collision->segmentFree(w[k - 1].position_m, w[k].position_m)) << k;
    }
    // Every goal is a different cached node.
    const Vec3 g = w.back().position_m;
    EXPECT_TRUE(goals.insert({std::lround(g.x() * 1e6), std::lround(g.y() * 1e6)}).second);
  }
  EXPECT_GT(goals.size(), 0u);
  EXPECT_EQ(last, PlanningStatus::kComplete);
}

TEST(AepPlanner, TrajectoriesKeepOutOfAPersonsWayOrTheAnswerIsNoSafePath) {
  RoomMap m;
  // A full-height person across the room between the robot and the opening.
  test::ScriptedObstacles people({test::walkerTrack(1, {7.3, 2.5, 1.4}, Vec3::Zero())});
  people.list[0].half_extent_m = Vec3(0.3, 1.6, 1.4);
  m.context.obstacles = &people;
  AepParams p;
  p.zero_gain = 2.0;
  AepPlanner planner(p);
  planner.setup(m.context);
  const PlanningResult r = planner.plan(RoomMap::at(kStart), {});
  ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
  // Nodes short of the person see the opening too (4 m gain range); the edge flown keeps the
  // robot box (0.3 m) and the threat margin (0.3 m) off the person's face at x = 7.0.
  EXPECT_LT(r.trajectory.waypoints.back().position_m.x(), 7.0 - 0.6);
  // A person already within the margin threatens every motion.
  people.list[0].position_m.x() = 6.5;
  EXPECT_EQ(planner.plan(RoomMap::at(kStart, 1.0), {}).status, PlanningStatus::kNoSafePath);
}

TEST(AepPlanner, ParametersAreValidated) {
  ParamSet p;
  p.set("gp_length_m", "0", "test.yaml:2");
  try {
    (void)AepParams::fromParams(p);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("aep.gp_length_m"), std::string::npos) << e.what();
  }
  AepParams q;
  q.frontier_gain = 7.5;
  EXPECT_DOUBLE_EQ(AepParams::fromParams(q.toParams()).frontier_gain, 7.5);
}

}  // namespace
}  // namespace dep
