// The frontier baseline's rules on hand-made maps with known answers: the nearest frontier by
// path length (not straight-line distance), unreachable and small frontiers, the look-around,
// tracked people on the way, and the end when nothing is left.

#include <gtest/gtest.h>

#include <cmath>

#include "../planning/scripted_obstacles.h"
#include "dep/core/config_error.h"
#include "dep/map/occupancy_map.h"
#include "dep/planners/frontier/frontier_planner.h"
#include "dep/planning/collision_checker.h"
#include "room_map.h"

namespace dep {
namespace {

using test::RoomMap;

const Vec3 kStart{3.6, 2.5, 1.4};  // just east of the partition: 2.5 m from the west opening

TEST(FrontierPlanner, GoesToTheNearestFrontierByPathNotByStraightLine) {
  RoomMap m;
  FrontierPlanner planner;
  planner.setup(m.context);
  const PlanningResult r = planner.plan(RoomMap::at(kStart), {});
  ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
  // The west opening is 2.6 m away in a straight line, behind the partition (no path); the east
  // one is 4.4 m away by a free path. The goal is a viewpoint of the east opening.
  const Vec3 goal = r.trajectory.waypoints.back().position_m;
  EXPECT_GT(goal.x(), 6.8) << goal.transpose();
  EXPECT_LE(goal.x(), 7.9);
  EXPECT_NEAR(goal.y(), 2.5, 1.0);
  // It ends facing the opening (east), after a full turn in four quarter turns.
  const auto& w = r.trajectory.waypoints;
  ASSERT_GE(w.size(), 6u);
  for (std::size_t k = w.size() - 4; k < w.size(); ++k) {
    EXPECT_LT((w[k].position_m - w[k - 1].position_m).norm(), 1e-12);
    EXPECT_NEAR(std::abs(wrapAngle(w[k].yaw_rad - w[k - 1].yaw_rad)), 0.5 * M_PI, 1e-9);
  }
  EXPECT_NEAR(wrapAngle(w[w.size() - 5].yaw_rad), 0.0, 0.35);
  // Every segment is free for the planning box.
  for (std::size_t k = 1; k < w.size(); ++k) {
    EXPECT_TRUE(m.collision->segmentFree(w[k - 1].position_m, w[k].position_m)) << k;
  }
}

TEST(FrontierPlanner, WithoutLookAroundTheTrajectoryEndsAtTheViewpoint) {
  RoomMap m;
  FrontierParams p;
  p.look_around = false;
  FrontierPlanner planner(p);
  planner.setup(m.context);
  const PlanningResult r = planner.plan(RoomMap::at(kStart), {});
  ASSERT_EQ(r.status, PlanningStatus::kTrajectory);
  const auto& w = r.trajectory.waypoints;
  EXPECT_GT((w.back().position_m - w[w.size() - 2].position_m).norm(), 1e-3);
}

// True if the trajectory ends with a turn in place (its last four poses at one position).
bool endsWithATurn(const PlanningResult& r) {
  const auto& w = r.trajectory.waypoints;
  if (w.size() < 5) return false;
  for (std::size_t k = w.size() - 4; k < w.size(); ++k) {
    if ((w[k].position_m - w[k - 1].position_m).norm() > 1e-12) return false;
  }
  return true;
}

TEST(FrontierPlanner, NoSecondTurnWithinTheSpacingOfTheLast) {
  // Planned twice from the same place (the first trajectory was cut short), the same goal comes
  // back: the second time it has no turn, unless the spacing is 0.
  for (const double spacing : {1.0, 0.0}) {
    RoomMap m;
    FrontierParams p;
    p.look_around_spacing_m = spacing;
    FrontierPlanner planner(p);
    planner.setup(m.context);
    const PlanningResult a = planner.plan(RoomMap::at(kStart), {});
    const PlanningResult b = planner.plan(RoomMap::at(kStart, 5.0), {});
    ASSERT_EQ(a.status, PlanningStatus::kTrajectory);
    ASSERT_EQ(b.status, PlanningStatus::kTrajectory);
    EXPECT_LT((a.trajectory.waypoints.back().position_m - b.trajectory.waypoints.back().position_m)
                  .norm(),
              1e-9);
    EXPECT_TRUE(endsWithATurn(a));
    EXPECT_EQ(endsWithATurn(b), spacing == 0.0) << spacing;
  }
}

TEST(FrontierPlanner, UnreachableAndSmallFrontiersEndTheExploration) {
  // East opening closed: only the cut-off west one is left.
  RoomMap closed(0.0);
  FrontierPlanner a;
  a.setup(closed.context);
  const PlanningResult r = a.plan(RoomMap::at(kStart), {});
  EXPECT_EQ(r.status, PlanningStatus::kComplete) << r.message;
  // An east opening of one voxel row (0.2 m high, 5 voxels of frontier) is kept at the default
  // minimum of 5 and dropped at 6.
  RoomMap small(0.2);
  FrontierPlanner keep;
  keep.setup(small.context);
  EXPECT_EQ(keep.plan(RoomMap::at(kStart), {}).status, PlanningStatus::kTrajectory);
  FrontierParams p;
  p.min_cluster_voxels = 6;
  FrontierPlanner drop(p);
  drop.setup(small.context);
  EXPECT_EQ(drop.plan(RoomMap::at(kStart), {}).status, PlanningStatus::kComplete);
}

TEST(FrontierPlanner, AFrontierLeftUnresolvedAfterTheLookAroundIsNotVisitedAgain) {
  RoomMap m;
  FrontierPlanner planner;
  planner.setup(m.context);
  const PlanningResult first = planner.plan(RoomMap::at(kStart), {});
  ASSERT_EQ(first.status, PlanningStatus::kTrajectory);
  // The robot flew there and turned, and the map did not change (nothing could be seen): the
  // east opening is settled, and the only other frontier is unreachable.
  const Vec3 goal = first.trajectory.waypoints.back().position_m;
  const PlanningResult second = planner.plan(RoomMap::at(goal, 30.0), {});
  EXPECT_EQ(second.status, PlanningStatus::kComplete) << second.message;
}

TEST(FrontierPlanner, APersonOnTheWayIsAvoidedOrTheAnswerIsNoSafePath) {
  RoomMap m;
  // A person standing in the room's east half, across the whole free width between the robot
  // and the east opening (a 3 m wide "person" so no path passes by).
  test::ScriptedObstacles people({test::walkerTrack(1, {5.5, 2.5, 0.9}, Vec3::Zero())});
  people.list[0].half_extent_m = Vec3(0.3, 1.6, 0.9);
  m.context.obstacles = &people;
  FrontierPlanner planner;
  planner.setup(m.context);
  const PlanningResult r = planner.plan(RoomMap::at(kStart), {});
  EXPECT_EQ(r.status, PlanningStatus::kNoSafePath) << r.message;
  // Without the person the same request gives a trajectory (see the first test).
  people.list.clear();
  EXPECT_EQ(planner.plan(RoomMap::at(kStart), {}).status, PlanningStatus::kTrajectory);
}

TEST(FrontierPlanner, ParametersAreValidatedAndRoundTrip) {
  ParamSet bad;
  bad.set("view_distance_m", "-1", "test.yaml:3");
  try {
    (void)FrontierParams::fromParams(bad);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("frontier.view_distance_m"), std::string::npos)
        << e.what();
  }
  FrontierParams p;
  p.min_cluster_voxels = 9;
  p.look_around = false;
  const FrontierParams back = FrontierParams::fromParams(p.toParams());
  EXPECT_EQ(back.min_cluster_voxels, 9);
  EXPECT_FALSE(back.look_around);
}

}  // namespace
}  // namespace dep
