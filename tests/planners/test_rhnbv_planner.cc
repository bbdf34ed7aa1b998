// The RH-NBV baseline's rules on hand-made maps: the first edge of the best branch, the
// extension range and overshoot, the branch kept for the next tree, the end when no node has
// gain, and people in the way.

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "../planning/scripted_obstacles.h"
#include "dep/core/config_error.h"
#include "dep/planners/rhnbv/rhnbv_planner.h"
#include "room_map.h"

namespace dep {
namespace {

using test::RoomMap;

const Vec3 kStart{6.0, 2.5, 1.4};  // 2.1 m from the east opening (x = 8.1)

TEST(RhNbvPlanner, FliesOneEdgeTowardsTheUnknown) {
  int east = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    RoomMap m;
    m.rng = Rng(seed);
    RhNbvPlanner planner;
    planner.setup(m.context);
    const PlanningResult r = planner.plan(RoomMap::at(kStart), {});
    ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
    const auto& w = r.trajectory.waypoints;
    ASSERT_EQ(w.size(), 2u);  // receding horizon: the first edge only
    const Vec3 d = w[1].position_m - w[0].position_m;
    EXPECT_LE(d.norm(), 1.0 + 1e-9);
    // The edge extended by the 0.5 m overshoot is free for the robot box.
    EXPECT_TRUE(m.collision->segmentFree(w[0].position_m, w[1].position_m + 0.5 * d.normalized()));
    east += d.x() > 0.0 ? 1 : 0;
  }
  // Only the east opening holds unknown space the camera can see (1.5 m gain range).
  EXPECT_GE(east, 8);
}

TEST(RhNbvPlanner, TheRestOfTheBestBranchSeedsTheNextTree) {
  RoomMap m;
  RhNbvPlanner planner;
  planner.setup(m.context);
  const PlanningResult first = planner.plan(RoomMap::at(kStart), {});
  ASSERT_EQ(first.status, PlanningStatus::kTrajectory);
  PlannerData tree;
  planner.plannerData(tree);
  // The best node (highest accumulated gain) and its branch, root side first.
  std::size_t best = 0;
  for (std::size_t i = 1; i < tree.nodes.size(); ++i) {
    if (tree.nodes[i].gain > tree.nodes[best].gain) best = i;
  }
  std::map<std::size_t, std::size_t> parent;
  for (const auto& [a, b] : tree.edges) parent[b] = a;
  std::vector<Vec3> branch;
  for (std::size_t k = best; parent.count(k) != 0; k = parent[k]) {
    branch.insert(branch.begin(), tree.nodes[k].position_m);
  }
  ASSERT_FALSE(branch.empty());
  EXPECT_LT((branch.front() - first.trajectory.waypoints[1].position_m).norm(), 1e-9);
  const PlanningResult second = planner.plan(RoomMap::at(branch.front(), 10.0), {});
  ASSERT_EQ(second.status, PlanningStatus::kTrajectory);
  PlannerData next;
  planner.plannerData(next);
  for (std::size_t i = 1; i < branch.size(); ++i) {
    bool found = false;
    for (const auto& n : next.nodes) found = found || (n.position_m - branch[i]).norm() < 1e-9;
    EXPECT_TRUE(found) << "kept node " << i << " at " << branch[i].transpose();
  }
}

TEST(RhNbvPlanner, NoGainWithinTheCutoffIsComplete) {
  RoomMap closed(0.0);  // the unknown beyond the walls is out of sight
  RhNbvPlanner planner;
  planner.setup(closed.context);
  const PlanningResult r = planner.plan(RoomMap::at(kStart), {});
  EXPECT_EQ(r.status, PlanningStatus::kComplete) << r.message;
  PlannerData tree;
  planner.plannerData(tree);
  EXPECT_EQ(tree.nodes.size(), 1u + 201u);  // the root and cutoff + 1 nodes
}

TEST(RhNbvPlanner, APersonAcrossTheWayGivesNoSafePath) {
  RoomMap m;
  // A full-height person across the room between the robot and the opening.
  test::ScriptedObstacles people({test::walkerTrack(1, {7.3, 2.5, 1.4}, Vec3::Zero())});
  people.list[0].half_extent_m = Vec3(0.3, 1.6, 1.4);
  m.context.obstacles = &people;
  RhNbvPlanner planner;
  planner.setup(m.context);
  EXPECT_EQ(planner.plan(RoomMap::at(kStart), {}).status, PlanningStatus::kNoSafePath);
}

TEST(RhNbvPlanner, ParametersAreValidated) {
  ParamSet p;
  p.set("cutoff_iterations", "10", "test.yaml:1");
  try {
    (void)RhNbvParams::fromParams(p);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rhnbv.cutoff_iterations"), std::string::npos) << e.what();
  }
  RhNbvParams q;
  q.gain_range_m = 2.5;
  EXPECT_DOUBLE_EQ(RhNbvParams::fromParams(q.toParams()).gain_range_m, 2.5);
}

}  // namespace
}  // namespace dep
