// firstProfileExit against a dense oracle: the first sample whose box the checker does not call
// free, within at most 5 cm of travel after the box first touches a voxel not known free, never
// before; the window, the skip near a start that does not fit, the trusted surroundings of the
// start and the map's bounds.

#include <gtest/gtest.h>

#include "dep/map/occupancy_map.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/profile_check.h"

namespace dep {
namespace {

struct Hall {
  Aabb bounds{Vec3(0, 0, 0), Vec3(6, 3, 2)};
  OccupancyMap map{OccupancyMapParams{}, bounds};
  RobotParams robot;
  CollisionChecker bare{map, robot, CollisionParams{}};
  static Vec3 start() { return {1.1, 1.5, 1.1}; }
  Hall() {
    for (std::int64_t k = 0; k < map.range().count(); ++k)
      (void)map.setState(map.range().fromLinear(k), VoxelState::kFree);
  }
  [[nodiscard]] TrajectoryProfile straightTo(const Vec3& goal) const {
    MotionState s;
    s.position_m = start();
    return TrajectoryProfile::fromWaypoints(robot, MotionModelParams{}, s, {Pose{goal, 0.0}});
  }
  // The first profile time at which the robot box overlaps the voxel's cube (1 ms steps).
  [[nodiscard]] double firstTouch_s(const TrajectoryProfile& profile, const Vec3& voxel) const {
    const VoxelIndex v = map.lattice().indexOf(voxel);
    const Vec3 c = map.lattice().center(v);
    const Vec3 h = Vec3::Constant(0.5 * map.resolution());
    const Aabb cube{c - h, c + h};
    const Vec3 half = 0.5 * robot.size_m;
    for (double t = 0.0; t <= profile.duration_s(); t += 1e-3) {
      const Vec3 p = profile.sample(t).position_m;
      if (Aabb{p - half, p + half}.distance(cube) <= 0.0) return t;
    }
    return -1.0;
  }
};

TEST(ProfileCheck, FindsTheFirstSampleThatLeavesFreeSpace) {
  Hall h;
  const TrajectoryProfile profile = h.straightTo({4.5, 1.5, 1.1});
  EXPECT_FALSE(firstProfileExit(h.bare, profile, Hall::start(), h.robot.max_speed_mps));
  const Vec3 unknown(3.0, 1.5, 1.1);
  (void)h.map.setState(h.map.lattice().indexOf(unknown), VoxelState::kUnknown);
  const std::optional<ProfileExit> exit =
      firstProfileExit(h.bare, profile, Hall::start(), h.robot.max_speed_mps);
  ASSERT_TRUE(exit.has_value());
  EXPECT_FALSE(h.bare.isFree(exit->position_m));
  const double touch = h.firstTouch_s(profile, unknown);
  ASSERT_GT(touch, 0.0);
  EXPECT_GE(exit->time_s, touch - 1e-3);
  EXPECT_LE(exit->time_s, touch + 0.05 / h.robot.max_speed_mps + 1e-3);
}

TEST(ProfileCheck, LooksOnlyInsideItsWindow) {
  Hall h;
  const TrajectoryProfile profile = h.straightTo({4.5, 1.5, 1.1});
  const Vec3 unknown(3.0, 1.5, 1.1);
  (void)h.map.setState(h.map.lattice().indexOf(unknown), VoxelState::kUnknown);
  const double touch = h.firstTouch_s(profile, unknown);
  ProfileCheckOptions window;
  window.horizon_s = touch - 0.5;  // ends short of the voxel
  EXPECT_FALSE(firstProfileExit(h.bare, profile, Hall::start(), h.robot.max_speed_mps, window));
  window.from_s = 1.0;  // the same length of window, later: now it reaches the voxel
  ASSERT_TRUE(firstProfileExit(h.bare, profile, Hall::start(), h.robot.max_speed_mps, window));
  EXPECT_GE(firstProfileExit(h.bare, profile, Hall::start(), h.robot.max_speed_mps, window)->time_s,
            1.0);
  window.from_s = profile.duration_s() - 0.1;  // past the voxel
  window.horizon_s = 10.0;
  EXPECT_FALSE(firstProfileExit(h.bare, profile, Hall::start(), h.robot.max_speed_mps, window));
}

TEST(ProfileCheck, SkipsTheSurroundingsOfAStartThatDoesNotFit) {
  Hall h;
  const TrajectoryProfile profile = h.straightTo({4.5, 1.5, 1.1});
  // Unknown over the start, inside the box there (a level camera never sees straight up).
  (void)h.map.setState(h.map.lattice().indexOf(Hall::start() + Vec3(0, 0, 0.2)),
                       VoxelState::kUnknown);
  ASSERT_FALSE(h.bare.isFree(Hall::start()));
  EXPECT_FALSE(firstProfileExit(h.bare, profile, Hall::start(), h.robot.max_speed_mps));
  ProfileCheckOptions none;
  none.skip_near_start_m = 0.0;
  const std::optional<ProfileExit> exit =
      firstProfileExit(h.bare, profile, Hall::start(), h.robot.max_speed_mps, none);
  ASSERT_TRUE(exit.has_value());
  EXPECT_EQ(exit->time_s, 0.0);
}

TEST(ProfileCheck, TrustsUnknownNextToTheStartButNeverOccupied) {
  Hall h;
  const TrajectoryProfile profile = h.straightTo({4.5, 1.5, 1.1});
  ProfileCheckOptions trust;
  trust.trust_start_surroundings = true;
  trust.skip_near_start_m = 0.0;
  // Just ahead of the start box: within a voxel of it, so trusted when unknown.
  const VoxelIndex ahead = h.map.lattice().indexOf(Hall::start() + Vec3(0.3, 0, 0));
  (void)h.map.setState(ahead, VoxelState::kUnknown);
  ASSERT_TRUE(firstProfileExit(h.bare, profile, Hall::start(), h.robot.max_speed_mps));
  EXPECT_FALSE(firstProfileExit(h.bare, profile, Hall::start(), h.robot.max_speed_mps, trust));
  (void)h.map.setState(ahead, VoxelState::kOccupied);
  EXPECT_TRUE(firstProfileExit(h.bare, profile, Hall::start(), h.robot.max_speed_mps, trust));
  // Farther along the way the same unknown voxel is not trusted.
  (void)h.map.setState(ahead, VoxelState::kFree);
  (void)h.map.setState(h.map.lattice().indexOf(Vec3(3.0, 1.5, 1.1)), VoxelState::kUnknown);
  EXPECT_TRUE(firstProfileExit(h.bare, profile, Hall::start(), h.robot.max_speed_mps, trust));
}

TEST(ProfileCheck, LeavingTheBoundsLeavesFreeSpace) {
  Hall h;
  const TrajectoryProfile profile = h.straightTo({1.1, 1.5, 2.5});  // up through the ceiling
  ProfileCheckOptions trust;
  trust.trust_start_surroundings = true;
  const std::optional<ProfileExit> exit =
      firstProfileExit(h.bare, profile, Hall::start(), h.robot.max_speed_mps, trust);
  ASSERT_TRUE(exit.has_value());
  EXPECT_GT(exit->position_m.z() + 0.5 * h.robot.size_m.z(), 2.0 - 1e-9);
}

}  // namespace
}  // namespace dep
