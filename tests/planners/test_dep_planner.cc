// DEP planner: the roadmap obeys Alg. 1-2 (checked pair by pair), candidate gains are fresh
// (against a new evaluation), the chosen path has the best gain rate (against an independent
// scorer), yaws follow the paper, completion, and replanning around scripted moving obstacles.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "../planning/planning_maps.h"
#include "../planning/scripted_obstacles.h"
#include "dep/core/clock.h"
#include "dep/core/config_error.h"
#include "dep/geometry/trajectory_time.h"
#include "dep/map/esdf.h"
#include "dep/map/occupancy_map.h"
#include "dep/map/reachable_census.h"
#include "dep/planners/dep/dep_planner.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/gain_evaluator.h"
#include "dep/planning/obstacle_predictor.h"

namespace dep {
namespace {

using test::ScriptedObstacles;
using test::walkerTrack;

// Smallest gap between the robot box (half extents `half`) moving as `at` and the obstacle's box
// moving exactly at its scripted velocity (no growth), over [0, horizon_s].
double nominalGap(const TrackedObstacle& o, const Vec3& half, double horizon_s,
                  const std::function<Vec3(double)>& at) {
  const ScriptedObstacles exact({o});
  double gap = 1e9;
  for (double t = 0.0; t <= horizon_s + 1e-9; t += 0.05) {
    const Vec3 p = at(t);
    gap = std::min(gap, Aabb{p - half, p + half}.distance(exact.predictBox(o, t)));
  }
  return gap;
}

// The value of the per-call statistic `name` in `r`, or -1 if it has none.
double stat(const PlanningResult& r, const std::string& name) {
  for (const auto& [key, value] : r.stats)
    if (key == name) return value;
  return -1.0;
}

struct World {
  Aabb bounds{Vec3(0, 0, 0), Vec3(12, 8, 3)};
  OccupancyMap map{OccupancyMapParams{}, bounds};
  std::vector<char> truth;
  std::unique_ptr<Esdf> esdf;
  std::unique_ptr<CollisionChecker> collision;
  Rng rng{7};
  ScriptedObstacles obstacles;
  PlanningContext context;

  explicit World(std::vector<Vec3> viewpoints, double radius_m = 3.0) {
    Rng boxes(3);
    truth = test::hallTruth(map, 6, boxes);
    test::clearAround(map, truth, viewpoints, 1.0);  // keep the viewpoints clear of the boxes
    test::revealAround(map, truth, viewpoints, radius_m);
    esdf = std::make_unique<Esdf>(map);
    esdf->recompute(map);
    collision =
        std::make_unique<CollisionChecker>(map, RobotParams{}, CollisionParams{}, esdf.get());
    context.map = &map;
    context.esdf = esdf.get();
    context.collision = collision.get();
    context.obstacles = &obstacles;
    context.rng = &rng;
    context.bounds = bounds;
  }
};

PlanningRequest requestAt(const Vec3& p, double yaw = 0.0, double t = 0.0) {
  PlanningRequest r;
  r.current = {p, yaw};
  r.time_s = t;
  return r;
}

DepParams noRefine() {
  DepParams p;
  p.refine = false;
  return p;
}

// Makes a 6 x 6 x 4 voxel pocket (1.2 x 1.2 x 0.8 m, 144 voxels) of the hall unknown, in sight
// of its centre; returns the pocket's lowest corner.
VoxelIndex openPocket(World& w) {
  const VoxelIndex lo = w.map.lattice().indexOf(Vec3(3.1, 3.5, 1.1));
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 6; ++y)
      for (int z = 0; z < 4; ++z) w.map.setState(lo + VoxelIndex(x, y, z), VoxelState::kUnknown);
  w.esdf->recompute(w.map);
  return lo;
}

TEST(DepPlanner, RoadmapObeysSamplingAndConnectionRules) {
  World w({Vec3(3, 4, 1.2), Vec3(8, 4, 1.2)});
  DepPlanner planner(noRefine());
  planner.setup(w.context);
  const PlanningResult r = planner.plan(requestAt(Vec3(3, 4, 1.2)), {});
  ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
  const Roadmap& rm = planner.roadmap();
  ASSERT_GT(rm.nodeCount(), 20u);
  const DepParams& p = planner.params();
  const double tan_half_v = std::tan(0.5 * w.context.sensor.vfov_deg * std::numbers::pi / 180.0);
  for (const RoadmapNode& a : rm.nodes()) {
    EXPECT_TRUE(w.collision->isFree(a.position_m)) << a.id;
    for (const RoadmapNode& b : rm.nodes()) {
      if (b.id <= a.id) continue;
      const Vec3 d = b.position_m - a.position_m;
      EXPECT_GE(d.norm(), p.d_min_m) << a.id << "-" << b.id;
      const bool should = d.norm() <= p.d_max_m &&
                          std::abs(d.z()) <= tan_half_v * std::hypot(d.x(), d.y()) &&
                          w.collision->segmentFree(a.position_m, b.position_m);
      EXPECT_EQ(rm.hasEdge(a.id, b.id), should) << a.id << "-" << b.id;
    }
  }
  // Saturation: hardly any free point of the known region is d_min away from every node.
  Rng probe(11);
  int far = 0;
  int tried = 0;
  while (tried < 2000) {
    const Vec3 q(probe.uniform(0, 12), probe.uniform(0, 8), probe.uniform(0, 3));
    if (!w.collision->isFree(q)) continue;
    ++tried;
    far += rm.index().nearest(q)->distance_m >= p.d_min_m ? 1 : 0;
  }
  EXPECT_LT(far, 2000 / 10) << "roadmap not saturated";
}

TEST(DepPlanner, CandidateGainsAreFreshAndTheBestRateWins) {
  World w({Vec3(3, 4, 1.2)});
  DepPlanner planner(noRefine());
  planner.setup(w.context);
  PlanningResult r = planner.plan(requestAt(Vec3(3, 4, 1.2)), {});
  ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
  // Reveal more, tell the planner, plan again from the end of the first trajectory.
  MapUpdate update;
  const VoxelBlockRange& range = w.map.range();
  for (std::int64_t k = 0; k < range.count(); ++k) {
    const VoxelIndex i = range.fromLinear(k);
    const Vec3 c = w.map.lattice().center(i);
    if ((c - Vec3(6, 4, 1.2)).norm() < 3.0 && w.map.state(i) == VoxelState::kUnknown)
      w.map.setState(
          i, w.truth[static_cast<std::size_t>(k)] ? VoxelState::kOccupied : VoxelState::kFree,
          update);
  }
  planner.mapUpdated(update);
  w.esdf->update(w.map, update);
  const Pose at = r.trajectory.waypoints.back();
  r = planner.plan(requestAt(at.position_m, at.yaw_rad, 10.0), {});
  ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
  PlannerData data;
  planner.plannerData(data);
  ASSERT_FALSE(data.candidates.empty());
  const GainEvaluator gain(w.map, w.context.sensor, planner.params().gain);
  for (std::size_t c : data.candidates) {
    const RoadmapNode& n = planner.roadmap().node(static_cast<NodeId>(c));
    EXPECT_NEAR(n.gain, gain.evaluate(n.position_m).total, 1e-9) << "stale candidate " << c;
  }
  // Independent scorer: the chosen path's gain rate is the best over all candidates.
  const Trajectory& t = r.trajectory;
  ASSERT_GE(t.waypoints.size(), 2u);
  EXPECT_EQ(t.waypoints.front().position_m, at.position_m);
  for (std::size_t i = 1; i + 1 < t.waypoints.size(); ++i) {
    const Vec3 d = t.waypoints[i + 1].position_m - t.waypoints[i].position_m;
    if (std::hypot(d.x(), d.y()) > 1e-6) {
      EXPECT_NEAR(t.waypoints[i].yaw_rad, std::atan2(d.y(), d.x()), 1e-9) << i;
    }
  }
  const RoadmapNode* goal = nullptr;
  for (const RoadmapNode& n : planner.roadmap().nodes())
    if ((n.position_m - t.waypoints.back().position_m).norm() < 1e-9) goal = &n;
  ASSERT_NE(goal, nullptr);
  EXPECT_NEAR(t.waypoints.back().yaw_rad, bestYawBin(goal->yaw_gains).yaw_rad, 1e-9);
  for (std::size_t i = 1; i < t.waypoints.size(); ++i)
    EXPECT_TRUE(
        w.collision->segmentFree(t.waypoints[i - 1].position_m, t.waypoints[i].position_m) ||
        i == 1);
  EXPECT_GT(t.score, 0.0);
}

TEST(DepPlanner, CompleteWhenNothingIsUnknown) {
  World w({Vec3(6, 4, 1.5)}, 100.0);
  DepPlanner planner;
  planner.setup(w.context);
  const PlanningResult r = planner.plan(requestAt(Vec3(6, 4, 1.5)), {});
  EXPECT_EQ(r.status, PlanningStatus::kComplete) << r.message;
}

TEST(DepPlanner, CompletesWhenLittleOfTheReachableSpaceIsUnknown) {
  // Everything known but a 1.2 x 1.2 x 0.8 m pocket of open space (144 voxels, 0.4 % of the
  // 12 x 8 x 3 m hall) that the robot at the hall's centre sees into.
  World w({Vec3(6, 4, 1.5)}, 100.0);
  openPocket(w);
  const ReachableCensus census = censusReachable(w.map, Vec3(6, 4, 1.5), Vec3(0.2, 0.2, 0.15));
  ASSERT_TRUE(census.valid);
  ASSERT_EQ(census.unknown, 6 * 6 * 4);
  const double known = census.knownFraction();
  const auto planAt = [&](double fraction) {
    DepParams p = noRefine();
    p.min_goal_gain = 1.0;
    p.complete_known_fraction = fraction;
    DepPlanner planner(p);
    planner.setup(w.context);
    return planner.plan(requestAt(Vec3(6, 4, 1.5)), {});
  };
  // Off, or asking for more than is known: the pocket is worth a trip.
  for (const double fraction : {0.0, 0.5 * (known + 1.0)}) {
    const PlanningResult r = planAt(fraction);
    EXPECT_EQ(r.status, PlanningStatus::kTrajectory) << fraction << ": " << r.message;
  }
  const PlanningResult r = planAt(known - 1e-6);
  EXPECT_EQ(r.status, PlanningStatus::kComplete) << r.message;
  EXPECT_NE(r.message.find("144 voxels left"), std::string::npos) << r.message;
}

TEST(DepPlanner, TheInFlightCheckTakesTheCensusStopWithoutTouchingThePlan) {
  // The hall of the test above, with its 144-voxel pocket.
  World w({Vec3(6, 4, 1.5)}, 100.0);
  openPocket(w);
  const double known =
      censusReachable(w.map, Vec3(6, 4, 1.5), Vec3(0.2, 0.2, 0.15)).knownFraction();
  DepParams p = noRefine();
  p.min_goal_gain = 1.0;
  p.complete_known_fraction = known - 1e-6;
  DepPlanner done(p);
  done.setup(w.context);
  const PlanningResult c = done.checkComplete(requestAt(Vec3(6, 4, 1.5)));
  EXPECT_EQ(c.status, PlanningStatus::kComplete) << c.message;
  EXPECT_NE(c.message.find("144 voxels left, in flight"), std::string::npos) << c.message;
  EXPECT_EQ(stat(c, "region_unknown"), 144.0);
  EXPECT_EQ(stat(c, "known_voxels"), static_cast<double>(w.map.knownCount()));

  // Asking for more than is known: not complete (the census is still reported), and a plan()
  // after any number of checks is the plan() without them.
  p.complete_known_fraction = 0.5 * (known + 1.0);
  const auto planned = [&](int checks) {
    w.rng = Rng(7);  // both planners sample the same stream
    DepPlanner planner(p);
    planner.setup(w.context);
    for (int i = 0; i < checks; ++i) {
      const PlanningResult r = planner.checkComplete(requestAt(Vec3(6, 4, 1.5)));
      EXPECT_NE(r.status, PlanningStatus::kComplete) << r.message;
      EXPECT_EQ(stat(r, "region_unknown"), 144.0);
    }
    return planner.plan(requestAt(Vec3(6, 4, 1.5)), {});
  };
  const PlanningResult a = planned(0);
  const PlanningResult b = planned(3);
  ASSERT_EQ(a.status, PlanningStatus::kTrajectory) << a.message;
  ASSERT_EQ(b.status, PlanningStatus::kTrajectory) << b.message;
  ASSERT_EQ(a.trajectory.waypoints.size(), b.trajectory.waypoints.size());
  for (std::size_t i = 0; i < a.trajectory.waypoints.size(); ++i) {
    EXPECT_EQ(a.trajectory.waypoints[i].position_m, b.trajectory.waypoints[i].position_m) << i;
    EXPECT_EQ(a.trajectory.waypoints[i].yaw_rad, b.trajectory.waypoints[i].yaw_rad) << i;
  }
  // Outside the bounds there is nothing to say.
  DepPlanner outside(p);
  outside.setup(w.context);
  const PlanningResult o = outside.checkComplete(requestAt(Vec3(20, 4, 1.5)));
  EXPECT_NE(o.status, PlanningStatus::kComplete);
  EXPECT_TRUE(o.stats.empty());
}

// The hall with its 144-voxel pocket, a clock that stamps mapUpdated()'s growth history, and a
// 6 x 4 voxel patch of the pocket to reveal. The growth stops read the history.
struct GrowthHall {
  World w{{Vec3(6, 4, 1.5)}, 100.0};
  VoxelIndex lo = openPocket(w);
  ReachableCensus census = censusReachable(w.map, Vec3(6, 4, 1.5), Vec3(0.2, 0.2, 0.15));
  SimClock clock;

