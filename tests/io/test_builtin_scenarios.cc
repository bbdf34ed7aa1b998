// The built-in scenarios: embedded copies of scenarios/*.yaml; every one of them loads.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "dep/io/builtin_scenarios.h"
#include "dep/io/scenario_loader.h"
#include "test_io_util.h"

namespace dep {
namespace {
namespace fs = std::filesystem;
using test::configErrorOf;
using test::contains;

const fs::path kScenarioDir = fs::path(DEP_SOURCE_DIR) / "scenarios";

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(BuiltinScenarios, EmbedEveryScenarioFileVerbatim) {
  std::set<std::string> on_disk;
  for (const auto& entry : fs::directory_iterator(kScenarioDir)) {
    if (entry.path().extension() == ".yaml") on_disk.insert(entry.path().stem().string());
  }
  std::set<std::string> embedded;
  for (const BuiltinScenarioInfo& b : builtinScenarios()) embedded.insert(b.name);
  // If this fails after adding or editing a file, the build did not re-embed: re-run CMake.
  EXPECT_EQ(embedded, on_disk);
  for (const std::string& name : on_disk) {
    const auto text = builtinScenarioText(name);
    ASSERT_TRUE(text.has_value()) << name;
    EXPECT_EQ(*text, readFile(kScenarioDir / (name + ".yaml"))) << name;
  }
  EXPECT_FALSE(builtinScenarioText("no_such_builtin").has_value());
}

TEST(BuiltinScenarios, InfoIsConsistent) {
  const std::vector<BuiltinScenarioInfo> all = builtinScenarios();
  for (std::size_t i = 0; i < all.size(); ++i) {
    const BuiltinScenarioInfo& b = all[i];
    SCOPED_TRACE(b.name);
    EXPECT_FALSE(b.description.empty());
    const std::string text = *builtinScenarioText(b.name);
    EXPECT_EQ(b.group, contains(text, "${DEP_WORLDS_DIR}") ? "gazebo" : "builtin");
    if (i > 0) {  // "builtin" first, each group sorted by name
      const BuiltinScenarioInfo& a = all[i - 1];
      EXPECT_TRUE(a.group < b.group || (a.group == b.group && a.name < b.name));
    }
  }
}

// The one place that proves every shipped scenario file is valid.
TEST(BuiltinScenarios, EveryScenarioLoads) {
  int loaded = 0;
  for (const BuiltinScenarioInfo& b : builtinScenarios()) {
    SCOPED_TRACE(b.name);
    if (b.group == "gazebo" && !test::haveSharedWorlds()) continue;
    Scenario s;
    ASSERT_NO_THROW(s = loadScenario(b.name, test::loadOptions())) <<
        [&] { return configErrorOf([&] { (void)loadScenario(b.name, test::loadOptions()); }); }();
    ++loaded;
    EXPECT_EQ(s.name, b.name);  // the name field matches the file name
    EXPECT_EQ(s.source, "builtin:" + b.name);
    EXPECT_EQ(s.description, b.description);
    EXPECT_FALSE(s.world.static_mesh.empty());
    EXPECT_TRUE(s.world.warnings.empty()) << s.world.warnings.front();
    for (const WalkerSpec& w : s.world.walkers) EXPECT_NO_THROW(w.validate(w.name)) << w.name;
    // Strict mode accepts every shipped scenario too.
    EXPECT_NO_THROW((void)loadScenario(b.name, test::loadOptions(/*strict=*/true)));
  }
  if (loaded == 0) GTEST_SKIP() << "no built-in scenario could be loaded here";
}

TEST(BuiltinScenarios, LoadFromAnyFolder) {
  const fs::path before = fs::current_path();
  fs::current_path(fs::temp_directory_path());
  int loaded = 0;
  for (const BuiltinScenarioInfo& b : builtinScenarios()) {
    if (b.group != "builtin") continue;
    EXPECT_NO_THROW((void)loadScenario(b.name, test::loadOptions())) << b.name;
    ++loaded;
  }
  fs::current_path(before);
  if (loaded == 0) GTEST_SKIP() << "no primitive-only built-in scenario yet";
}

TEST(BuiltinScenarios, NameOrPath) {
  // A path loads the file; an unknown name lists the built-ins.
  const fs::path file = test::dataDir() / "scenarios" / "room.yaml";
  EXPECT_EQ(loadScenario(file.string(), test::loadOptions()).source, file.string());
  const std::string msg =
      configErrorOf([] { (void)loadScenario("no_such_scenario", test::loadOptions()); });
  EXPECT_TRUE(contains(msg, "no_such_scenario")) << msg;
  for (const BuiltinScenarioInfo& b : builtinScenarios()) EXPECT_TRUE(contains(msg, b.name)) << msg;
}

// ---- the six Gazebo scenarios -------------------------------------------------------------------

TEST(GazeboScenarios, PaperStartsAndPeople) {
  DEP_REQUIRE_SHARED_WORLDS();
  struct Case {
    const char* name;
    Vec3 start;
    std::size_t walkers;
  };
  for (const Case& c : {Case{"gazebo_cafe", {0.3, 6, 1}, 0}, Case{"gazebo_maze", {11, 0, 1}, 0},
                        Case{"gazebo_field", {0, 0, 1}, 5}, Case{"uav_corridor", {0, 0, 1}, 9},
                        Case{"uav_floorplan2", {0, 0, 1}, 5}, Case{"uav_tunnel", {0, 0, 1}, 5}}) {
    SCOPED_TRACE(c.name);
    const Scenario s = loadScenario(c.name, test::loadOptions());
    EXPECT_EQ(s.start.position_m, c.start);
    EXPECT_EQ(s.world.walkers.size(), c.walkers);
    // The bounds hold the whole world except the 100 x 100 m ground plane (and the field's base,
    // 1 m below ground).
    const Aabb b = s.world.static_mesh.bounds();
    EXPECT_LE(s.bounds.min.z(), std::max(b.min.z(), 0.0));
    EXPECT_GE(s.bounds.max.z(), b.max.z() - 0.51);  // the tunnel's end wall is 8.5 m high
  }
}

TEST(GazeboScenarios, FieldWalkersFollowTheLaunchFile) {
  DEP_REQUIRE_SHARED_WORLDS();
  const Scenario s = loadScenario("gazebo_field", test::loadOptions());
  ASSERT_EQ(s.world.walkers.size(), 5u);
  const std::vector<std::vector<Vec3>> expected = {{{5, 5, 0}, {5, -6, 0}, {-2, -8, 0}, {-6, 6, 0}},
                                                   {{-4, 4, 0}, {-1, -4, 0}},
                                                   {{11, 5, 0}, {11, -8, 0}},
                                                   {{-5, 10, 0}, {8, 10, 0}},
                                                   {{-8, -11, 0}, {8, -11, 0}}};
  for (std::size_t i = 0; i < 5; ++i) {
    const WalkerSpec& w = s.world.walkers[i];
    SCOPED_TRACE(w.name);
    EXPECT_EQ(w.name,
              i == 0 ? std::string("person_walking") : "person_walking" + std::to_string(i));
    EXPECT_EQ(w.waypoints_m, expected[i]);
    EXPECT_EQ(w.mode, WalkerPathMode::kLoop);  // field_motion.py's cyclic index
    EXPECT_DOUBLE_EQ(w.speed_mps, 0.8);
    EXPECT_DOUBLE_EQ(w.turn_rate_radps, 2.0);
    EXPECT_EQ(w.behaviour, WalkerBehaviour::kIgnore);
  }
}

TEST(GazeboScenarios, UavWalkersComeFromTheWorld) {
  DEP_REQUIRE_SHARED_WORLDS();
  const Scenario s = loadScenario("uav_tunnel", test::loadOptions());
  ASSERT_EQ(s.world.walkers.size(), 5u);
  for (const WalkerSpec& w : s.world.walkers) {
    EXPECT_DOUBLE_EQ(w.speed_mps, 0.5) << w.name;
    EXPECT_DOUBLE_EQ(w.turn_rate_radps, 0.8) << w.name;
    EXPECT_EQ(w.mode, WalkerPathMode::kBackAndForth) << w.name;
  }
  EXPECT_EQ(s.world.walkers[3].waypoints_m.back(), Vec3(44.5, 0, 0));
}

}  // namespace
}  // namespace dep
