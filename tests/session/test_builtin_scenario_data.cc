// The six primitive-only built-in scenarios are data the benchmark depends on: they must have the
// paper's sizes (Table II), a free start, walkers that never walk through geometry or leave the
// bounds, and every room reachable by the robot (checked with probe points that must lie in the
// coverage reference O of the ground truth).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "dep/io/scenario_loader.h"
#include "dep/sim/ground_truth.h"
#include "dep/sim/ray_scene.h"

namespace dep {
namespace {

struct Probe {
  const char* what;
  Vec3 p;
};

struct Case {
  const char* name;
  Vec3 size;  // Table II
  std::size_t min_walkers;
  std::vector<Probe> probes;  // robot positions that must be reachable from the start
};

double tunnelCentreX(double y) { return 10.0 - 5.0 * std::cos(std::numbers::pi * y / 25.0); }

std::vector<Case> cases() {
  std::vector<Probe> maze_cells;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      maze_cells.push_back({"maze cell", Vec3(2 * i + 1, 2 * j + 1, 1.0)});
  return {
      {"cafe",
       {20, 10, 3},
       0,
       {{"dining room", {5, 7, 1}},
        {"behind the bar", {13.7, 5.0, 1}},
        {"kitchen", {17.3, 8.2, 1}},
        {"restroom corridor", {15.7, 3.5, 1}},
        {"restroom 1", {18.2, 1.0, 1.5}},
        {"restroom 2", {18.2, 3.4, 1.5}},
        {"near the ceiling", {5.5, 6.5, 2.7}}}},
      {"maze", {20, 20, 3}, 0, maze_cells},
      {"office",
       {40, 30, 3},
       0,
       {{"corridor A", {10, 15, 1.5}},
        {"corridor B", {10, 22.5, 1.5}},
        {"connector", {20, 18.75, 1.5}},
        {"m1", {2.4, 17, 1.5}},
        {"m2", {7.1, 17, 1.5}},
        {"m3", {11.9, 17, 1.5}},
        {"m4", {16.6, 17, 1.5}},
        {"m5", {23.7, 17, 1.5}},
        {"m6", {28.7, 17, 1.5}},
        {"server room", {33.0, 18, 1.5}},
        {"m7", {37, 17, 1.5}},
        {"office A", {3.7, 26.5, 1.5}},
        {"office B", {11.2, 26.5, 1.5}},
        {"closet", {16.8, 25, 1.5}},
        {"lounge", {21.2, 25, 1.5}},
        {"office C", {27.5, 26, 1.5}},
        {"store in office C", {31.5, 28.5, 1.5}},
        {"store room", {33.75, 26, 1.5}},
        {"office D", {37.5, 26.5, 1.5}},
        {"open plan", {8, 6.5, 1.5}},
        {"phone booth 1", {20.9, 11.0, 1.5}},
        {"phone booth 2", {20.9, 13.0, 1.5}},
        {"lobby", {27, 12, 1.5}},
        {"conference room", {26.5, 7.5, 1.5}},
        {"kitchen", {35.5, 12, 1.5}},
        {"pantry", {38.8, 1.5, 1.5}}}},
      {"auditorium",
       {20, 15, 4},
       3,
       {{"stage", {2.5, 8, 2.0}},
        {"front", {5.0, 7.5, 1.0}},
        {"back walkway", {17.5, 7.5, 2.8}},
        {"above row 5", {10.5, 4, 2.5}},
        {"centre aisle", {10, 7.5, 2.0}},
        {"between light bar and ceiling", {6.8, 5.0, 3.7}}}},
      {"tunnel",
       {20, 25, 9},
       2,
       {{"south portal", {tunnelCentreX(0.5), 0.5, 1.5}},
        {"cavern, high up", {10, 12.5, 6.5}},
        {"north portal", {tunnelCentreX(24.5), 24.5, 1.5}}}},
      {"field",
       {24, 24, 3},
       5,
       {{"north-east corner", {10.5, 10.5, 1}},
        {"north-west corner", {-10.5, 10.5, 1}},
        {"south-east corner", {10.5, -10.5, 1}},
        {"west goal mouth", {-11.0, 0, 1}},
        {"behind the shed", {-11.2, -7, 1}},
        {"above the crates", {-1.5, 7.0, 2.5}}}},
  };
}

ScenarioLoadOptions options() {
  ScenarioLoadOptions o;
  o.strict = true;
  return o;
}

// The walker body at base position p, lifted 1 cm so standing on the floor is not a contact.
Aabb walkerBox(const WalkerSpec& w, const Vec3& p) {
  return {p + Vec3(-0.5 * w.size_m.x(), -0.5 * w.size_m.y(), 0.01),
          p + Vec3(0.5 * w.size_m.x(), 0.5 * w.size_m.y(), w.size_m.z())};
}

TEST(BuiltinScenarioData, SizesStartsAndWalkers) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const Scenario s = loadScenario(c.name, options());
    EXPECT_TRUE(s.bounds.size().isApprox(c.size, 1e-12)) << s.bounds.size().transpose();
    EXPECT_FALSE(s.description.empty());
    EXPECT_DOUBLE_EQ(s.bounds.min.z(), 0.0);  // floors at z = 0
    const RayScene scene(s.world.static_mesh);
    const GroundTruth gt(scene, s.robot, s.bounds, s.map_resolution_m);
    EXPECT_TRUE(s.bounds.contains(s.start.position_m));
    EXPECT_FALSE(gt.collidesStatic(s.start.position_m));
    // A floor under the start.
    const auto down = scene.raycastStatic(s.start.position_m, Vec3(0, 0, -1), 20.0);
    ASSERT_TRUE(down.has_value());
    EXPECT_GE(s.world.walkers.size(), c.min_walkers);
    for (const WalkerSpec& w : s.world.walkers) {
      SCOPED_TRACE(w.name);
      EXPECT_GE(w.speed_mps, 0.5);
      EXPECT_LE(w.speed_mps, 1.0);
      std::vector<Vec3> route = w.waypoints_m;
      if (w.mode == WalkerPathMode::kLoop) route.push_back(route.front());
      for (std::size_t k = 0; k + 1 < route.size(); ++k) {
        const double len = (route[k + 1] - route[k]).norm();
        const int n = std::max(1, static_cast<int>(std::ceil(len / 0.02)));
        for (int i = 0; i <= n; ++i) {
          const Vec3 p = route[k] + (route[k + 1] - route[k]) * (static_cast<double>(i) / n);
          const Aabb body = walkerBox(w, p);
          ASSERT_FALSE(scene.staticIntersects(body))
              << "walks through geometry at " << p.transpose();
          ASSERT_TRUE(s.bounds.contains(body.min) && s.bounds.contains(body.max))
              << "leaves the bounds at " << p.transpose();
        }
      }
      // It does not start on top of the robot.
      EXPECT_GT(walkerBox(w, w.waypoints_m.front()).distance(gt.robotBox(s.start.position_m)), 1.0);
    }
  }
}

TEST(BuiltinScenarioData, EveryRoomIsReachable) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const Scenario s = loadScenario(c.name, options());
    const RayScene scene(s.world.static_mesh);
    const GroundTruth gt(scene, s.robot, s.bounds, s.map_resolution_m);
    const ObservableSet O = gt.observableSet(s.start.position_m);
    EXPECT_GT(O.free_count, 0);
    for (const Probe& probe : c.probes) {
      SCOPED_TRACE(probe.what);
      ASSERT_FALSE(gt.collidesStatic(probe.p)) << "the probe itself is in geometry";
      const VoxelIndex v = O.lattice.indexOf(probe.p);
      ASSERT_TRUE(O.range.contains(v));
      EXPECT_TRUE(O.member[static_cast<std::size_t>(O.range.linear(v))] != 0 &&
                  !gt.grid().isOccupied(v))
          << "not reachable: " << probe.p.transpose();
    }
  }
}

}  // namespace
}  // namespace dep