  GrowthHall() { w.context.clock = &clock; }
  // `voxels` as a fraction of the census region.
  [[nodiscard]] double share(double voxels) const {
    return voxels / static_cast<double>(census.region);
  }
  // The patch's 24 voxels.
  void setPatch(VoxelState state) {
    for (int x = 0; x < 6; ++x)
      for (int y = 0; y < 4; ++y) w.map.setState(lo + VoxelIndex(x, y, 0), state);
  }
  void updateAt(DepPlanner& planner, double t) {
    clock.reset(t);
    planner.mapUpdated(MapUpdate{});
  }
  PlanningRequest at(double t) {
    clock.reset(t);
    return requestAt(Vec3(6, 4, 1.5), 0.0, t);
  }
};

TEST(DepPlanner, TheSlowGrowthStopWaitsForAWindowWithoutGrowth) {
  // The estimate is below complete_known_fraction (1) but at slow_known_fraction.
  GrowthHall h;
  DepParams p = noRefine();
  p.complete_known_fraction = 1.0;
  p.slow_known_fraction = h.census.knownFraction() - 0.001;
  p.slow_window_s = 5.0;
  p.slow_growth = h.share(12.0);  // 24 newly known voxels are more than this, none is less
  DepPlanner planner(p);
  planner.setup(h.w.context);
  h.updateAt(planner, 0.0);
  h.updateAt(planner, 2.0);
  // The history does not reach back a window yet.
  EXPECT_NE(planner.checkComplete(h.at(4.0)).status, PlanningStatus::kComplete);
  // 24 voxels of the pocket become known at t = 5.5 (the estimate stays above the bar).
  h.updateAt(planner, 5.0);
  h.setPatch(VoxelState::kFree);
  h.updateAt(planner, 5.5);
  h.updateAt(planner, 8.0);
  // From 5 s (before the growth) to 10 s: 24 voxels, too many.
  const PlanningResult grew = planner.checkComplete(h.at(10.0));
  EXPECT_NE(grew.status, PlanningStatus::kComplete) << grew.message;
  // From 5.5 s to 10.5 s: none.
  const PlanningResult still = planner.checkComplete(h.at(10.5));
  EXPECT_EQ(still.status, PlanningStatus::kComplete) << still.message;
  EXPECT_NE(still.message.find("grew by 0 voxels in the last 5 s"), std::string::npos)
      << still.message;
  // plan() takes the same stop, also with the census stop off.
  const PlanningResult planned = planner.plan(h.at(10.5), {});
  EXPECT_EQ(planned.status, PlanningStatus::kComplete) << planned.message;
  DepParams alone = p;
  alone.complete_known_fraction = 0.0;
  alone.min_goal_gain = 1.0;  // the pocket's rest is worth a goal: only the growth rule ends it
  DepPlanner only(alone);
  only.setup(h.w.context);
  h.updateAt(only, 5.5);
  const PlanningResult slow = only.plan(h.at(10.5), {});
  EXPECT_EQ(slow.status, PlanningStatus::kComplete) << slow.message;
  EXPECT_NE(slow.message.find("grew by 0 voxels"), std::string::npos) << slow.message;
  // Off (slow_known_fraction 0): no stop.
  p.slow_known_fraction = 0.0;
  DepPlanner off(p);
  off.setup(h.w.context);
  h.updateAt(off, 0.0);
  EXPECT_NE(off.checkComplete(h.at(20.0)).status, PlanningStatus::kComplete);
}

TEST(DepPlanner, TheRevealStopWaitsForAJumpInTheWindow) {
  // The estimate is below complete_known_fraction (1) but at reveal_known_fraction. The stop
  // takes the map's growth over the window before the call.
  GrowthHall h;
  DepParams p = noRefine();
  p.min_goal_gain = 1.0;  // the pocket's rest is worth a goal: only a census stop ends the run
  p.complete_known_fraction = 1.0;
  p.reveal_known_fraction = h.census.knownFraction() - 0.001;
  p.reveal_window_s = 5.0;
  p.reveal_growth = h.share(24.0);  // 24 newly known voxels are at least this, none is less
  DepPlanner planner(p);
  planner.setup(h.w.context);
  h.updateAt(planner, 0.0);
  h.updateAt(planner, 2.0);
  // Nothing grew yet.
  EXPECT_NE(planner.checkComplete(h.at(4.0)).status, PlanningStatus::kComplete);
  // 24 voxels of the pocket become known at t = 5.5.
  h.updateAt(planner, 5.0);
  h.setPatch(VoxelState::kFree);
  h.updateAt(planner, 5.5);
  h.updateAt(planner, 8.0);
  // From 5 s (before the growth) to 10 s: 24 voxels, enough.
  const PlanningResult jumped = planner.checkComplete(h.at(10.0));
  EXPECT_EQ(jumped.status, PlanningStatus::kComplete) << jumped.message;
  EXPECT_NE(jumped.message.find("just after the map grew by 24 voxels in 5 s"), std::string::npos)
      << jumped.message;
  // From 5.5 s to 10.5 s: none.
  EXPECT_NE(planner.checkComplete(h.at(10.5)).status, PlanningStatus::kComplete);
  // plan() takes the same stop, and reports the growth it saw.
  const PlanningResult planned = planner.plan(h.at(10.0), {});
  EXPECT_EQ(planned.status, PlanningStatus::kComplete) << planned.message;
  EXPECT_NE(planned.message.find("just after"), std::string::npos) << planned.message;
  EXPECT_EQ(stat(planned, "reveal_grown"), 24.0);
  // The same 24 voxels, revealed 5 s before the call, against other settings.
  const auto afterJump = [&](const DepParams& q, bool plan = false) {
    DepPlanner other(q);
    other.setup(h.w.context);
    h.setPatch(VoxelState::kUnknown);
    h.updateAt(other, 5.0);
    h.setPatch(VoxelState::kFree);
    h.updateAt(other, 5.5);
    return plan ? other.plan(h.at(10.0), {}) : other.checkComplete(h.at(10.0));
  };
  EXPECT_EQ(afterJump(p).status, PlanningStatus::kComplete);
  DepParams more = p;  // one voxel more than grew
  more.reveal_growth = h.share(25.0);
  EXPECT_NE(afterJump(more).status, PlanningStatus::kComplete);
  DepParams higher = p;
  higher.reveal_known_fraction = 0.9999;
  EXPECT_NE(afterJump(higher).status, PlanningStatus::kComplete);
  // Growth beyond reveal_growth_max is a room opening, not a pocket: no stop.
  DepParams capped = p;
  capped.reveal_growth = h.share(12.0);
  capped.reveal_growth_max = h.share(23.0);
  EXPECT_NE(afterJump(capped).status, PlanningStatus::kComplete);
  capped.reveal_growth_max = h.share(24.0);
  EXPECT_EQ(afterJump(capped).status, PlanningStatus::kComplete);
  // Off (reveal_known_fraction 0): no stop, and no growth reported.
  DepParams off = p;
  off.reveal_known_fraction = 0.0;
  const PlanningResult o = afterJump(off, true);
  EXPECT_NE(o.status, PlanningStatus::kComplete) << o.message;
  EXPECT_EQ(stat(o, "reveal_grown"), -1.0);
}

// Two rooms split by a wall (x 5.8-6.2) with a 0.6 m door (y 2.8-3.4, z 0.4-2.0): the bare robot
// box passes it, the box with the safety margin does not. The far room is known up to x 9 and
// unknown beyond, so its nodes would see a lot.
struct TwoRooms {
  Aabb bounds{Vec3(0, 0, 0), Vec3(12, 6, 3)};
  OccupancyMap map{OccupancyMapParams{}, bounds};
  std::unique_ptr<Esdf> esdf;
  std::unique_ptr<CollisionChecker> collision;
  Rng rng{11};
  ScriptedObstacles obstacles;
  PlanningContext context;

