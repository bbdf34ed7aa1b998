// The baselines' shared motion checks at the start: the camera never sees straight above or below
// a hovering robot, so its checked box holds unknown voxels there; the start rules trust the
// robot's own surroundings (unknown counts as free, occupied never does) and nothing farther.

#include <gtest/gtest.h>

#include "dep/map/occupancy_map.h"
#include "dep/planners/motion_checks.h"
#include "dep/planning/collision_checker.h"

namespace dep {
namespace {

struct Hall {
  Aabb bounds{Vec3(0, 0, 0), Vec3(6, 3, 2)};
  OccupancyMap map{OccupancyMapParams{}, bounds};
  CollisionChecker bare{map, RobotParams{}, CollisionParams{0.0, 0.0}};
  CollisionChecker margin{map, RobotParams{}, CollisionParams{0.1, 0.0}};
  PlanningContext context;
  static Vec3 start() { return {1.1, 1.5, 1.1}; }
  Hall() {
    for (std::int64_t k = 0; k < map.range().count(); ++k) {
      (void)map.setState(map.range().fromLinear(k), VoxelState::kFree);
    }
    context.map = &map;
    context.collision = &margin;
  }
  // Unknown voxels over and under p (the column a level camera at p never sees), inside even the
  // bare box at p.
  void unseenColumn(const Vec3& p) {
    for (const double dz : {-0.2, 0.2}) {
      for (const double dy : {-0.1, 0.1}) {
        (void)map.setState(map.lattice().indexOf(p + Vec3(0, dy, dz)), VoxelState::kUnknown);
      }
    }
  }
  TrajectoryProfile straightTo(const Vec3& goal) const {
    PlanningRequest r;
    r.current = {start(), 0.0};
    return flownProfile(context, MotionModelParams{}, r, travelPoses(r.current, {start(), goal}));
  }
};

TEST(MotionChecks, TheUnseenColumnOverTheStartIsTrustedAndNothingElse) {
  Hall h;
  h.unseenColumn(Hall::start());
  const Vec3 goal(3.0, 1.5, 1.1);
  ASSERT_FALSE(h.bare.isFree(Hall::start()));
  EXPECT_FALSE(profileLeavesFreeSpace(h.bare, h.straightTo(goal), Hall::start(), 0.3));
  // The same unknown voxels on the way, away from the start, are not trusted.
  h.unseenColumn(Vec3(2.1, 1.5, 1.1));
  EXPECT_TRUE(profileLeavesFreeSpace(h.bare, h.straightTo(goal), Hall::start(), 0.3));
}

TEST(MotionChecks, AnOccupiedVoxelNextToTheStartIsNeverTrusted) {
  Hall h;
  h.unseenColumn(Hall::start());
  (void)h.map.setState(h.map.lattice().indexOf(Vec3(1.3, 1.5, 1.1)), VoxelState::kOccupied);
  EXPECT_TRUE(profileLeavesFreeSpace(h.bare, h.straightTo({3.0, 1.5, 1.1}), Hall::start(), 0.3));
}

TEST(MotionChecks, StartSegmentsLeaveTheUnseenColumnWithinTheTrustedStretch) {
  Hall h;
  h.unseenColumn(Hall::start());
  // The margin box (0.3 m half width) clears the column 0.5 m out.
  EXPECT_NEAR(startTrust_m(h.margin), 0.5, 1e-12);
  const Vec3 node(2.1, 1.5, 1.1);
  ASSERT_FALSE(h.margin.segmentFree(Hall::start(), node));
  EXPECT_TRUE(startSegmentFree(h.margin, Hall::start(), node, startTrust_m(h.margin)));
  // 0.3 m of trust is not enough for the margin box: past it the box still holds the column.
  EXPECT_FALSE(startSegmentFree(h.margin, Hall::start(), node, 0.3));
  // An occupied voxel on the trusted stretch of the centre line.
  (void)h.map.setState(h.map.lattice().indexOf(Vec3(1.3, 1.5, 1.1)), VoxelState::kOccupied);
  EXPECT_FALSE(startSegmentFree(h.margin, Hall::start(), node, startTrust_m(h.margin)));
}

}  // namespace
}  // namespace dep
