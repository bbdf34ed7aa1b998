// loadMeshFile: Gazebo's mesh conventions, on small files of our own and on the shared worlds.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "dep/sim/gazebo_loader.h"
#include "test_loaders_util.h"

namespace dep {
namespace {
namespace fs = std::filesystem;

using test::configErrorOf;
using test::expectBox;
const fs::path kData = test::dataDir();
fs::path sharedWorlds() { return test::sharedWorlds(); }

TEST(MeshFile, ColladaConventions) {
  // yup_inches.dae: a 10x20 inch quad at z = 5 in, declared Y_UP, plus a line out to x = 100 in.
  const TriangleMesh m = loadMeshFile(kData / "meshes" / "yup_inches.dae");
  EXPECT_EQ(m.triangleCount(), 2u);  // the quad polygon triangulated, the line dropped
  // Units applied (0.0254 m per inch), the node transform baked in, the up axis ignored (with
  // Y_UP honoured the quad would stand in the xz plane).
  expectBox(m.bounds(), Vec3(0, 0, 0.127), Vec3(0.254, 0.508, 0.127), 1e-6);
}

TEST(MeshFile, ObjAndStl) {
  const TriangleMesh obj = loadMeshFile(kData / "meshes" / "tetra.obj");
  EXPECT_EQ(obj.triangleCount(), 4u);
  expectBox(obj.bounds(), Vec3::Zero(), Vec3::Ones(), 1e-6);
  const TriangleMesh stl = loadMeshFile(kData / "meshes" / "tetra.stl");
  EXPECT_EQ(stl.triangleCount(), 4u);
  expectBox(stl.bounds(), Vec3::Zero(), Vec3(2, 2, 2), 1e-6);
}

TEST(MeshFile, ErrorsNameTheFile) {
  const fs::path missing = kData / "meshes" / "no_such_mesh.dae";
  std::string msg = configErrorOf([&] { (void)loadMeshFile(missing); });
  EXPECT_NE(msg.find(missing.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;
  const fs::path garbage = kData / "meshes" / "garbage.dae";
  msg = configErrorOf([&] { (void)loadMeshFile(garbage); });
  EXPECT_NE(msg.find(garbage.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot read mesh"), std::string::npos) << msg;
}

TEST(MeshFile, SharedCafeTable) {
  DEP_REQUIRE_SHARED_WORLDS();
  const TriangleMesh m = loadMeshFile(sharedWorlds() / "models/cafe_table/meshes/cafe_table.dae");
  EXPECT_EQ(m.triangleCount(), 68u);
  const Vec3 size = m.bounds().size();
  // 36 x 36 x 30.5 inches: <unit meter="0.0254"> applied, Z_UP kept.
  EXPECT_NEAR(size.x(), 0.914, 1e-3);
  EXPECT_NEAR(size.y(), 0.914, 1e-3);
  EXPECT_NEAR(size.z(), 0.775, 1e-3);
  EXPECT_NEAR(m.bounds().min.z(), 0.0, 1e-6);
}

TEST(MeshFile, SharedCafeDropsLines) {
  DEP_REQUIRE_SHARED_WORLDS();
  const TriangleMesh m = loadMeshFile(sharedWorlds() / "models/cafe/meshes/cafe.dae");
  EXPECT_EQ(m.triangleCount(), 23834u);
  // With the 82 SketchUp edge lines kept the box would reach x = 27 m and z = 11.7 m; with the
  // up axis honoured it would be 10.2 x 2.9 x 24.4 m.
  expectBox(m.bounds(), Vec3(-5.09, -12.20, 0.0), Vec3(5.09, 12.20, 2.87), 0.01);
}

TEST(MeshFile, SharedMeshCounts) {
  DEP_REQUIRE_SHARED_WORLDS();
  const fs::path models = sharedWorlds() / "models";
  struct Case {
    const char* file;
    std::size_t triangles;
    Vec3 size_m;
  };
  for (const Case& c :
       {Case{"maze/meshes/model_maze.dae", 1230, Vec3(207.0, 182.4, 26.5)},
        Case{"robot_field/meshes/model.dae", 3000, Vec3(1.68, 1.68, 0.11)},
        Case{"nist_maze_wall_240/meshes/nist_maze_wall_240.dae", 20, Vec3(1.20, 0.01, 2.40)},
        Case{"drone/quadrotor_4.stl", 1744, Vec3(0.52, 0.52, 0.11)}}) {
    SCOPED_TRACE(c.file);
    const TriangleMesh m = loadMeshFile(models / c.file);
    EXPECT_EQ(m.triangleCount(), c.triangles);
    const Vec3 size = m.bounds().size();
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(size[a], c.size_m[a], 0.01 * c.size_m[a] + 1e-3);
  }
}

}  // namespace
}  // namespace dep