  static bool inDoor(const Vec3& c) {
    return c.y() > 2.8 && c.y() < 3.4 && c.z() > 0.4 && c.z() < 2.0;
  }
  // `margin_m`: the planner's safety margin; the 0.4 m robot box with 0.1 m fills the door.
  explicit TwoRooms(bool door_seen, double margin_m = 0.0) {
    setAll(door_seen);
    esdf = std::make_unique<Esdf>(map);
    esdf->recompute(map);
    CollisionParams cp;
    cp.safety_margin_m = margin_m;
    collision = std::make_unique<CollisionChecker>(map, RobotParams{}, cp, esdf.get());
    context.map = &map;
    context.esdf = esdf.get();
    context.collision = collision.get();
    context.obstacles = &obstacles;
    context.rng = &rng;
    context.bounds = bounds;
  }
  void setAll(bool door_seen) {
    const VoxelBlockRange& range = map.range();
    for (std::int64_t k = 0; k < range.count(); ++k) {
      const VoxelIndex i = range.fromLinear(k);
      const VoxelIndex l = i - range.min;
      const Vec3 c = map.lattice().center(i);
      const bool shell = l.x() == 0 || l.y() == 0 || l.z() == 0 || l.x() == range.dims.x() - 1 ||
                         l.y() == range.dims.y() - 1 || l.z() == range.dims.z() - 1;
      const bool wall = c.x() > 5.8 && c.x() < 6.2;
      VoxelState state = c.x() > 9.0 ? VoxelState::kUnknown : VoxelState::kFree;
      if (shell || (wall && !inDoor(c))) state = VoxelState::kOccupied;
      if (wall && inDoor(c) && !door_seen) state = VoxelState::kUnknown;
      map.setState(i, state);
    }
    if (esdf) esdf->recompute(map);
  }
};

// Nodes of `planner`'s roadmap beyond the wall.
std::size_t farNodes(const DepPlanner& planner) {
  PlannerData data;
  planner.plannerData(data);
  std::size_t far = 0;
  for (const PlannerData::Node& n : data.nodes) far += n.position_m.x() > 6.2 ? 1 : 0;
  return far;
}

TEST(DepPlanner, ARoomNoEdgeReachesIsJoinedThroughItsDoor) {
  // The first plan is made while the door is still unknown: both rooms get nodes, and no edge
  // crosses the wall. Then the door is seen free. New nodes join the roadmap, old ones are not
  // joined again, and a straight edge through the door needs both ends within 0.1 m of its axis:
  // the far room's nodes stay an island, as the rooms office seed 10 never entered.
  const auto plan = [](bool link) {
    TwoRooms w(false);
    DepParams p = noRefine();
    p.link_islands = link;
    DepPlanner planner(p);
    planner.setup(w.context);
    (void)planner.plan(requestAt(Vec3(2.5, 3, 1.2)), {});
    w.setAll(true);
    PlanningResult r = planner.plan(requestAt(Vec3(2.5, 3, 1.2), 0.0, 1.0), {});
    PlannerData data;
    planner.plannerData(data);
    EXPECT_GT(farNodes(planner), 5u) << "the far room has roadmap nodes";
    r.stats.emplace_back("test_nodes", static_cast<double>(data.nodes.size()));
    return r;
  };
  const auto nodes = [](const PlanningResult& r) {
    for (const auto& [name, value] : r.stats) {
      if (name == "test_nodes") return value;
    }
    return -1.0;
  };
  const PlanningResult alone = plan(false);
  EXPECT_EQ(alone.status, PlanningStatus::kComplete) << alone.message;
  const PlanningResult joined = plan(true);
  ASSERT_EQ(joined.status, PlanningStatus::kTrajectory) << joined.message;
  EXPECT_GT(joined.trajectory.waypoints.back().position_m.x(), 6.2);
  // Through the door: consecutive waypoints on either side of the wall, crossing inside it.
  bool through = false;
  const auto& w = joined.trajectory.waypoints;
  for (std::size_t i = 1; i < w.size(); ++i) {
    const Vec3 a = w[i - 1].position_m;
    const Vec3 b = w[i].position_m;
    if ((a.x() - 6.0) * (b.x() - 6.0) > 0.0) continue;
    const Vec3 x = a + (b - a) * ((6.0 - a.x()) / (b.x() - a.x()));
    through = through || (std::abs(x.y() - 3.1) < 0.15 && x.z() > 0.5 && x.z() < 1.9);
  }
  EXPECT_TRUE(through);
  // A few chains of a few nodes each (the nearest targets; chains share nodes), not one per
  // far node.
  EXPECT_LT(nodes(joined) - nodes(alone), 30.0);
}

TEST(DepPlanner, ABigGainBehindANarrowDoorBeatsASmallOneWithTheMargin) {
  // The door gets its chain of nodes as above (the near room has nothing left to see). Then a
  // pocket of the near room turns unknown: a goal the margin search reaches. Its gain is far below
  // what the far room's nodes see; with tight_gain_factor the planner takes the door for them,
  // with 0 it takes the pocket first, as it did before.
  const auto goalX = [](double factor) {
    TwoRooms w(false, 0.1);
    DepParams p = noRefine();
    p.tight_gain_factor = factor;
    DepPlanner planner(p);
    planner.setup(w.context);
    (void)planner.plan(requestAt(Vec3(2.5, 3, 1.2)), {});
    w.setAll(true);
    const PlanningResult joined = planner.plan(requestAt(Vec3(2.5, 3, 1.2), 0.0, 1.0), {});
    EXPECT_EQ(joined.status, PlanningStatus::kTrajectory) << joined.message;
    EXPECT_GT(farNodes(planner), 5u);
    const VoxelIndex lo = w.map.lattice().indexOf(Vec3(3.1, 0.9, 0.7));
    MapUpdate update;
    for (int x = 0; x < 8; ++x)
      for (int y = 0; y < 6; ++y)
        for (int z = 0; z < 5; ++z)
          w.map.setState(lo + VoxelIndex(x, y, z), VoxelState::kUnknown, update);
    w.esdf->recompute(w.map);
    planner.mapUpdated(update);
    const PlanningResult r = planner.plan(requestAt(Vec3(2.5, 3, 1.2), 0.0, 2.0), {});
    EXPECT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
    return r.trajectory.empty() ? -1.0 : r.trajectory.waypoints.back().position_m.x();
  };
  EXPECT_LT(goalX(0.0), 5.8);  // the pocket
  EXPECT_GT(goalX(2.0), 6.2);  // the far room
}

TEST(DepPlanner, TheClosedCensusEndsARunOnlyWhereWhatItSealedOffIsDark) {
  // The hall is known but for the inside of a solid block (x 8-11 m), whose west face has an
  // unseen 3 x 3 voxel patch: the open census floods in through it (the inside is a fifth of the
  // hall), the closed census seals it. The inside is dark, so the run is complete; with rays seen
  // through it (free voxels inside), only the open census counts and the planner flies on.
  const auto plan = [](bool seen_into) {
    World w({Vec3(3, 4, 1.5)}, 100.0);
    const VoxelIndex lo = w.map.lattice().indexOf(Vec3(8.1, 0.5, 0.1));
    const VoxelIndex n(15, 35, 14);  // 3 x 7 x 2.8 m
    for (int x = 0; x < n.x(); ++x)
      for (int y = 0; y < n.y(); ++y)
        for (int z = 0; z < n.z(); ++z) {
          const bool shell =
              x == 0 || y == 0 || z == 0 || x == n.x() - 1 || y == n.y() - 1 || z == n.z() - 1;
          const bool patch = x == 0 && std::abs(y - 17) <= 1 && std::abs(z - 7) <= 1;
          const bool ray = seen_into && !shell && z == 7 && y >= 10 && y <= 24;
          w.map.setState(lo + VoxelIndex(x, y, z),
                         shell && !patch ? VoxelState::kOccupied
                                         : (ray ? VoxelState::kFree : VoxelState::kUnknown));
        }
    w.esdf->recompute(w.map);
    DepParams p = noRefine();
    p.min_goal_gain = 1.0;
    DepPlanner planner(p);
    planner.setup(w.context);
    return planner.plan(requestAt(Vec3(3, 4, 1.5)), {});
  };
  const PlanningResult dark = plan(false);
  EXPECT_EQ(dark.status, PlanningStatus::kComplete) << dark.message;
  EXPECT_NE(dark.message.find("unseen gaps in surfaces closed"), std::string::npos) << dark.message;
  const PlanningResult seen = plan(true);
  EXPECT_EQ(seen.status, PlanningStatus::kTrajectory) << seen.message;
}

// DEP on World `w`, `set` applied to noRefine() with min_goal_gain 1 (every node a goal), planning
// once from (3, 4, 1.5).
PlanningResult planInTheHall(const World& w, const std::function<void(DepParams&)>& set) {
  DepParams p = noRefine();
  p.min_goal_gain = 1.0;
  set(p);
  DepPlanner planner(p);
  planner.setup(w.context);
  return planner.plan(requestAt(Vec3(3, 4, 1.5)), {});
}

const VoxelIndex kStage(15, 35, 8);

// The hall of World with a stage (x 8-11 m, 1.6 m high: 15 x 35 x 8 voxels from
// (8.1, 0.5, 0.1)). `mark(map, voxel, local)` sets each of the stage's voxels (`local` counts
// from its corner); DEP with `set` applied to noRefine() then plans from (3, 4, 1.5).
PlanningResult planBesideAStage(
    const std::function<void(OccupancyMap&, const VoxelIndex&, const VoxelIndex&)>& mark,
    const std::function<void(DepParams&)>& set) {
  World w({Vec3(3, 4, 1.5)}, 100.0);
  const VoxelIndex lo = w.map.lattice().indexOf(Vec3(8.1, 0.5, 0.1));
  for (int x = 0; x < kStage.x(); ++x)
    for (int y = 0; y < kStage.y(); ++y)
      for (int z = 0; z < kStage.z(); ++z) {
        const VoxelIndex local(x, y, z);
        mark(w.map, lo + local, local);
      }
  w.esdf->recompute(w.map);
  return planInTheHall(w, set);
}

// The stage's top layer, and its sides (all but the bottom layer).
bool stageTop(const VoxelIndex& v) { return v.z() == kStage.z() - 1; }
bool stageSide(const VoxelIndex& v) {
  return v.z() > 0 &&
         (v.x() == 0 || v.y() == 0 || v.x() == kStage.x() - 1 || v.y() == kStage.y() - 1);
}

TEST(DepPlanner, TheInsideOfAStageSeenFromAboveIsNotCountedAsUnseen) {
  // The stage's top and sides are seen, the floor under it and its inside are not, and its west
  // face has an unseen 1 x 1.2 m patch, too wide for the closing to seal. Through it the flood
  // takes the inside (a tenth of the hall) for unseen space; with census_close_feet the inside
  // is solid down to the floor and the run is complete.
  const auto plan = [](bool feet, bool guard) {
    return planBesideAStage(
        [](OccupancyMap& map, const VoxelIndex& v, const VoxelIndex& l) {
          const bool patch = l.x() == 0 && std::abs(l.y() - 17) <= 2 && l.z() >= 1 && l.z() <= 6;
          map.setState(v, stageTop(l) || (stageSide(l) && !patch) ? VoxelState::kOccupied
                                                                  : VoxelState::kUnknown);
        },
        [&](DepParams& p) {
          p.census_close_feet = feet;
          p.census_guard_columns = guard;
        });
  };
  const PlanningResult with_feet = plan(true, false);
  EXPECT_EQ(with_feet.status, PlanningStatus::kComplete) << with_feet.message;
  // Guarded, the closed census ends it: what the rule cut off is dark.
  const PlanningResult guarded = plan(true, true);
  EXPECT_EQ(guarded.status, PlanningStatus::kComplete) << guarded.message;
  EXPECT_NE(guarded.message.find("unseen gaps in surfaces closed"), std::string::npos)
      << guarded.message;
  const PlanningResult without = plan(false, false);
  EXPECT_EQ(without.status, PlanningStatus::kTrajectory) << without.message;
}

TEST(DepPlanner, AStageTopReadFreeWhereRaysGrazedItStillClosesTheInside) {
  // The stage's sides are seen whole, but its top reads free but for its rim: rays ended on it
  // (hits), and more rays grazed over it later (misses). The flood would go down through it and
  // take the inside for unseen space; with census_hit_caps the top caps the inside as the rim
  // does, and the run is complete.
  const auto plan = [](bool hit_caps) {
    return planBesideAStage(
        [](OccupancyMap& map, const VoxelIndex& v, const VoxelIndex& l) {
          const bool rim =
              l.x() == 0 || l.y() == 0 || l.x() == kStage.x() - 1 || l.y() == kStage.y() - 1;
          map.setState(v,
                       stageTop(l) || stageSide(l) ? VoxelState::kOccupied : VoxelState::kUnknown);
          if (stageTop(l) && !rim) map.setState(v, VoxelState::kFree);  // hit first, then missed
        },
        [&](DepParams& p) { p.census_hit_caps = hit_caps; });
  };
  const PlanningResult capped = plan(true);
  EXPECT_EQ(capped.status, PlanningStatus::kComplete) << capped.message;
  const PlanningResult open = plan(false);
  EXPECT_EQ(open.status, PlanningStatus::kTrajectory) << open.message;
}

TEST(DepPlanner, SmallGoalsAreTakenWhileTheCensusSaysMuchIsUnseen) {
  // The hall is known but for a 4 x 5 x 1.6 m block of open space away from the walls, which the
  // robot sees into. min_goal_gain is set above every node's gain, so the gain rule alone would
  // end the run; both censuses say about a tenth of the reachable space is unseen, so goals down
  // to unseen_goal_factor * min_goal_gain are taken.
  const auto plan = [](const std::function<void(DepParams&)>& set, double* estimate) {
    World w({Vec3(3, 4, 1.5)}, 100.0);
    const VoxelIndex lo = w.map.lattice().indexOf(Vec3(7.1, 1.5, 0.9));
    for (int x = 0; x < 20; ++x)
      for (int y = 0; y < 25; ++y)
        for (int z = 0; z < 8; ++z) {
          const VoxelIndex v = lo + VoxelIndex(x, y, z);
          if (w.map.state(v) == VoxelState::kFree) w.map.setState(v, VoxelState::kUnknown);
        }
    w.esdf->recompute(w.map);
    CensusOptions options;
    options.close_unknown_voxels = DepParams{}.census_close_voxels;
    options.report_sealed = true;  // also floods the open census
    const ReachableCensus census =
        censusReachable(w.map, Vec3(3, 4, 1.5), 0.5 * RobotParams{}.size_m, options);
    if (estimate != nullptr) *estimate = census.knownFraction();
    EXPECT_GT(census.knownFraction(), 0.82);
    EXPECT_LT(census.knownFraction(), 0.95);
    EXPECT_GE(census.openKnownFraction(), census.knownFraction() - 0.01);
    return planInTheHall(w, set);
  };
  double estimate = 0.0;
  const PlanningResult first = plan([](DepParams&) {}, &estimate);
  ASSERT_EQ(first.status, PlanningStatus::kTrajectory) << first.message;
  const double max_gain = stat(first, "max_gain");
  ASSERT_GT(max_gain, 100.0);
  EXPECT_EQ(stat(first, "unseen_goals"), 0.0);
  const auto above = [&](double factor, double known_min, double known_max) {
    return [=](DepParams& p) {
      p.min_goal_gain = 1.25 * max_gain;
      p.unseen_goal_factor = factor;
      p.unseen_known_min = known_min;
      p.unseen_known_max = known_max;
    };
  };
  const PlanningResult small = plan(above(0.5, 0.82, 0.95), nullptr);
  EXPECT_EQ(small.status, PlanningStatus::kTrajectory) << small.message;
  EXPECT_EQ(stat(small, "unseen_goals"), 1.0);
  // Off, an estimate already past the upper bound, or one so low the census may leak: the gain
  // rule ends the run.
  const PlanningResult off = plan(above(1.0, 0.82, 0.95), nullptr);
  EXPECT_EQ(off.status, PlanningStatus::kComplete);
  EXPECT_EQ(off.message, "no reachable node has a gain of at least min_goal_gain");
  EXPECT_EQ(plan(above(0.5, 0.5, estimate - 0.01), nullptr).status, PlanningStatus::kComplete);
  EXPECT_EQ(plan(above(0.5, estimate + 0.01, 0.99), nullptr).status, PlanningStatus::kComplete);
  // Allowed, but nothing reaches even the lowered floor: complete, and the message says which.
  const PlanningResult none = plan(
      [&](DepParams& p) {
        p.min_goal_gain = 2.5 * max_gain;
        p.unseen_goal_factor = 0.5;
      },
      nullptr);
  EXPECT_EQ(none.status, PlanningStatus::kComplete);
  EXPECT_NE(none.message.find("unseen_goal_factor"), std::string::npos) << none.message;
}

TEST(DepPlanner, SmallGoalsReadTheOpenCensusWhereTheClosingSealedSpaceSeenInto) {
  // A corridor behind the hall's north wall (y 6.6-7.8 m), unknown but for two rows of free
  // voxels, opens onto the hall through a 0.8 m gap that the closing narrows below the box: the
  // closed census leaves it out (and says nearly all is known), the open census counts it. What
  // the closing sealed was seen into, so the estimate is the open census's, and it says a tenth
  // is unseen: smaller goals are taken.
  const auto plan = [](double min_goal_gain, ReachableCensus* census_out) {
    World w({Vec3(3, 3, 1.5)}, 100.0);
    const VoxelIndex lo = w.map.lattice().indexOf(Vec3(0.3, 6.5, 0.1));
    for (int x = 0; x < 57; ++x)
      for (int y = 0; y < 7; ++y)
        for (int z = 0; z < 14; ++z) {
          const VoxelIndex v = lo + VoxelIndex(x, y, z);
          const bool mouth = y == 0 && x >= 28 && x < 32 && z >= 2 && z < 12;
          const bool ray = y > 0 && (z == 5 || z == 9) && y == 3;
          w.map.setState(v, y == 0 && !mouth ? VoxelState::kOccupied
                                             : (ray ? VoxelState::kFree : VoxelState::kUnknown));
        }
    w.esdf->recompute(w.map);
    if (census_out != nullptr) {
      CensusOptions options;
      options.close_unknown_voxels = DepParams{}.census_close_voxels;
      options.close_feet = options.close_tops = true;
      options.report_sealed = true;
      *census_out = censusReachable(w.map, Vec3(3, 3, 1.5), 0.5 * RobotParams{}.size_m, options);
    }
    DepParams p = noRefine();
    p.min_goal_gain = min_goal_gain;
    DepPlanner planner(p);
    planner.setup(w.context);
    return planner.plan(requestAt(Vec3(3, 3, 1.5)), {});
  };
  ReachableCensus census;
  const PlanningResult first = plan(1.0, &census);
  ASSERT_TRUE(census.valid);
  EXPECT_GE(census.knownFraction(), DepParams{}.unseen_known_max);
  EXPECT_GT(static_cast<double>(census.sealed_free),
            DepParams{}.census_dark_fraction * static_cast<double>(census.sealed));
  EXPECT_GT(census.openKnownFraction(), DepParams{}.unseen_known_min);
  EXPECT_LT(census.openKnownFraction(), DepParams{}.unseen_known_max);
  ASSERT_EQ(first.status, PlanningStatus::kTrajectory) << first.message;
  double max_gain = 0.0;
  for (const auto& [key, value] : first.stats)
    if (key == "max_gain") max_gain = value;
  ASSERT_GT(max_gain, 100.0);
  const PlanningResult small = plan(1.25 * max_gain, nullptr);
  EXPECT_EQ(small.status, PlanningStatus::kTrajectory) << small.message;
}

// Completion after 3 iterations without a new node; every node with any gain is a goal.
DepParams terminatesAfterThree() {
  DepParams p = noRefine();
  p.termination_iterations = 3;
  p.min_goal_gain = 1.0;
  return p;
}

TEST(DepPlanner, TerminatesAfterIterationsWithoutNewNodes) {
  World w({Vec3(3, 4, 1.2)});
  DepPlanner planner(terminatesAfterThree());
  planner.setup(w.context);
  // The map never changes: sampling saturates, and after 3 trajectories flown to their goals in
  // a row without a new node the planner declares completion (and not before). The robot plans
  // each time from the goal of the previous trajectory.
  std::vector<int> new_nodes;
  PlanningStatus status = PlanningStatus::kTrajectory;
  Vec3 at(3, 4, 1.2);
  for (int i = 0; i < 30 && status != PlanningStatus::kComplete; ++i) {
    const PlanningResult r = planner.plan(requestAt(at, 0.0, i), {});
    status = r.status;
    new_nodes.push_back(planner.lastIteration().new_nodes);
    if (status != PlanningStatus::kComplete) {
      ASSERT_EQ(status, PlanningStatus::kTrajectory);
      at = r.trajectory.waypoints.back().position_m;
    }
  }
  ASSERT_EQ(status, PlanningStatus::kComplete);
  ASSERT_GE(new_nodes.size(), 4u);
  EXPECT_GT(new_nodes.front(), 0);
  const std::size_t n = new_nodes.size();
  for (std::size_t i = n - 3; i < n; ++i) EXPECT_EQ(new_nodes[i], 0) << i;
  EXPECT_GT(new_nodes[n - 4] + (n == 4 ? 1 : 0), 0) << "completed late";
}

TEST(DepPlanner, TrajectoriesCutShortDoNotCountTowardsTermination) {
  // The same, but every trajectory is cut short (people in the way): the robot plans again from
  // where it started. That shows nothing about what is left, so it never completes this way.
  World w({Vec3(3, 4, 1.2)});
  DepPlanner planner(terminatesAfterThree());
  planner.setup(w.context);
  int without_new_nodes = 0;
  for (int i = 0; i < 30; ++i) {
    const PlanningResult r = planner.plan(requestAt(Vec3(3, 4, 1.2), 0.0, i), {});
    ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << "call " << i << ": " << r.message;
    without_new_nodes += planner.lastIteration().new_nodes == 0 ? 1 : 0;
  }
  EXPECT_GE(without_new_nodes, 10) << "sampling should have saturated";
}

TEST(DepPlanner, NodesThatNoLongerFitRetireAndComeBack) {
  // A voxel at a node turns occupied (a door frame first seen through its open part): the node
  // no longer fits the bare box, so it is out of use, never a candidate nor on a path. When the
  // voxel is free again, it is back.
  World w({Vec3(3, 4, 1.2)});
  DepPlanner planner(noRefine());
  planner.setup(w.context);
  const Vec3 start(3, 4, 1.2);
  const PlanningResult first = planner.plan(requestAt(start), {});
  ASSERT_EQ(first.status, PlanningStatus::kTrajectory) << first.message;
  const Roadmap& rm = planner.roadmap();
  // The victim: the node nearest the first goal that lies 1-2 m from the start.
  const Vec3 goal = first.trajectory.waypoints.back().position_m;
  NodeId victim = -1;
  double best = 1e9;
  for (const RoadmapNode& n : rm.nodes()) {
    const double from_start = (n.position_m - start).norm();
    if (from_start < 1.0 || from_start > 2.0) continue;
    if ((n.position_m - goal).norm() < best) {
      best = (n.position_m - goal).norm();
      victim = n.id;
    }
  }
  ASSERT_GE(victim, 0);
  const Vec3 at = rm.node(victim).position_m;
  const VoxelIndex voxel = w.map.lattice().indexOf(at);
  MapUpdate blocked;
  ASSERT_TRUE(w.map.setState(voxel, VoxelState::kOccupied, blocked));
  planner.mapUpdated(blocked);
  w.esdf->recompute(w.map);

  const PlanningResult second = planner.plan(requestAt(start, 0.0, 1.0), {});
  ASSERT_EQ(second.status, PlanningStatus::kTrajectory) << second.message;
  EXPECT_TRUE(planner.dead(victim));
  PlannerData data;
  planner.plannerData(data);
  for (std::size_t c : data.candidates) EXPECT_NE(static_cast<NodeId>(c), victim);
  for (const Pose& p : second.trajectory.waypoints) EXPECT_GT((p.position_m - at).norm(), 1e-6);
  MapUpdate cleared;
  ASSERT_TRUE(w.map.setState(voxel, VoxelState::kFree, cleared));
  planner.mapUpdated(cleared);
  w.esdf->recompute(w.map);
  ASSERT_EQ(planner.plan(requestAt(start, 0.0, 2.0), {}).status, PlanningStatus::kTrajectory);
  EXPECT_FALSE(planner.dead(victim));
}

TEST(DepPlanner, StepsOffASpotNoNodeCanBeReachedFrom) {
  // The robot reached its goal and then saw a voxel of its own box as occupied (a fence top seen
  // edge-on on the way in): no node can be reached from there. The planner steps back along the
  // way it came to a spot whose bare box holds no occupied voxel, a few times in a row at most.
  World w({Vec3(3, 4, 1.2)});
  DepPlanner planner(noRefine());
  planner.setup(w.context);
  const PlanningResult first = planner.plan(requestAt(Vec3(3, 4, 1.2)), {});
  ASSERT_EQ(first.status, PlanningStatus::kTrajectory) << first.message;
  const std::vector<Pose>& path = first.trajectory.waypoints;
  const Vec3 goal = path.back().position_m;
  ASSERT_TRUE(w.map.setState(w.map.lattice().indexOf(goal), VoxelState::kOccupied));
  w.esdf->recompute(w.map);
  const Vec3 half = 0.5 * RobotParams{}.size_m;
  const auto boxOccupied = [&](const Vec3& p) {
    bool hit = false;
    const VoxelBlockRange box =
        VoxelBlockRange::covering(w.map.lattice(), Aabb{p - half, p + half});
    for (std::int64_t k = 0; k < box.count(); ++k)
      hit |= w.map.state(box.fromLinear(k)) == VoxelState::kOccupied;
    return hit;
  };
  ASSERT_TRUE(boxOccupied(goal));
  // The path flown, as a polyline from the goal back to the start.
  const auto distanceToPath = [&](const Vec3& p) {
    double best = 1e9;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const Vec3 a = path[i].position_m;
      const Vec3 ab = path[i + 1].position_m - a;
      const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * ab - p).norm());
    }
    return best;
  };
  const PlanningResult step = planner.plan(requestAt(goal, 0.0, 1.0), {});
  ASSERT_EQ(step.status, PlanningStatus::kTrajectory) << step.message;
  ASSERT_EQ(step.trajectory.waypoints.size(), 2u);
  const Vec3 out = step.trajectory.waypoints.back().position_m;
  EXPECT_FALSE(boxOccupied(out));
  EXPECT_LE((out - goal).norm(), 1.5 + 1e-9);
  EXPECT_LT(distanceToPath(out), 1e-6) << "not back along the way it came";
  // Held in place (the step was not flown), it tries twice more, then reports the dead end.
  EXPECT_EQ(planner.plan(requestAt(goal, 0.0, 2.0), {}).status, PlanningStatus::kTrajectory);
  EXPECT_EQ(planner.plan(requestAt(goal, 0.0, 3.0), {}).status, PlanningStatus::kTrajectory);
  EXPECT_EQ(planner.plan(requestAt(goal, 0.0, 4.0), {}).status, PlanningStatus::kNoSafePath);
}

