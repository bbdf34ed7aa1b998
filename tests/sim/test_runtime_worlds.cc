// The runtime on the paper's cafe world (skipped when the shared worlds are absent): start free,
// frames see the geometry, the observable set is plausible.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "dep/core/paths.h"
#include "dep/sim/gazebo_loader.h"
#include "dep/sim/simulator.h"

namespace dep {
namespace {

TEST(RuntimeWorlds, CafeStartFramesAndObservableSet) {
  const std::filesystem::path root = worldsDir(DEP_DEFAULT_WORLDS_DIR);
  const std::filesystem::path file = root / "worlds/drone_gazebo/cafe.world";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no shared worlds at " << root;
  GazeboLoadOptions opt;
  opt.model_paths = {root / "models"};
  Scenario s;
  s.name = "cafe";
  s.world.static_mesh = loadGazeboWorld(file, opt).static_mesh;
  ASSERT_GT(s.world.static_mesh.triangleCount(), 20000u);
  s.bounds = Aabb(Vec3(-5.2, -12.3, 0.0), Vec3(5.2, 12.3, 3.0));
  s.start.position_m = Vec3(0.3, 6.0, 1.0);  // the paper's start
  Simulator sim(s, 1);
  EXPECT_FALSE(sim.groundTruth().collidesStatic(s.start.position_m));
  // A full turn: every frame sees some geometry (floor, walls, tables), none sees through.
  sim.vehicle().commandYawScan(2 * 3.141592653589793);
  int frames = 0;
  while (!sim.vehicle().idle()) {
    if (auto f = sim.tick()) {
      ++frames;
      int hits = 0;
      for (const float d : f->depth_m) hits += std::isfinite(d) ? 1 : 0;
      EXPECT_GT(hits, f->width * f->height / 5);
    }
  }
  EXPECT_GT(frames, 80);
  EXPECT_EQ(sim.safety().static_collisions, 0);
  const ObservableSet o = sim.groundTruth().observableSet(s.start.position_m);
  // The cafe's free interior is tens of m^3: thousands of 0.2 m voxels, but not the whole box.
  EXPECT_GT(o.free_count, 20000);
  EXPECT_LT(o.free_count, sim.groundTruth().grid().range.count());
  EXPECT_GT(o.occupied_count, 2000);
}

}  // namespace
}  // namespace dep
