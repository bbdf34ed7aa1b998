// The scenario file loader: every field of docs/scenario-format.md, and bad input with messages
// that name the file, the line and the field.
#include <gtest/gtest.h>

#include <numbers>
#include <string>
#include <vector>

#include "dep/io/scenario_loader.h"
#include "test_io_util.h"

namespace dep {
namespace {
namespace fs = std::filesystem;
using test::configErrorOf;
using test::contains;

const fs::path kScenarios = test::dataDir() / "scenarios";

// A valid scenario; the error tests change one thing. Line numbers: 1 name, 2 bounds, 3 start,
// 4 geometry, 5 the floor.
const std::string kValid = R"(name: t
bounds: {min: [-2, -2, 0], max: [2, 2, 2]}
start: {position: [0, 0, 1]}
geometry:
  - box: {size: [4, 4, 0.1], pose: {position: [0, 0, -0.05]}}
)";

Scenario loadInline(const std::string& yaml, const ScenarioLoadOptions& o = test::loadOptions()) {
  return loadScenarioText(yaml, "inline.yaml", kScenarios, o);
}

std::string errorOf(const std::string& yaml, const ScenarioLoadOptions& o = test::loadOptions()) {
  return configErrorOf([&] { (void)loadInline(yaml, o); });
}

/// Expects loading `yaml` to fail with a message containing every part.
void expectError(const std::string& yaml, const std::vector<std::string>& parts) {
  const std::string msg = errorOf(yaml);
  for (const std::string& part : parts) {
    EXPECT_TRUE(contains(msg, part)) << "missing \"" << part << "\" in: " << msg;
  }
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

// ---- valid files --------------------------------------------------------------------------------

TEST(ScenarioLoader, MinimalInlineScenarioUsesDefaults) {
  const Scenario s = loadInline(kValid);
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.source, "inline.yaml");
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.world.static_mesh.triangleCount(), 12u);
  EXPECT_TRUE(s.world.walkers.empty());
  EXPECT_TRUE(s.world.warnings.empty());
  EXPECT_DOUBLE_EQ(s.start.yaw_rad, 0.0);
  EXPECT_DOUBLE_EQ(s.map_resolution_m, 0.2);
  EXPECT_EQ(s.robot.size_m, RobotParams().size_m);
  EXPECT_EQ(s.sensor.width_px, CameraParams().width_px);
}