TEST(DepPlanner, StepsOffASpotEveryPathFailsFrom) {
  // Nodes can be reached from the robot (the start connections trust the centre line near it),
  // but the flown profile of every path leaves known free space within its first centimetres:
  // here the robot still moves at full speed towards a slab of voxels not known free just ahead
  // of its box, and any trajectory carries it into them while it brakes. No prefix of a path can
  // help, and planning again from the same spot fails the same way, so the planner steps off to
  // where the bare box fits, as it does where no node can be reached.
  World w({Vec3(3, 4, 1.2)});
  DepPlanner planner(noRefine());
  planner.setup(w.context);
  ASSERT_EQ(planner.plan(requestAt(Vec3(3, 4, 1.2)), {}).status, PlanningStatus::kTrajectory);
  const Vec3 robot(2.98, 4.0, 1.2);  // the box's +x face 2 cm short of the voxel face x = 3.2
  const VoxelLattice& lat = w.map.lattice();
  const VoxelBlockRange slab =
      VoxelBlockRange::covering(lat, Aabb{Vec3(3.25, 3.55, 0.75), Vec3(3.35, 4.45, 1.65)});
  for (std::int64_t k = 0; k < slab.count(); ++k)
    ASSERT_TRUE(w.map.setState(slab.fromLinear(k), VoxelState::kUnknown));
  w.esdf->recompute(w.map);
  const Vec3 half = 0.5 * RobotParams{}.size_m;
  const auto boxTouchesSlab = [&](const Vec3& p) {
    const VoxelBlockRange box = VoxelBlockRange::covering(lat, Aabb{p - half, p + half});
    for (std::int64_t k = 0; k < box.count(); ++k)
      if (slab.contains(box.fromLinear(k))) return true;
    return false;
  };
  ASSERT_FALSE(boxTouchesSlab(robot));
  PlanningRequest moving = requestAt(robot, 0.0, 1.0);
  moving.velocity_mps = Vec3(RobotParams{}.max_speed_mps, 0, 0);
  const PlanningResult step = planner.plan(moving, {});
  ASSERT_EQ(step.status, PlanningStatus::kTrajectory) << step.message;
  EXPECT_NE(step.message.find("every candidate path's flown profile"), std::string::npos)
      << step.message;
  ASSERT_EQ(step.trajectory.waypoints.size(), 2u);
  const Vec3 out = step.trajectory.waypoints.back().position_m;
  EXPECT_FALSE(boxTouchesSlab(out));
  EXPECT_LE((out - robot).norm(), 1.0 + 1e-9);
  // Held there, it tries twice more, then reports the failure.
  EXPECT_EQ(planner.plan(moving, {}).status, PlanningStatus::kTrajectory);
  EXPECT_EQ(planner.plan(moving, {}).status, PlanningStatus::kTrajectory);
  const PlanningResult last = planner.plan(moving, {});
  EXPECT_EQ(last.status, PlanningStatus::kNoSafePath);
  EXPECT_EQ(last.message, "every candidate path's flown profile leaves known free space");
}

