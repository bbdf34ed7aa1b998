// loadGazeboWorld: an analytic test world of our own, bad input, and the six shared worlds.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "dep/sim/gazebo_loader.h"
#include "test_loaders_util.h"

namespace dep {
namespace {
namespace fs = std::filesystem;
using test::configErrorOf;
using test::expectBox;

const fs::path kWorlds = test::dataDir() / "worlds";

GazeboLoadOptions testOptions() {
  GazeboLoadOptions o;
  o.model_paths = {kWorlds / "models"};
  return o;
}

GazeboLoadOptions sharedOptions() {
  GazeboLoadOptions o;
  o.model_paths = {test::sharedWorlds() / "models"};
  return o;
}

const GazeboModelInfo* findModel(const GazeboWorld& w, const std::string& name) {
  for (const GazeboModelInfo& m : w.models) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

const GazeboPerson* findPerson(const GazeboWorld& w, const std::string& name) {
  for (const GazeboPerson& p : w.people) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// ---- the analytic test world ----------------------------------------------------------------

TEST(GazeboWorld, BasicWorldModelsAndPoses) {
  const GazeboWorld w = loadGazeboWorld(kWorlds / "basic.world", testOptions());
  struct Expected {
    const char* name;
    std::size_t triangles;
    Vec3 lo, hi;
  };
  for (const Expected& e : {
           // model.config lists 1.4 (1 m), 1.8 (9 m) and 1.6 (2 m): 1.6 is the highest <= 1.7.
           Expected{"crate_a", 12, {0, -1, 0}, {2, 1, 2}},  // include <pose> 1 0 0
           Expected{"crate_b", 12, {-1, 4, 0}, {1, 6, 2}},  // <state> pose 0 5 0
           // model (10,0,0) yaw 90 deg * link (1,0,0) * visual (0,0,1) * box 1x2x0.5.
           Expected{"outer", 12, {9, 0.5, 0.75}, {11, 1.5, 1.25}},
           // nested: outer * (0,3,0) -> (7,0,0); cylinder r 0.5, length 2, 24 segments.
           Expected{"outer::inner", 96, {6.5, -0.5, -1}, {7.5, 0.5, 1}},
           // model.sdf without model.config; tetra.obj (unit) at scale 2 3 4, include pose.
           Expected{"panel", 4, {0, -5, 0}, {2, -2, 4}},
           // file://models/... resolves against the model path's parent folder.
           Expected{"file_mesh", 4, {-5, 0, 0}, {-4, 1, 1}},
           Expected{"sphere_model", 224, {-0.5, -0.5, 4.5}, {0.5, 0.5, 5.5}},
           Expected{"ground_plane", 2, {-50, -50, 0}, {50, 50, 0}},
       }) {
    SCOPED_TRACE(e.name);
    const GazeboModelInfo* m = findModel(w, e.name);
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(m->triangle_count, e.triangles);
    expectBox(m->bounds, e.lo, e.hi, 1e-5);
  }
  EXPECT_TRUE(findModel(w, "crate_b")->pose_from_state);
  EXPECT_FALSE(findModel(w, "crate_a")->pose_from_state);
  // Collision geometry is ignored: the ghost has none visible, and no collision box inflated a
  // visual model.
  ASSERT_NE(findModel(w, "ghost"), nullptr);
  EXPECT_EQ(findModel(w, "ghost")->triangle_count, 0u);
  // The UAV model and the commented-out model are not loaded; people have no geometry.
  EXPECT_EQ(findModel(w, "drone"), nullptr);
  EXPECT_EQ(findModel(w, "commented"), nullptr);
  EXPECT_EQ(findModel(w, "person_standing"), nullptr);
  EXPECT_EQ(w.static_mesh.triangleCount(), 12u + 12 + 12 + 96 + 4 + 4 + 224 + 2);
  // Triangle ranges are contiguous and cover the mesh.
  std::size_t next = 0;
  for (const GazeboModelInfo& m : w.models) {
    EXPECT_EQ(m.first_triangle, next) << m.name;
    next += m.triangle_count;
  }
  EXPECT_EQ(next, w.static_mesh.triangleCount());
  expectBox(w.boundsExcluding({"ground_plane"}), Vec3(-5, -5, -1), Vec3(11, 6, 5.5), 1e-5);
  expectBox(w.static_mesh.bounds(), Vec3(-50, -50, -1), Vec3(50, 50, 5.5), 1e-5);
}

TEST(GazeboWorld, BasicWorldPeople) {
  const GazeboWorld w = loadGazeboWorld(kWorlds / "basic.world", testOptions());
  ASSERT_EQ(w.people.size(), 4u);

  const GazeboPerson* standing = findPerson(w, "person_standing");
  ASSERT_NE(standing, nullptr);
  EXPECT_FALSE(standing->has_path);
  expectBox(Aabb(standing->position_m, standing->position_m), Vec3(3, 3, 0), Vec3(3, 3, 0), 1e-9);
  ASSERT_EQ(standing->walker.waypoints_m.size(), 1u);
  EXPECT_EQ(standing->walker.name, "person_standing");

  // obstaclePathPlugin with every parameter given; the size comes from the name.
  const GazeboPerson* x = findPerson(w, "walker_x_0.4_0.6_1.7");
  ASSERT_NE(x, nullptr);
  EXPECT_TRUE(x->has_path);
  EXPECT_EQ(x->walker.mode, WalkerPathMode::kLoop);  // <loop>1
  EXPECT_DOUBLE_EQ(x->walker.speed_mps, 0.7);
  EXPECT_DOUBLE_EQ(x->walker.turn_rate_radps, 0.0);  // <orientation>0: the plugin never turns
  EXPECT_EQ(x->walker.behaviour, WalkerBehaviour::kIgnore);
  EXPECT_NEAR(x->walker.size_m.x(), 0.4, 1e-12);
  EXPECT_NEAR(x->walker.size_m.y(), 0.6, 1e-12);
  EXPECT_NEAR(x->walker.size_m.z(), 1.7, 1e-12);
  ASSERT_EQ(x->walker.waypoints_m.size(), 3u);
  EXPECT_EQ(x->walker.waypoints_m[2], Vec3(4, -10, 0));

  // obstaclePathPlugin defaults (the plugin's source): velocity 1, angular_velocity 0.8, loop 0.
  const GazeboPerson* p2 = findPerson(w, "person2");
  ASSERT_NE(p2, nullptr);
  EXPECT_TRUE(p2->has_path);
  EXPECT_EQ(p2->walker.mode, WalkerPathMode::kBackAndForth);
  EXPECT_DOUBLE_EQ(p2->walker.speed_mps, 1.0);
  EXPECT_DOUBLE_EQ(p2->walker.turn_rate_radps, 0.8);
  EXPECT_EQ(p2->walker.size_m, Vec3(0.5, 0.5, 1.8));

  const GazeboPerson* actor = findPerson(w, "actor1");
  ASSERT_NE(actor, nullptr);
  EXPECT_FALSE(actor->has_path);
  EXPECT_EQ(actor->position_m, Vec3(-3, -3, 0));

  // The only warning: <state> names a model that does not exist.
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_TRUE(contains(w.warnings[0], "basic.world")) << w.warnings[0];
  EXPECT_TRUE(contains(w.warnings[0], "'nothing'")) << w.warnings[0];
}

TEST(GazeboWorld, ExcludedModelsAreConfigurable) {
  GazeboLoadOptions o = testOptions();
  o.excluded_models.clear();
  const GazeboWorld w = loadGazeboWorld(kWorlds / "basic.world", o);
  ASSERT_NE(findModel(w, "drone"), nullptr);
  expectBox(findModel(w, "drone")->bounds, Vec3(-0.25, -0.25, 0.95), Vec3(0.25, 0.25, 1.05), 1e-6);
  o.excluded_models = {"crate*"};
  const GazeboWorld w2 = loadGazeboWorld(kWorlds / "basic.world", o);
  EXPECT_EQ(findModel(w2, "crate_a"), nullptr);
  EXPECT_EQ(findModel(w2, "crate_b"), nullptr);
}

TEST(GazeboWorld, CommentBeforeXmlDeclaration) {
  const GazeboWorld w = loadGazeboWorld(kWorlds / "comment_first.world", testOptions());
  EXPECT_EQ(w.static_mesh.triangleCount(), 12u);
}

TEST(GazeboWorld, MissingMeshWarnsOrFailsWhenStrict) {
  const fs::path file = kWorlds / "missing_mesh.world";
  const GazeboWorld w = loadGazeboWorld(file, testOptions());
  EXPECT_EQ(w.static_mesh.triangleCount(), 12u);  // the block still loads
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_TRUE(contains(w.warnings[0], file.string())) << w.warnings[0];
  EXPECT_TRUE(contains(w.warnings[0], "absent_statue.dae")) << w.warnings[0];
  GazeboLoadOptions strict = testOptions();
  strict.strict = true;
  const std::string msg = configErrorOf([&] { (void)loadGazeboWorld(file, strict); });
  EXPECT_TRUE(contains(msg, file.string())) << msg;
  EXPECT_TRUE(contains(msg, "absent_statue.dae")) << msg;
}

TEST(GazeboWorld, MissingModelWarnsOrFailsWhenStrict) {
  const fs::path file = kWorlds / "missing_model.world";
  const GazeboWorld w = loadGazeboWorld(file, testOptions());
  EXPECT_EQ(w.static_mesh.triangleCount(), 12u);
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_TRUE(contains(w.warnings[0], file.string() + ":7")) << w.warnings[0];
  EXPECT_TRUE(contains(w.warnings[0], "model://no_such_model")) << w.warnings[0];
  GazeboLoadOptions strict = testOptions();
  strict.strict = true;
  EXPECT_TRUE(
      contains(configErrorOf([&] { (void)loadGazeboWorld(file, strict); }), "no_such_model"));
}

TEST(GazeboWorld, BadInputNamesFileAndLine) {
  const GazeboLoadOptions o = testOptions();
  struct Case {
    const char* file;
    std::vector<std::string> parts;
  };
  for (const Case& c : {
           Case{"malformed.world", {"malformed.world:6", "not well-formed XML", "mismatch"}},
           Case{"no_world.sdf", {"no_world.sdf", "no <world>", "<sdf>"}},
           Case{"bad_plugin.world", {"bad_plugin.world:5", "person1", "<velocity>", "-0.5"}},
           Case{"bad_pose.world", {"bad_pose.world:5", "<pose>", "oops"}},
           Case{"does_not_exist.world", {"does_not_exist.world", "not found"}},
       }) {
    SCOPED_TRACE(c.file);
    const std::string msg = configErrorOf([&] { (void)loadGazeboWorld(kWorlds / c.file, o); });
    for (const std::string& part : c.parts) EXPECT_TRUE(contains(msg, part)) << msg;
  }
  // A file that is not XML at all.
  const fs::path mesh = test::dataDir() / "meshes" / "tetra.obj";
  const std::string msg = configErrorOf([&] { (void)loadGazeboWorld(mesh, o); });
  EXPECT_TRUE(contains(msg, mesh.string())) << msg;
}

// ---- the shared worlds ------------------------------------------------------------------------

struct SharedWorld {
  const char* file;
  std::size_t people;
};

TEST(GazeboSharedWorlds, EachLoadsWithItsPeople) {
  DEP_REQUIRE_SHARED_WORLDS();
  for (const SharedWorld& s :
       {SharedWorld{"drone_gazebo/cafe.world", 0}, SharedWorld{"drone_gazebo/maze_closed.world", 0},
        SharedWorld{"drone_gazebo/robot_field_dynamic.world", 5},
        SharedWorld{"uav_simulator/corridor/corridor_dynamic_9.world", 9},
        SharedWorld{"uav_simulator/floorplan2/floorplan2_dynamic_5.world", 5},
        SharedWorld{"uav_simulator/tunnel/tunnel_straight_dynamic_5.world", 5}}) {
    SCOPED_TRACE(s.file);
    const GazeboWorld w =
        loadGazeboWorld(test::sharedWorlds() / "worlds" / s.file, sharedOptions());
    EXPECT_EQ(w.people.size(), s.people);
    EXPECT_GT(w.static_mesh.triangleCount(), 100u);
    // The person meshes are absent, but people are dropped before their meshes are looked up,
    // and the drone model is excluded: these worlds load without a single warning.
    EXPECT_TRUE(w.warnings.empty()) << w.warnings.front();
    EXPECT_EQ(findModel(w, "drone"), nullptr);
  }
}

TEST(GazeboSharedWorlds, CafeExtentAndTables) {
  DEP_REQUIRE_SHARED_WORLDS();
  const GazeboWorld w =
      loadGazeboWorld(test::sharedWorlds() / "worlds/drone_gazebo/cafe.world", sharedOptions());
  // The cafe model is included without a <pose> (identity), so its box is cafe.dae's box from
  // gazebo-worlds.md, and the five tables (z = 0.2, 0.775 m high) lie inside it.
  expectBox(w.boundsExcluding({"ground_plane"}), Vec3(-5.09, -12.20, 0.0), Vec3(5.09, 12.20, 2.87),
            0.01);
  ASSERT_NE(findModel(w, "cafe"), nullptr);
  EXPECT_EQ(findModel(w, "cafe")->triangle_count, 23834u);
  for (const char* t : {"table1", "table2", "table3", "table4", "table5"}) {
    SCOPED_TRACE(t);
    const GazeboModelInfo* m = findModel(w, t);
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(m->triangle_count, 68u);
    EXPECT_NEAR(m->bounds.min.z(), 0.2, 1e-4);
    EXPECT_NEAR(m->bounds.max.z(), 0.975, 1e-3);
  }
  expectBox(findModel(w, "table1")->bounds, Vec3(0.5 - 0.457, -1.6 - 0.457, 0.2),
            Vec3(0.5 + 0.457, -1.6 + 0.457, 0.975), 1e-3);
  // The ground plane is kept as Gazebo has it: a 100 x 100 m plane at z = 0.
  ASSERT_NE(findModel(w, "ground_plane"), nullptr);
  expectBox(findModel(w, "ground_plane")->bounds, Vec3(-50, -50, 0), Vec3(50, 50, 0), 1e-6);
}

TEST(GazeboSharedWorlds, MazeAndFieldExtents) {
  DEP_REQUIRE_SHARED_WORLDS();
  const fs::path dir = test::sharedWorlds() / "worlds/drone_gazebo";
  const GazeboWorld maze = loadGazeboWorld(dir / "maze_closed.world", sharedOptions());
  expectBox(maze.boundsExcluding({"ground_plane"}), Vec3(-6.90, -16.58, 0.0),
            Vec3(13.80, 1.66, 2.65), 0.01);
  EXPECT_EQ(findModel(maze, "maze")->triangle_count, 1230u);
  int walls = 0;
  for (const GazeboModelInfo& m : maze.models) {
    if (m.name.rfind("nist_maze_wall_240", 0) == 0) {
      ++walls;
      EXPECT_EQ(m.triangle_count, 20u);
    }
  }
  EXPECT_EQ(walls, 7);

  const GazeboWorld field = loadGazeboWorld(dir / "robot_field_dynamic.world", sharedOptions());
  const Aabb box = field.boundsExcluding({"ground_plane"});
  // The world's inline <scale>15 15 30</scale> wins over model.sdf's 10 10 30; pose z = -1.
  EXPECT_NEAR(box.size().x(), 25.2, 0.01);
  EXPECT_NEAR(box.size().y(), 25.2, 0.01);
  EXPECT_NEAR(box.min.z(), -1.0, 1e-6);
  EXPECT_NEAR(box.max.z(), 2.3, 0.01);
  // Its people have no plugin: the launch file moved them. They all stand at one spot.
  for (const GazeboPerson& p : field.people) {
    EXPECT_FALSE(p.has_path) << p.name;
    EXPECT_NEAR(p.position_m.x(), 4.11701, 1e-5);
    EXPECT_NEAR(p.position_m.y(), 3.80613, 1e-5);
  }
}

TEST(GazeboSharedWorlds, CorridorStatePoseWins) {
  DEP_REQUIRE_SHARED_WORLDS();
  const GazeboWorld w = loadGazeboWorld(
      test::sharedWorlds() / "worlds/uav_simulator/corridor/corridor_dynamic_9.world",
      sharedOptions());
  const GazeboModelInfo* corridor = findModel(w, "corridor");
  ASSERT_NE(corridor, nullptr);
  EXPECT_TRUE(corridor->pose_from_state);
  // <model><pose> says 8.737 -0.276; <state> says 20 0. Walls 41.15 m long, 5 m apart.
  expectBox(corridor->bounds, Vec3(-0.575, -2.575, 0), Vec3(40.575, 2.575, 2.5), 1e-3);
  // box_1_1_2_0 has its <state> entry commented out: its own <pose> is used.
  const GazeboModelInfo* box0 = findModel(w, "box_1_1_2_0");
  ASSERT_NE(box0, nullptr);
  EXPECT_FALSE(box0->pose_from_state);
  expectBox(box0->bounds, Vec3(23.4315 - 0.85 - 0.505, 3.3 - 1.44 - 0.5, 0),
            Vec3(23.4315 - 0.85 + 0.505, 3.3 - 1.44 + 0.5, 2), 1e-3);
}

TEST(GazeboSharedWorlds, ObstaclePathWalkers) {
  DEP_REQUIRE_SHARED_WORLDS();
  const fs::path dir = test::sharedWorlds() / "worlds/uav_simulator";
  const GazeboWorld corridor =
      loadGazeboWorld(dir / "corridor/corridor_dynamic_9.world", sharedOptions());
  const GazeboPerson* p1 = findPerson(corridor, "person1_0.5_0.5_1.8");
  ASSERT_NE(p1, nullptr);
  EXPECT_TRUE(p1->has_path);
  EXPECT_EQ(p1->walker.mode, WalkerPathMode::kBackAndForth);
  EXPECT_DOUBLE_EQ(p1->walker.speed_mps, 0.5);
  EXPECT_DOUBLE_EQ(p1->walker.turn_rate_radps, 0.8);
  ASSERT_EQ(p1->walker.waypoints_m.size(), 2u);
  EXPECT_EQ(p1->walker.waypoints_m[0], Vec3(1, 1, 0));
  EXPECT_EQ(p1->walker.waypoints_m[1], Vec3(3, 1, 0));

  const GazeboWorld floorplan =
      loadGazeboWorld(dir / "floorplan2/floorplan2_dynamic_5.world", sharedOptions());
  const GazeboPerson* f1 = findPerson(floorplan, "person1_0.5_0.5_1.8");
  ASSERT_NE(f1, nullptr);
  EXPECT_DOUBLE_EQ(f1->walker.speed_mps, 0.5);
  ASSERT_EQ(f1->walker.waypoints_m.size(), 3u);
  EXPECT_EQ(f1->walker.waypoints_m[2], Vec3(-4, 8, 0));
}

// obstaclePathPlugin times each leg as int(distance / velocity) seconds; we time it exactly
// (distance / speed). On every shipped world each leg is a whole number of seconds, so the
// truncation changes nothing there: this test pins that down.
TEST(GazeboSharedWorlds, PluginTruncationIsMootOnShippedWorlds) {
  DEP_REQUIRE_SHARED_WORLDS();
  const fs::path dir = test::sharedWorlds() / "worlds/uav_simulator";
  int legs = 0;
  for (const char* f :
       {"corridor/corridor_dynamic_9.world", "floorplan2/floorplan2_dynamic_5.world",
        "tunnel/tunnel_straight_dynamic_5.world"}) {
    const GazeboWorld w = loadGazeboWorld(dir / f, sharedOptions());
    for (const GazeboPerson& p : w.people) {
      const auto& wp = p.walker.waypoints_m;
      for (std::size_t i = 0; i + 1 < wp.size(); ++i) {
        const double t = (wp[i + 1] - wp[i]).norm() / p.walker.speed_mps;
        EXPECT_NEAR(t, std::round(t), 1e-9) << f << " " << p.name << " leg " << i;
        EXPECT_GE(t, 1.0);  // never a zero-second (teleport) leg
        ++legs;
      }
    }
  }
  EXPECT_GT(legs, 15);
}

}  // namespace
}  // namespace dep