TEST(ScenarioLoader, RoomUsesEveryField) {
  const fs::path file = kScenarios / "room.yaml";
  const Scenario s = loadScenarioFile(file, test::loadOptions());
  EXPECT_EQ(s.name, "test_room");
  EXPECT_EQ(s.source, file.string());
  EXPECT_EQ(s.description, "A 10 x 8 x 3 m room with furniture, a mesh and two walkers");
  EXPECT_EQ(s.bounds.min, Vec3(-5, -4, 0));
  EXPECT_EQ(s.bounds.max, Vec3(5, 4, 3));
  EXPECT_EQ(s.start.position_m, Vec3(-3, -2, 1));
  EXPECT_NEAR(s.start.yaw_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(s.map_resolution_m, 0.25);
  // plane 2 + 4 walls x 12 + cylinder 4*24 + sphere 2*16*7 + box 12 + two tetrahedra 4 + 4.
  EXPECT_EQ(s.world.static_mesh.triangleCount(), 2u + 48 + 96 + 224 + 12 + 4 + 4);
  const Aabb b = s.world.static_mesh.bounds();
  EXPECT_NEAR(b.min.x(), -5.1, 1e-5);
  EXPECT_NEAR(b.max.y(), 4.1, 1e-5);
  EXPECT_NEAR(b.max.z(), 3.0, 1e-5);
  EXPECT_TRUE(s.world.warnings.empty());

  ASSERT_EQ(s.world.walkers.size(), 2u);
  const WalkerSpec& w1 = s.world.walkers[0];
  EXPECT_EQ(w1.name, "w1");
  ASSERT_EQ(w1.waypoints_m.size(), 3u);
  EXPECT_EQ(w1.waypoints_m[2], Vec3(1, -1, 0));  // [x, y]: base on z = 0
  EXPECT_EQ(w1.mode, WalkerPathMode::kLoop);
  EXPECT_DOUBLE_EQ(w1.speed_mps, 0.6);
  EXPECT_DOUBLE_EQ(w1.turn_rate_radps, 1.5);
  EXPECT_EQ(w1.size_m, Vec3(0.4, 0.4, 1.7));
  EXPECT_EQ(w1.behaviour, WalkerBehaviour::kYield);
  EXPECT_DOUBLE_EQ(w1.yield_radius_m, 1.5);
  EXPECT_DOUBLE_EQ(w1.start_delay_s, 2.0);
  const WalkerSpec& w2 = s.world.walkers[1];  // defaults
  EXPECT_EQ(w2.mode, WalkerPathMode::kBackAndForth);
  EXPECT_DOUBLE_EQ(w2.speed_mps, 0.8);
  EXPECT_DOUBLE_EQ(w2.turn_rate_radps, 2.0);
  EXPECT_EQ(w2.size_m, Vec3(0.5, 0.5, 1.8));
  EXPECT_EQ(w2.behaviour, WalkerBehaviour::kIgnore);
  EXPECT_DOUBLE_EQ(w2.yield_radius_m, 1.0);
  EXPECT_DOUBLE_EQ(w2.start_delay_s, 0.0);
  for (const WalkerSpec& w : s.world.walkers) EXPECT_NO_THROW(w.validate(w.name));

  EXPECT_EQ(s.robot.size_m, Vec3(0.5, 0.5, 0.2));
  EXPECT_DOUBLE_EQ(s.robot.max_speed_mps, 0.5);
  EXPECT_DOUBLE_EQ(s.robot.max_yaw_rate_radps, 1.0);
  EXPECT_DOUBLE_EQ(s.robot.max_accel_mps2, 0.8);
  EXPECT_DOUBLE_EQ(s.robot.max_yaw_accel_radps2, 2.0);
  // preset paper (640 x 480 at 30 Hz), then the overrides.
  EXPECT_EQ(s.sensor.width_px, 320);
  EXPECT_EQ(s.sensor.height_px, 480);
  EXPECT_DOUBLE_EQ(s.sensor.rate_hz, 30.0);
  EXPECT_DOUBLE_EQ(s.sensor.hfov_deg, 90.0);
  EXPECT_DOUBLE_EQ(s.sensor.vfov_deg, 77.4);
  EXPECT_DOUBLE_EQ(s.sensor.range_m, 5.0);
  EXPECT_DOUBLE_EQ(s.sensor.noise_stddev_m, 0.01);
  EXPECT_EQ(s.sensor.mount_offset_m, Vec3(0.1, 0, 0));
}

TEST(ScenarioLoader, PosesAreApplied) {
  // A 2 x 1 x 1 box turned 90 deg about z and raised: 1 x 2 x 1 in the world.
  const Scenario s = loadInline(
      kValid + R"(  - box: {size: [2, 1, 0.5], pose: {position: [1, 1, 1], rpy_deg: [0, 0, 90]}}
)");
  Aabb box;
  for (std::size_t t = 12; t < 24; ++t) {
    for (const Vec3& p : s.world.static_mesh.triangle(t)) box.extend(p);
  }
  EXPECT_NEAR(box.min.x(), 0.5, 1e-6);
  EXPECT_NEAR(box.max.x(), 1.5, 1e-6);
  EXPECT_NEAR(box.min.y(), 0.0, 1e-6);
  EXPECT_NEAR(box.max.y(), 2.0, 1e-6);
  EXPECT_NEAR(box.min.z(), 0.75, 1e-6);
}

TEST(ScenarioLoader, GazeboWorldBindingAndOverrides) {
  const fs::path file = kScenarios / "gazebo_basic.yaml";
  std::vector<std::string> logged;
  ScenarioLoadOptions o = test::loadOptions();
  o.log = LogSink([&](LogLevel level, std::string_view m) {
    if (level == LogLevel::kWarning) logged.emplace_back(m);
  });
  const Scenario s = loadScenarioFile(file, o);
  // basic.world's 366 triangles (shifted by +100 m) plus actor1 standing as a 12-triangle box.
  EXPECT_EQ(s.world.static_mesh.triangleCount(), 366u + 12);
  ASSERT_EQ(s.world.walkers.size(), 3u);
  // World order; the bound person takes the scenario's waypoints and the defaults.
  const WalkerSpec& standing = s.world.walkers[0];
  EXPECT_EQ(standing.name, "person_standing");
  ASSERT_EQ(standing.waypoints_m.size(), 2u);
  EXPECT_EQ(standing.waypoints_m[0], Vec3(103, 3, 0));
  EXPECT_DOUBLE_EQ(standing.speed_mps, 0.8);
  // Renamed, speed overridden; the rest (path, loop, no turning, size) comes from the world,
  // moved by the item's pose.
  const WalkerSpec& renamed = s.world.walkers[1];
  EXPECT_EQ(renamed.name, "renamed_walker");
  EXPECT_DOUBLE_EQ(renamed.speed_mps, 0.3);
  EXPECT_EQ(renamed.mode, WalkerPathMode::kLoop);
  EXPECT_DOUBLE_EQ(renamed.turn_rate_radps, 0.0);
  EXPECT_EQ(renamed.size_m, Vec3(0.4, 0.6, 1.7));
  ASSERT_EQ(renamed.waypoints_m.size(), 3u);
  EXPECT_EQ(renamed.waypoints_m[0], Vec3(100, -8, 0));
  // Unbound, with its own path.
  const WalkerSpec& p2 = s.world.walkers[2];
  EXPECT_EQ(p2.name, "person2");
  EXPECT_EQ(p2.waypoints_m[1], Vec3(94, -12, 0));
  for (const WalkerSpec& w : s.world.walkers) EXPECT_NO_THROW(w.validate(w.name));

  // Two warnings (actor1 left standing; <state> names a missing model), each naming the
  // scenario file and the world file, also sent to the log sink.
  ASSERT_EQ(s.world.warnings.size(), 2u);
  EXPECT_EQ(logged, s.world.warnings);
  for (const std::string& w : s.world.warnings) {
    EXPECT_TRUE(contains(w, file.string())) << w;
    EXPECT_TRUE(contains(w, "basic.world")) << w;
  }
  EXPECT_TRUE(contains(s.world.warnings[0] + s.world.warnings[1], "actor1"));
}

TEST(ScenarioLoader, MissingMeshWarnsOrFailsWhenStrict) {
  const fs::path file = kScenarios / "missing_mesh.yaml";
  const Scenario s = loadScenarioFile(file, test::loadOptions());
  ASSERT_EQ(s.world.warnings.size(), 1u);
  EXPECT_TRUE(contains(s.world.warnings[0], file.string() + ":7: geometry[1].mesh.file"))
      << s.world.warnings[0];
  EXPECT_TRUE(contains(s.world.warnings[0], "no_such_statue.stl")) << s.world.warnings[0];
  EXPECT_EQ(s.world.static_mesh.triangleCount(), 2u);
  const std::string msg =
      configErrorOf([&] { (void)loadScenarioFile(file, test::loadOptions(/*strict=*/true)); });
  EXPECT_TRUE(contains(msg, file.string() + ":7: geometry[1].mesh.file")) << msg;
  EXPECT_TRUE(contains(msg, "no_such_statue.stl")) << msg;
}

// ---- bad input ----------------------------------------------------------------------------------

TEST(ScenarioLoaderErrors, MalformedYaml) {
  expectError("name: t\nbounds: {min: [1, 2\nstart: x\n", {"inline.yaml:", "invalid YAML"});
  expectError("- just\n- a list\n", {"inline.yaml", "expected a map of scenario fields"});
  expectError("", {"inline.yaml", "expected a map"});
}

TEST(ScenarioLoaderErrors, UnknownFields) {
  expectError(kValid + "colour: red\n", {"inline.yaml:6: colour: unknown field", "bounds"});
  expectError(replaced(kValid, "size: [4, 4, 0.1]", "size: [4, 4, 0.1], colour: 1"),
              {"inline.yaml:5: geometry[0].box.colour: unknown field"});
  expectError(replaced(kValid, "position: [0, 0, 1]", "position: [0, 0, 1], yaw: 3"),
              {"inline.yaml:3: start.yaw: unknown field", "yaw_deg"});
  expectError(kValid + "name: again\n", {"inline.yaml:6: name: field given twice"});
}

TEST(ScenarioLoaderErrors, NanAndInfinity) {
  expectError(replaced(kValid, "min: [-2, -2, 0]", "min: [.nan, -2, 0]"),
              {"inline.yaml:2: bounds.min: expected 3 finite numbers, got [.nan, -2, 0]"});
  expectError(replaced(kValid, "position: [0, 0, 1]", "position: [0, 0, 1], yaw_deg: .inf"),
              {"inline.yaml:3: start.yaw_deg: expected a finite number, got .inf"});
  expectError(kValid + "map_resolution_m: -.inf\n",
              {"inline.yaml:6: map_resolution_m: expected a finite number > 0"});
}

TEST(ScenarioLoaderErrors, MissingAndMistypedFields) {
  expectError(replaced(kValid, "start: {position: [0, 0, 1]}\n", ""),
              {"inline.yaml:1: start: required field is missing"});
  expectError(replaced(kValid, "max: [2, 2, 2]", "maxi: [2, 2, 2]"),
              {"inline.yaml:2: bounds.maxi: unknown field"});
  expectError(replaced(kValid, "bounds: {min: [-2, -2, 0], max: [2, 2, 2]}", "bounds: 5"),
              {"inline.yaml:2: bounds: expected a map, got 5"});
  expectError(replaced(kValid, "size: [4, 4, 0.1]", "size: [4, 0, 0.1]"),
              {"inline.yaml:5: geometry[0].box.size: expected 3 numbers > 0, got [4, 0, 0.1]"});
  expectError(replaced(kValid, "size: [4, 4, 0.1]", "size: [4, 4]"),
              {"geometry[0].box.size: expected 3 numbers > 0, got [4, 4]"});
  expectError(replaced(kValid, "name: t", "name: my scenario"), {"inline.yaml:1: name: expected"});
  expectError(kValid + "  - sphere: {radius: 1}\n    box: {size: [1, 1, 1]}\n",
              {"inline.yaml:6: geometry[1]: expected exactly one geometry kind"});
  expectError(kValid + "  - name: nothing\n", {"geometry[1]: expected one of the geometry kinds"});
  expectError(kValid + "sensor: {hfov_deg: 200}\n",
              {"inline.yaml:6: sensor.hfov_deg: expected a number in [1, 179], got 200"});
  expectError(kValid + "sensor: {width_px: 160.5}\n",
              {"inline.yaml:6: sensor.width_px: expected an integer in [1, 8192]"});
  expectError(kValid + "sensor: {preset: fancy}\n", {"sensor.preset: expected default or paper"});
  expectError(kValid + "robot: {max_speed_mps: 0}\n",
              {"inline.yaml:6: robot.max_speed_mps: expected a number > 0, got 0"});
  expectError(kValid + "map_resolution_m: 0.00001\n", {"map_resolution_m: too fine"});
}

TEST(ScenarioLoaderErrors, MissingScenarioFile) {
  const fs::path file = kScenarios / "no_such_scenario.yaml";
  const std::string msg = configErrorOf([&] { (void)loadScenarioFile(file, test::loadOptions()); });
  EXPECT_TRUE(contains(msg, file.string())) << msg;
  EXPECT_TRUE(contains(msg, "not found")) << msg;
}

TEST(ScenarioLoaderErrors, PathsAndVariables) {
  expectError(kValid + "  - mesh: {file: \"${NOPE}/x.stl\"}\n",
              {"inline.yaml:6: geometry[1].mesh.file", "unknown variable ${NOPE}"});
  // Built-in scenarios have no folder: relative paths and ${SCENARIO_DIR} are errors there.
  const auto builtin = [](const std::string& yaml) {
    return configErrorOf(
        [&] { (void)loadScenarioText(yaml, "builtin:x", {}, test::loadOptions()); });
  };
  EXPECT_TRUE(contains(builtin(kValid + "  - mesh: {file: a.stl}\n"),
                       "builtin:x:6: geometry[1].mesh.file: relative path"));
  EXPECT_TRUE(contains(builtin(kValid + "  - mesh: {file: \"${SCENARIO_DIR}/a.stl\"}\n"),
                       "${SCENARIO_DIR} has no meaning in a built-in scenario"));
  // A mesh that exists but is not a mesh is an error even without strict.
  expectError(kValid + "  - mesh: {file: ../meshes/garbage.dae}\n",
              {"inline.yaml:6: geometry[1].mesh.file", "garbage.dae", "cannot read mesh"});
}

TEST(ScenarioLoaderErrors, EmptyWorld) {
  expectError(
      replaced(kValid, "geometry:\n  - box: {size: [4, 4, 0.1], pose: {position: [0, 0, -0.05]}}\n",
               "geometry: []\n"),
      {"inline.yaml:4: geometry: the world has no triangles"});
  // Only a missing mesh: a warning, and then nothing is left.
  expectError(replaced(kValid, "  - box: {size: [4, 4, 0.1], pose: {position: [0, 0, -0.05]}}\n",
                       "  - mesh: {file: missing.stl}\n"),
              {"inline.yaml:5: geometry: the world has no triangles"});
}

TEST(ScenarioLoaderErrors, StartPose) {
  // Inside an obstacle: the robot box (0.4 x 0.4 x 0.3) overlaps a box 0.3 m away from it.
  expectError(kValid +
                  "  - name: blocker\n    box: {size: [0.5, 0.5, 0.5], pose: {position: "
                  "[0.4, 0, 1]}}\n",
              {"inline.yaml:3: start.position", "intersects the world geometry",
               "geometry[1] (box 'blocker')"});
  // Just clear of the same box: loads.
  EXPECT_NO_THROW((void)loadInline(
      kValid + "  - box: {size: [0.5, 0.5, 0.5], pose: {position: [0.46, 0, 1]}}\n"));
  expectError(replaced(kValid, "position: [0, 0, 1]", "position: [5, 0, 1]"),
              {"inline.yaml:3: start.position", "outside the bounds"});
  expectError(replaced(kValid, "max: [2, 2, 2]", "max: [2, -2, 2]"),
              {"inline.yaml:2: bounds: min must be < max on every axis"});
  expectError(kValid + "walkers:\n  - name: w\n    waypoints: [[0.2, 0], [1.5, 1.5]]\n",
              {"start.position", "overlaps walker 'w'"});
}

TEST(ScenarioLoaderErrors, MalformedWorldXml) {
  expectError(
      kValid + "  - gazebo_world: {file: ../worlds/malformed.world}\n",
      {"inline.yaml:6: geometry[1].gazebo_world.file", "malformed.world:6", "not well-formed XML"});
  expectError(kValid + "  - gazebo_world: {file: ../worlds/none.world}\n",
              {"inline.yaml:6: geometry[1].gazebo_world.file", "none.world", "not found"});
}

const std::string kWithWorld =
    kValid +
    "  - gazebo_world: {file: ../worlds/basic.world, model_paths: [../worlds/models], pose: "
    "{position: [100, 0, 0]}}\n";

TEST(ScenarioLoaderErrors, Walkers) {
  // Unknown model: the message lists the people that exist.
  expectError(kWithWorld + "walkers:\n  - model: ghost_person\n",
              {"inline.yaml:8: walkers[0].model: no person named 'ghost_person'", "person_standing",
               "walker_x_0.4_0.6_1.7", "person2", "actor1"});
  expectError(kValid + "walkers:\n  - model: somebody\n", {"they have no people"});
  expectError(kValid +
                  "walkers:\n  - name: w\n    waypoints: [[1, 1], [1, -1]]\n    speed_mps: "
                  "-1\n",
              {"inline.yaml:9: walkers[0].speed_mps: expected a number > 0, got -1"});
  expectError(kValid + "walkers:\n  - waypoints: [[1, 1], [1, -1]]\n",
              {"inline.yaml:7: walkers[0].name: required field is missing"});
  expectError(kValid + "walkers:\n  - name: w\n", {"walkers[0].waypoints: required field"});
  expectError(kValid + "walkers:\n  - name: w\n    waypoints: [[1, 1]]\n",
              {"inline.yaml:8: walkers[0].waypoints: expected a list of at least 2 points"});
  expectError(kValid + "walkers:\n  - name: w\n    waypoints: [[1, 1], [1, 1], [1, -1]]\n",
              {"walkers[0].waypoints: waypoints 0 and 1 are the same point"});
  expectError(kValid +
                  "walkers:\n  - name: w\n    waypoints: [[1, 1], [1, -1], [-1, -1], [1, "
                  "1]]\n    mode: loop\n",
              {"walkers[0].waypoints: in mode loop the last waypoint must differ"});
  expectError(kValid + "walkers:\n  - name: w\n    waypoints: [[1, 1, 0, 4], [1, -1]]\n",
              {"walkers[0].waypoints[0]: expected 2 or 3 numbers"});
  expectError(kValid +
                  "walkers:\n  - name: w\n    waypoints: [[1, 1], [1, -1]]\n    mode: "
                  "circle\n",
              {"walkers[0].mode: expected loop or back_and_forth"});
  expectError(kValid +
                  "walkers:\n  - name: w\n    waypoints: [[1, 1], [1, -1]]\n    behaviour: "
                  "run\n",
              {"walkers[0].behaviour: expected ignore or yield"});
  expectError(kValid +
                  "walkers:\n  - name: w\n    waypoints: [[1, 1], [1, -1]]\n  - name: w\n"
                  "    waypoints: [[-1, 1], [-1, -1]]\n",
              {"inline.yaml:9: walkers: duplicate walker name 'w'"});
  expectError(kWithWorld +
                  "walkers:\n  - model: person_standing\n    waypoints: [[1, 1], [1, "
                  "-1]]\n  - model: person_standing\n    waypoints: [[1, 1], [1, -1]]\n",
              {"walkers[1].model: person 'person_standing' is already bound by walkers[0]"});
  expectError(kWithWorld + "walkers:\n  - model: actor1\n",
              {"walkers[0].waypoints: required: person 'actor1' has no path in its world"});
  // A scenario walker may not take the name of a world person.
  expectError(kWithWorld + "walkers:\n  - name: person2\n    waypoints: [[1, 1], [1, -1]]\n",
              {"duplicate walker name 'person2'"});
}

}  // namespace
}  // namespace dep