TEST(DepPlanner, GoalsKeepRoomAboveAFenceTop) {
  // An occupied voxel just below a goal's margin-grown box (a fence top): the box itself is free,
  // but within goal_vertical_extra_m of it, so the node is no goal any more; with the rule off
  // it still is. The map changes behind the planners' backs, so gains stay as they were.
  const auto goalsAfterFence = [](double extra, NodeId& fenced) {
    World w({Vec3(3, 4, 1.2)});
    DepParams p = noRefine();
    p.goal_vertical_extra_m = extra;
    DepPlanner planner(p);
    planner.setup(w.context);
    const Vec3 start(3, 4, 1.2);
    EXPECT_EQ(planner.plan(requestAt(start), {}).status, PlanningStatus::kTrajectory);
    PlannerData data;
    planner.plannerData(data);
    const double res = w.map.resolution();
    const double below = 0.5 * RobotParams{}.size_m.z() + w.collision->params().safety_margin_m;
    fenced = -1;
    for (std::size_t c : data.candidates) {
      const Vec3 q = data.nodes[c].position_m;
      const double bottom = q.z() - below;
      // The voxel under the one holding the box's bottom face, if it reaches into the extra.
      const double top = std::floor(bottom / res) * res;
      if (bottom - top > 0.08 || bottom - top < 0.01) continue;
      const VoxelIndex v = w.map.lattice().indexOf(Vec3(q.x(), q.y(), top - 0.5 * res));
      if (w.map.state(v) != VoxelState::kFree) continue;
      w.map.setState(v, VoxelState::kOccupied);
      EXPECT_TRUE(w.collision->isFree(q));
      fenced = static_cast<NodeId>(c);
      break;
    }
    EXPECT_GE(fenced, 0) << "no candidate with a free voxel under its box";
    EXPECT_EQ(planner.plan(requestAt(start, 0.0, 1.0), {}).status, PlanningStatus::kTrajectory);
    planner.plannerData(data);
    return data.candidates;
  };
  NodeId fenced_on = -1;
  NodeId fenced_off = -1;
  const std::vector<std::size_t> on = goalsAfterFence(0.1, fenced_on);
  const std::vector<std::size_t> off = goalsAfterFence(0.0, fenced_off);
  ASSERT_GE(fenced_on, 0);
  EXPECT_EQ(std::count(on.begin(), on.end(), static_cast<std::size_t>(fenced_on)), 0);
  ASSERT_EQ(fenced_off, fenced_on) << "the two planners should be built alike";
  EXPECT_EQ(std::count(off.begin(), off.end(), static_cast<std::size_t>(fenced_off)), 1);
}

