// Simulator: frame schedule, walker boxes in frames, collision episodes counted once, clearances,
// determinism across seeds.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dep/core/config_error.h"
#include "dep/sim/simulator.h"
#include "runtime_test_util.h"

namespace dep {
namespace {

using test::addQuad;

// Ground plane z = 0 and a thin wall x = 3 (y in [0, 5], z in [0, 2.5]).
Scenario baseScenario() {
  Scenario s;
  s.name = "runtime-test";
  s.source = "builtin:runtime-test";
  s.bounds = Aabb(Vec3(-1, -1, 0), Vec3(9, 6, 2.5));
  s.start.position_m = Vec3(1, 2.5, 1);
  TriangleMesh& m = s.world.static_mesh;
  addQuad(&m, Vec3(-20, -20, 0), Vec3(20, -20, 0), Vec3(20, 20, 0), Vec3(-20, 20, 0));
  addQuad(&m, Vec3(3, 0, 0), Vec3(3, 5, 0), Vec3(3, 5, 2.5), Vec3(3, 0, 2.5));
  return s;
}

Pose at(double x, double y, double z, double yaw = 0.0) {
  Pose p;
  p.position_m = Vec3(x, y, z);
  p.yaw_rad = yaw;
  return p;
}

TEST(Simulator, FramesArriveAtTheCameraRate) {
  for (const double rate : {10.0, 30.0}) {
    Scenario s = baseScenario();
    s.sensor.rate_hz = rate;
    Simulator sim(s, 1);
    int frames = 0;
    for (int i = 0; i < 100; ++i) {  // 2 s at 0.02 s
      const auto f = sim.tick();
      if (!f) continue;
      ++frames;
      EXPECT_DOUBLE_EQ(f->stamp_s, sim.now_s());
      // Stamped on the physics tick at or just after the due time k / rate.
      EXPECT_LE(f->stamp_s - frames / rate, 0.02 + 1e-9);
      EXPECT_GE(f->stamp_s - frames / rate, -1e-9);
      EXPECT_EQ(f->width, s.sensor.width_px);
    }
    EXPECT_EQ(frames, static_cast<int>(std::lround(2.0 * rate)));
    EXPECT_EQ(sim.frameCount(), frames);
  }
}

TEST(Simulator, FrameSeesTheWallAndTheWalkers) {
  Scenario s = baseScenario();
  WalkerSpec w;
  w.name = "standing";
  w.waypoints_m = {Vec3(2, 2.5, 0), Vec3(2, 4, 0)};
  w.start_delay_s = 1e9;
  s.world.walkers.push_back(w);
  Simulator sim(s, 1);
  DepthImage f = sim.captureNow();
  // Straight ahead the walker's front face (x = 1.75) hides the wall at x = 3.
  EXPECT_NEAR(f.at(80, 60), 0.75, 1e-5);
  // Far to the side the wall is visible (depth along the axis 2 m).
  EXPECT_NEAR(f.at(20, 60), 2.0, 1e-5);
  EXPECT_EQ(sim.scene().dynamicBoxes().size(), 1u);
}

TEST(Simulator, StaticContactEpisodesCountOnce) {
  Scenario s = baseScenario();
  Simulator sim(s, 1);
  sim.vehicle().setTrajectory({at(5, 2.5, 1)});
  for (int i = 0; i < 1200 && !sim.vehicle().idle(); ++i) (void)sim.tick();
  ASSERT_TRUE(sim.vehicle().idle());
  EXPECT_EQ(sim.safety().static_collisions, 1);
  sim.vehicle().setTrajectory({at(1, 2.5, 1)});
  for (int i = 0; i < 1200 && !sim.vehicle().idle(); ++i) (void)sim.tick();
  EXPECT_EQ(sim.safety().static_collisions, 2);
  EXPECT_EQ(sim.safety().dynamic_collisions, 0);
  ASSERT_EQ(sim.safety().collision_events.size(), 2u);
  for (const auto& e : sim.safety().collision_events) {
    EXPECT_FALSE(e.dynamic);
    EXPECT_EQ(e.walker, -1);
    EXPECT_NEAR(std::abs(e.robot_position_m.x() - 3.0), 0.2, 0.3 * 0.02 + 1e-9);
  }
  EXPECT_EQ(sim.safety().min_static_clearance_m, 0.0);
}

TEST(Simulator, WalkerContactEpisodesCountOncePerCrossing) {
  Scenario s = baseScenario();
  s.start.position_m = Vec3(6, 2.5, 1);
  WalkerSpec w;
  w.name = "crossing";
  w.waypoints_m = {Vec3(6, 0, 0), Vec3(6, 5, 0)};  // walks through the hovering drone
  s.world.walkers.push_back(w);
  Simulator sim(s, 1);
  for (int i = 0; i < 800; ++i) (void)sim.tick();  // 16 s: out (6.25 s), turn (1.6 s), back
  EXPECT_EQ(sim.safety().dynamic_collisions, 2);
  EXPECT_EQ(sim.safety().static_collisions, 0);
  ASSERT_EQ(sim.safety().collision_events.size(), 2u);
  EXPECT_TRUE(sim.safety().collision_events[0].dynamic);
  EXPECT_EQ(sim.safety().collision_events[0].walker, 0);
  // Contact starts when the boxes touch: walker y + 0.25 >= 2.5 - 0.2.
  EXPECT_NEAR(sim.safety().collision_events[0].time_s, 2.05 / 0.8, 0.02 + 1e-9);
  EXPECT_EQ(sim.safety().min_walker_clearance_m, 0.0);
  // The hovering drone's box bottom is 0.85 m above the ground plane.
  EXPECT_NEAR(sim.safety().min_static_clearance_m, 0.85, 1e-6);
}

TEST(Simulator, ClearancesWithoutContact) {
  Scenario s = baseScenario();
  Simulator sim(s, 1);
  for (int i = 0; i < 10; ++i) (void)sim.tick();
  EXPECT_NEAR(sim.safety().min_static_clearance_m, 0.85, 1e-6);
  EXPECT_EQ(sim.safety().min_walker_clearance_m, std::numeric_limits<double>::infinity());
}

Scenario busyScenario(double noise) {
  Scenario s = baseScenario();
  s.sensor.noise_stddev_m = noise;
  WalkerSpec a;
  a.name = "a";
  a.waypoints_m = {Vec3(2, 0.5, 0), Vec3(2, 4.5, 0)};
  WalkerSpec b;
  b.name = "b";
  b.waypoints_m = {Vec3(0.5, 4, 0), Vec3(2.5, 4, 0), Vec3(2.5, 1, 0)};
  b.mode = WalkerPathMode::kLoop;
  b.behaviour = WalkerBehaviour::kYield;
  s.world.walkers = {a, b};
  return s;
}

struct Recording {
  std::vector<std::vector<float>> frames;
  std::vector<Vec3> positions;
  std::vector<Vec3> walker_positions;
};

Recording record(const Scenario& s, std::uint64_t seed) {
  Simulator sim(s, seed);
  sim.vehicle().commandYawScan(6.283185307179586);
  Recording r;
  for (int i = 0; i < 600; ++i) {
    if (i == 300) sim.vehicle().setTrajectory({at(2.2, 1.5, 1.2, 1.0), at(1.0, 3.5, 0.8, -2.0)});
    if (auto f = sim.tick()) r.frames.push_back(f->depth_m);
    r.positions.push_back(sim.vehicle().pose().position_m);
    for (const Walker& w : sim.walkers()) r.walker_positions.push_back(w.position_m());
  }
  return r;
}

TEST(Simulator, DeterministicForASeed) {
  const Scenario s = busyScenario(0.02);
  const Recording a = record(s, 42);
  const Recording b = record(s, 42);
  const Recording c = record(s, 43);
  ASSERT_EQ(a.frames.size(), 120u);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.walker_positions, b.walker_positions);
  EXPECT_NE(a.frames, c.frames);        // different noise
  EXPECT_EQ(a.positions, c.positions);  // same motion: noise does not drive anything here
  // Without noise the seed does not matter at all.
  const Scenario clean = busyScenario(0.0);
  EXPECT_EQ(record(clean, 1).frames, record(clean, 2).frames);
}

TEST(Simulator, ValidatesItsInputs) {
  Scenario s = baseScenario();
  SimulatorParams p;
  p.physics_dt_s = 0.0;
  EXPECT_THROW(Simulator(s, 1, p), ConfigError);
  WalkerSpec bad;
  bad.name = "bad";
  bad.waypoints_m = {};
  s.world.walkers.push_back(bad);
  try {
    Simulator sim(s, 1);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("walkers[0].waypoints"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dep