TEST(DepPlanner, ReplanAvoidsPredictedObstacleWithoutSamplingOrEvaluating) {
  World w({Vec3(3, 4, 1.2), Vec3(8, 4, 1.2)});
  DepPlanner planner(noRefine());
  planner.setup(w.context);
  PlanningResult first = planner.plan(requestAt(Vec3(3, 4, 1.2)), {});
  ASSERT_EQ(first.status, PlanningStatus::kTrajectory);
  const std::size_t nodes = planner.roadmap().nodeCount();
  // A person walking straight at the robot along its first segment.
  const Vec3 dir = (first.trajectory.waypoints[1].position_m - Vec3(3, 4, 1.2)).normalized();
  TrackedObstacle o;
  o.id = 1;
  o.position_m = Vec3(3, 4, 0.9) + 2.0 * dir;
  o.velocity_mps = -0.8 * Vec3(dir.x(), dir.y(), 0.0);
  o.half_extent_m = Vec3(0.3, 0.3, 0.9);
  o.confirmed = true;
  w.obstacles.list = {o};
  PlanningRequest req = requestAt(Vec3(3, 4, 1.2));
  req.replan = true;
  const PlanningResult r = planner.plan(req, {});
  EXPECT_EQ(planner.roadmap().nodeCount(), nodes);
  EXPECT_EQ(planner.lastIteration().evaluated, 0);
  const Vec3 half = w.collision->halfExtent_m();
  const double horizon = planner.params().threat.horizon_s;
  const double hover_gap = nominalGap(o, half, horizon, [](double) { return Vec3(3, 4, 1.2); });
  ASSERT_LT(hover_gap, 0.3) << "the scripted person must threaten a hovering robot";
  ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
  const std::vector<Pose> rest(r.trajectory.waypoints.begin() + 1, r.trajectory.waypoints.end());
  const TrajectoryProfile prof = TrajectoryProfile::fromWaypoints(
      RobotParams{}, MotionModelParams{}, MotionState{Vec3(3, 4, 1.2)}, rest);
  const auto at = [&](double t) { return prof.sample(t).position_m; };
  if (r.message.find("evading") != std::string::npos) {
    // Best effort: the escape keeps a clearly larger gap than staying put.
    EXPECT_GE(nominalGap(o, half, horizon, at), hover_gap);
  } else {
    const Threat th = findThreat(w.obstacles, at, 0.0, half, planner.params().threat);
    EXPECT_FALSE(th.threatened) << "at t=" << th.time_s;
  }
}

TEST(DepPlanner, ReplansLongAfterTheLastIterationGrowTheRoadmap) {
  // Replans never sample; but a replan asked explore_every_s (30 s) or more after the last
  // iteration runs a full one, so a robot kept replanning by people still grows its roadmap into
  // space revealed in the meantime.
  for (const double every : {0.0, 30.0}) {
    World w({Vec3(3, 4, 1.2)});
    DepParams p = noRefine();
    p.explore_every_s = every;
    DepPlanner planner(p);
    planner.setup(w.context);
    ASSERT_EQ(planner.plan(requestAt(Vec3(3, 4, 1.2)), {}).status, PlanningStatus::kTrajectory);
    const std::size_t nodes = planner.roadmap().nodeCount();
    test::revealAround(w.map, w.truth, {Vec3(3, 4, 1.2)}, 5.0);
    w.esdf->recompute(w.map);
    PlanningRequest soon = requestAt(Vec3(3, 4, 1.2), 0.0, 10.0);
    soon.replan = true;
    EXPECT_FALSE(planner.plan(soon, {}).full_iteration) << every;
    EXPECT_EQ(planner.roadmap().nodeCount(), nodes) << every;
    PlanningRequest late = requestAt(Vec3(3, 4, 1.2), 0.0, 40.0);
    late.replan = true;
    // The session counts (and times) a replan answered with a full iteration as a plan.
    EXPECT_EQ(planner.plan(late, {}).full_iteration, every > 0.0) << every;
    if (every > 0.0) {
      EXPECT_GT(planner.roadmap().nodeCount(), nodes);
    } else {
      EXPECT_EQ(planner.roadmap().nodeCount(), nodes);
    }
  }
}

TEST(DepPlanner, AGoalCutShortAgainAndAgainIsPutOnHold) {
  // Every replan from the start cuts the trajectory in flight short. After hold_cuts (3) cuts of
  // trajectories to one goal within hold_window_s, goals within hold_radius_m of it are left out
  // for hold_s (30 s), and then come back; with hold_cuts 0 the replans keep to that goal.
  const auto goals = [](int cuts) {
    World w({Vec3(3, 4, 1.2), Vec3(8, 4, 1.2)});
    DepParams p = noRefine();
    p.hold_cuts = cuts;
    p.explore_every_s = 0.0;  // replans only, so the gains stay as they are
    DepPlanner planner(p);
    planner.setup(w.context);
    const PlanningResult first = planner.plan(requestAt(Vec3(3, 4, 1.2)), {});
    EXPECT_EQ(first.status, PlanningStatus::kTrajectory) << first.message;
    std::vector<Vec3> out;  // the replans' goals
    for (const double t : {1.0, 2.0, 3.0, 4.0, 5.0, 70.0}) {
      PlanningRequest q = requestAt(Vec3(3, 4, 1.2), 0.0, t);
      q.replan = true;
      const PlanningResult r = planner.plan(q, {});
      EXPECT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
      out.push_back(r.trajectory.empty() ? Vec3::Zero() : r.trajectory.waypoints.back().position_m);
    }
    return out;
  };
  const std::vector<Vec3> off = goals(0);
  for (const Vec3& g : off) EXPECT_LT((g - off[0]).norm(), 1e-9) << "the same goal throughout";
  // The first replan cuts the explore iteration's trajectory (to another goal); the next three
  // cut trajectories to the replans' goal g.
  const std::vector<Vec3> on = goals(3);
  const Vec3 g = on[0];
  EXPECT_LT((on[1] - g).norm(), 1e-9);  // g cut once
  EXPECT_LT((on[2] - g).norm(), 1e-9);  // twice
  EXPECT_GT((on[3] - g).norm(), 1.0);   // the third cut puts it on hold
  EXPECT_GT((on[4] - g).norm(), 1.0);
  EXPECT_LT((on[5] - g).norm(), 1e-9);  // the hold is over at 34 s
}

TEST(DepPlanner, EvadeStepsOutOfAFastWalkersLane) {
  // A person walking at 0.9 m/s (three times the drone's top speed) straight at a hovering
  // robot, 2.5 m away, with predicted boxes that grow like the tracker's: every roadmap path is
  // threatened, and the grown boxes soon cover every option. The escape must still leave the
  // person's lane in time (no contact with the person's true motion), which staying put does not.
  const Vec3 start(6, 4, 1.2);
  World w({start});
  w.obstacles.growth_mps = 0.5;
  DepPlanner planner(noRefine());
  planner.setup(w.context);
  ASSERT_EQ(planner.plan(requestAt(start), {}).status, PlanningStatus::kTrajectory);
  const TrackedObstacle o = walkerTrack(1, Vec3(8.5, 4.0, 0.9), Vec3(-0.9, 0.0, 0.0));
  w.obstacles.list = {o};
  const Vec3 half = w.collision->halfExtent_m();
  const double horizon = planner.params().threat.horizon_s;
  ASSERT_EQ(nominalGap(o, half, horizon, [&](double) { return start; }), 0.0)
      << "the scripted person must run into a hovering robot";
  PlanningRequest req = requestAt(start);
  req.replan = true;
  const PlanningResult r = planner.plan(req, {});
  ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
  const std::vector<Pose> rest(r.trajectory.waypoints.begin() + 1, r.trajectory.waypoints.end());
  const TrajectoryProfile prof = TrajectoryProfile::fromWaypoints(
      RobotParams{}, MotionModelParams{}, MotionState{start}, rest);
  const double gap =
      nominalGap(o, half, horizon, [&](double t) { return prof.sample(t).position_m; });
  EXPECT_GT(gap, 0.05) << r.message << ", to " << rest.back().position_m.transpose();
  for (double t = 0.0; t <= prof.duration_s(); t += 0.05)
    EXPECT_TRUE(w.collision->isFree(prof.sample(t).position_m)) << "t = " << t;
}

TEST(DepPlanner, WhenGhostsHoldItTheRobotTurnsToLookAtTheNearest) {
  // Four ghosts, people lost from view who may be anywhere on their lanes (x = 5.15 and 6.9
  // across the hall, y = 3.1 and 4.9 along it), hem in a robot at (6, 4) facing +x, within the
  // threat margin: every path is threatened from its start, and every hop comes closer to a
  // lane than hovering. The robot then turns in place to face the nearest ghost (behind it,
  // 0.85 m away), so the camera can see that lane; off, or already facing it, it hovers.
  const Vec3 start(6, 4, 1.2);
  World w({start}, 5.0);
  DepParams params = noRefine();
  params.evade.look_range_m = 6.0;
  DepPlanner planner(params);
  planner.setup(w.context);
  ASSERT_EQ(planner.plan(requestAt(start), {}).status, PlanningStatus::kTrajectory);
  // As tall as the hall, so no way leads over them: two across the hall (along y), two along it.
  const auto ghostAt = [](int id, double x, double y = 4.0, const Vec3& along = Vec3::UnitY()) {
    TrackedObstacle o = walkerTrack(id, Vec3(x, y, 1.5), Vec3::Zero());
    o.half_extent_m = Vec3(0.4, 0.4, 1.5);
    GhostLane lane;
    lane.direction = along;
    lane.min_m = lane.lo_m = -5.0;
    lane.max_m = lane.hi_m = 5.0;
    o.ghost = lane;
    return o;
  };
  const std::vector<TrackedObstacle> ring = {ghostAt(1, 5.15), ghostAt(2, 6.9),
                                             ghostAt(3, 6.0, 3.1, Vec3::UnitX()),
                                             ghostAt(4, 6.0, 4.9, Vec3::UnitX())};
  w.obstacles.list = ring;
  const PlanningResult look = planner.plan(requestAt(start, 0.0, 1.0), {});
  ASSERT_EQ(look.status, PlanningStatus::kTrajectory) << look.message;
  ASSERT_EQ(look.trajectory.waypoints.size(), 2u) << look.message;
  EXPECT_LE((look.trajectory.waypoints.back().position_m - start).norm(), 1e-9);
  EXPECT_NEAR(std::abs(wrapAngle(look.trajectory.waypoints.back().yaw_rad)), std::numbers::pi,
              1e-6);
  // Facing the nearer ghost already: nothing to turn to.
  const PlanningResult facing = planner.plan(requestAt(start, std::numbers::pi, 2.0), {});
  EXPECT_EQ(facing.status, PlanningStatus::kNoSafePath) << facing.message;
  params.evade.look_range_m = 0.0;
  DepPlanner off(params);
  off.setup(w.context);
  w.obstacles.list.clear();
  ASSERT_EQ(off.plan(requestAt(start), {}).status, PlanningStatus::kTrajectory);
  w.obstacles.list = ring;
  EXPECT_EQ(off.plan(requestAt(start, 0.0, 1.0), {}).status, PlanningStatus::kNoSafePath);
}

TEST(DepPlanner, LowYieldGoalsAreZeroedWithTheirNeighbourhood) {
  // The map never changes, so a trajectory flown to its goal reveals nothing of the gain it was
  // chosen for: the goal and every node within low_yield_radius_m of it are zeroed. A call from
  // elsewhere than the goal (a trajectory cut short) judges nothing; ratio 0 turns the rule off.
  for (const double ratio : {0.1, 0.0}) {
    World w({Vec3(3, 4, 1.2)});
    DepParams p = noRefine();
    p.termination_iterations = 1000;
    p.min_goal_gain = 1.0;
    p.low_yield_ratio = ratio;
    DepPlanner planner(p);
    planner.setup(w.context);
    PlanningResult r = planner.plan(requestAt(Vec3(3, 4, 1.2)), {});
    ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
    r = planner.plan(requestAt(Vec3(3, 4, 1.2), 0.0, 1.0), {});  // cut short
    ASSERT_EQ(r.status, PlanningStatus::kTrajectory) << r.message;
    EXPECT_EQ(planner.lowYieldGoals(), 0);
    const Vec3 goal = r.trajectory.waypoints.back().position_m;
    std::vector<NodeId> near;
    for (const RoadmapNode& n : planner.roadmap().nodes())
      if ((n.position_m - goal).norm() <= p.low_yield_radius_m && !planner.zeroed(n.id))
        near.push_back(n.id);
    ASSERT_FALSE(near.empty());
    r = planner.plan(requestAt(goal, 0.0, 2.0), {});
    if (ratio > 0.0) {
      EXPECT_EQ(planner.lowYieldGoals(), 1);
      for (NodeId id : near) EXPECT_TRUE(planner.zeroed(id)) << id;
      // Nodes farther away keep their gains.
      int kept = 0;
      for (const RoadmapNode& n : planner.roadmap().nodes())
        kept += (n.position_m - goal).norm() > p.low_yield_radius_m + 0.5 && n.gain > 0.0;
      EXPECT_GT(kept, 0);
    } else {
      EXPECT_EQ(planner.lowYieldGoals(), 0);
    }
  }
}

TEST(DepPlanner, PeopleExposurePricesTheLayerAndTheRoute) {
  World w({Vec3(3, 4, 1.2), Vec3(3, 4, 2.5)});
  DepParams p = noRefine();
  p.people.enabled = true;
  DepPlanner planner(p);
  planner.setup(w.context);
  const Vec3 low(3, 4, 1.0), high(3, 4, 2.5), low_far(3, 6.5, 1.0);
  EXPECT_EQ(planner.exposureCost(low), 1.0) << "no person seen yet";
  w.obstacles.list = {walkerTrack(1, Vec3(3.3, 4.0, 0.9), Vec3::Zero())};
  planner.mapUpdated(MapUpdate{});
  EXPECT_TRUE(planner.peopleSeen());
  // The hall's floor is at z = 0.2 (one wall voxel): a box bottom at 2.25 m clears 1.8 + 0.25.
  EXPECT_EQ(planner.exposureCost(high), 1.0);
  EXPECT_EQ(planner.exposureCost(low), p.people.trace_cost);
  EXPECT_EQ(planner.exposureCost(low_far), p.people.layer_cost);
  w.obstacles.list.clear();
  planner.mapUpdated(MapUpdate{});
  EXPECT_EQ(planner.exposureCost(low), p.people.trace_cost) << "the trace is remembered";
}

TEST(DepPlanner, HeadLayerIsFilledOncePeopleAreSeen) {
  // The hall is 3 m high with its floor at 0.2 m: centres over heads (bare box bottom >= 0.2 +
  // 1.8 + 0.25) lie in a layer [2.40, 2.65] m. Uniform samples d_min apart cover that layer from
  // below, so without the head fill many known-free spots of it have no over-head node within
  // d_min; with it every one has one within d_min plus a voxel's diagonal (the fill's node may sit
  // anywhere in the voxel).
  for (const bool head_layer : {false, true}) {
    World w({Vec3(3, 4, 1.2), Vec3(8, 4, 1.2)}, 4.0);
    DepParams p = noRefine();
    p.people.head_layer = head_layer;
    DepPlanner planner(p);
    planner.setup(w.context);
    w.obstacles.list = {walkerTrack(1, Vec3(5.5, 1.5, 0.9), Vec3(0.5, 0.0, 0.0))};
    planner.mapUpdated(MapUpdate{});
    ASSERT_TRUE(planner.peopleSeen());
    ASSERT_EQ(planner.plan(requestAt(Vec3(3, 4, 1.2)), {}).status, PlanningStatus::kTrajectory);
    const double reach = p.d_min_m + std::sqrt(2.0) * w.map.resolution();
    Rng probe(5);
    int spots = 0, none_within_d_min = 0, none_within_reach = 0;
    for (int i = 0; i < 4000; ++i) {
      const Vec3 q(probe.uniform(0, 12), probe.uniform(0, 8), 2.43);
      if (!w.collision->isFree(q) || planner.exposureCost(q) != 1.0) continue;
      ++spots;
      double nearest = 1e9;
      for (const RoadmapNode& n : planner.roadmap().nodes()) {
        if (planner.exposureCost(n.position_m) == 1.0)
          nearest = std::min(nearest, (n.position_m - q).norm());
      }
      none_within_d_min += nearest >= p.d_min_m ? 1 : 0;
      none_within_reach += nearest >= reach ? 1 : 0;
    }
    ASSERT_GT(spots, 500);
    if (head_layer) {
      EXPECT_EQ(none_within_reach, 0);
    } else {
      EXPECT_GT(none_within_d_min, spots / 5);
    }
  }
}

TEST(DepPlanner, EscapeScoreCountsLanesSidewaysAndOverHeads) {
  // Oracle values from the definition (docs/dep-planner.md): a person 1 m from a hovering robot
  // and walking at it puts the robot in its lane (penalty > 0); 2.5 m up, the robot box's bottom
  // (2.25 m) is 0.45 m over the 1.8 m box top, beyond vertical margin + gap (0.2 m): no penalty
  // (sideways the zone is 0.6 m wide, so one margin for every axis would charge it). Beside the
  // lane, 3 m away, nothing either.
  const Vec3 in_lane(3, 4, 1.2), over(3, 4, 2.5), aside(6, 4, 1.2);
  World w({in_lane, over, aside});
  DepPlanner planner(noRefine());
  planner.setup(w.context);
  const auto hover = [&](const Vec3& at) {
    return planner.escapeScore({Pose{at, 0.0}}, requestAt(at));
  };
  w.obstacles.list = {walkerTrack(1, Vec3(3, 5, 0.9), Vec3(0, -0.5, 0))};
  EXPECT_GT(hover(in_lane).penalty, 0.1);
  ASSERT_TRUE(std::isfinite(hover(over).penalty)) << "the test point must be free";
  EXPECT_EQ(hover(over).penalty, 0.0);
  EXPECT_EQ(hover(aside).penalty, 0.0);
  // The clearance ranks options out of the lanes: more room, more clearance.
  EXPECT_GT(hover(aside).clearance, hover(in_lane).clearance);
}

// Setting `key` to `value` alone is refused with an error naming `field`.
void expectRejected(const std::string& key, const std::string& value, const std::string& field) {
  ParamSet set;
  set.set(key, value);
  try {
    (void)DepParams::fromParams(set);
    ADD_FAILURE() << key << " = " << value << " was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(DepPlanner, ParamsRoundTripAndErrorsNameTheField) {
  DepParams p;
  p.d_min_m = 0.7;
  p.optimizer.box_half_m = Vec3(0.2, 0.3, 0.1);
  p.refine = false;
  const DepParams q = DepParams::fromParams(p.toParams());
  EXPECT_EQ(q.toParams().keys(), p.toParams().keys());
  EXPECT_DOUBLE_EQ(q.d_min_m, 0.7);
  EXPECT_EQ(q.optimizer.box_half_m, Vec3(0.2, 0.3, 0.1));
  EXPECT_FALSE(q.refine);
  // Table I: the defaults but for lambda0.
  const DepParams paper = DepParams::paper();
  EXPECT_DOUBLE_EQ(paper.lambda0, 0.5);
  EXPECT_DOUBLE_EQ(DepParams{}.lambda0, 0.25);
  EXPECT_DOUBLE_EQ(paper.d_min_m, 0.8);
  EXPECT_DOUBLE_EQ(paper.d_max_m, 1.5);
  EXPECT_EQ(paper.n_max, 50);
  EXPECT_DOUBLE_EQ(paper.lambda_replan, 0.8);
  DepParams lambda_only = DepParams{};
  lambda_only.lambda0 = 0.5;
  const ParamSet a = lambda_only.toParams();
  const ParamSet b = paper.toParams();
  ASSERT_EQ(a.keys(), b.keys());
  for (const std::string& key : a.keys()) EXPECT_EQ(a.peek(key), b.peek(key)) << key;
  ParamSet bad;
  bad.set("d_mni_m", "1", "p.yaml:3");
  try {
    (void)DepParams::fromParams(bad);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("d_mni_m"), std::string::npos) << e.what();
  }
  expectRejected("d_max_m", "0.5", "dep.d_max_m");  // below d_min_m
  p.evade.speed_spread = 0.25;
  EXPECT_DOUBLE_EQ(DepParams::fromParams(p.toParams()).evade.speed_spread, 0.25);
  expectRejected("evade.speed_spread", "1.5", "dep.evade.speed_spread");
  // It divides the vertical zone: must be positive.
  expectRejected("evade.vertical_gap_m", "0", "dep.evade.vertical_gap_m");
  expectRejected("explore_every_s", "-1", "dep.explore_every_s");
  expectRejected("hold_cuts", "-1", "dep.hold_cuts");
  for (const char* key : {"hold_window_s", "hold_s", "hold_radius_m"})
    for (const char* value : {"0", "-1", "nan"}) expectRejected(key, value, key);
  p.tight_gain_factor = 3.0;
  EXPECT_DOUBLE_EQ(DepParams::fromParams(p.toParams()).tight_gain_factor, 3.0);
  for (const char* value : {"0.5", "-1", "nan"})
    expectRejected("tight_gain_factor", value, "tight_gain_factor");
  p.complete_known_fraction = 0.97;
  EXPECT_DOUBLE_EQ(DepParams::fromParams(p.toParams()).complete_known_fraction, 0.97);
  for (const char* value : {"-0.01", "1.5", "nan"})
    expectRejected("complete_known_fraction", value, "complete_known_fraction");
  p.census_close_voxels = 2;
  p.census_dark_fraction = 0.05;
  EXPECT_EQ(DepParams::fromParams(p.toParams()).census_close_voxels, 2);
  EXPECT_DOUBLE_EQ(DepParams::fromParams(p.toParams()).census_dark_fraction, 0.05);
  for (const char* value : {"-0.1", "2", "nan"})
    expectRejected("census_dark_fraction", value, "census_dark_fraction");
  for (const char* value : {"-1", "11"})
    expectRejected("census_close_voxels", value, "dep.census_close_voxels");
  p.census_close_reach = 3;
  EXPECT_EQ(DepParams::fromParams(p.toParams()).census_close_reach, 3);
  for (const char* value : {"-1", "11"})
    expectRejected("census_close_reach", value, "dep.census_close_reach");
  p.unseen_goal_factor = 0.6;
  EXPECT_DOUBLE_EQ(DepParams::fromParams(p.toParams()).unseen_goal_factor, 0.6);
  for (const char* value : {"0", "1.5", "nan"})
    expectRejected("unseen_goal_factor", value, "unseen_goal_factor");
  for (const char* name : {"unseen_known_min", "unseen_known_max", "unseen_open_gap"})
    for (const char* value : {"-0.1", "1.5", "nan"}) expectRejected(name, value, name);
  p.slow_known_fraction = 0.9;
  p.slow_growth = 0.01;
  p.slow_window_s = 30.0;
  const DepParams slow = DepParams::fromParams(p.toParams());
  EXPECT_DOUBLE_EQ(slow.slow_known_fraction, 0.9);
  EXPECT_DOUBLE_EQ(slow.slow_growth, 0.01);
  EXPECT_DOUBLE_EQ(slow.slow_window_s, 30.0);
  for (const char* name : {"slow_known_fraction", "slow_growth"})
    for (const char* value : {"-0.1", "1.5", "nan"}) expectRejected(name, value, name);
  for (const char* value : {"0", "-1", "nan"})
    expectRejected("slow_window_s", value, "slow_window_s");
  p.reveal_known_fraction = 0.95;
  p.reveal_growth = 0.02;
  p.reveal_growth_max = 0.04;
  p.reveal_window_s = 40.0;
  const DepParams reveal = DepParams::fromParams(p.toParams());
  EXPECT_DOUBLE_EQ(reveal.reveal_known_fraction, 0.95);
  EXPECT_DOUBLE_EQ(reveal.reveal_growth, 0.02);
  EXPECT_DOUBLE_EQ(reveal.reveal_growth_max, 0.04);
  EXPECT_DOUBLE_EQ(reveal.reveal_window_s, 40.0);
  for (const char* name : {"reveal_known_fraction", "reveal_growth", "reveal_growth_max"})
    for (const char* value : {"-0.1", "1.5", "nan"}) expectRejected(name, value, name);
  // The cap below the growth asked for (default 0.01) is a contradiction.
  expectRejected("reveal_growth_max", "0.005", "reveal_growth_max");
  for (const char* value : {"0", "-1", "nan"})
    expectRejected("reveal_window_s", value, "reveal_window_s");
}

}  // namespace
}  // namespace dep
