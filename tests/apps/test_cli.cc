// Runs the `dep` executable as a user would and checks exit codes, messages and output files.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli_run.h"
#include "dep/core/files.h"

namespace {

using dep::cli_test::Result;
using dep::cli_test::run;

std::string data(const std::string& name) { return std::string(DEP_TEST_DATA_DIR) + "/" + name; }

std::filesystem::path scratch(const std::string& name) {
  return dep::cli_test::scratch("dep_test_cli", name);
}

TEST(Cli, HelpListsEverySubcommand) {
  const Result r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* sub : {"scenarios", "world", "fly", "explore", "bench", "report", "planners"}) {
    EXPECT_NE(r.output.find(sub), std::string::npos) << sub;
  }
  const Result w = run("world render --help");
  EXPECT_EQ(w.exit_code, 0);
  EXPECT_NE(w.output.find("--out"), std::string::npos);
  EXPECT_EQ(run("--version").exit_code, 0);
}

TEST(Cli, ScenariosListsTheBuiltIns) {
  const Result r = run("scenarios --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  std::set<std::string> names;
  for (const auto& s : j) names.insert(s["name"].get<std::string>());
  for (const char* n : {"cafe", "maze", "office", "auditorium", "tunnel", "field"}) {
    EXPECT_TRUE(names.count(n)) << n;
  }
}

TEST(Cli, WorldInfoJsonDescribesTheScenario) {
  const Result r = run("world info " + data("good_room.yaml") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["name"], "cli_room");
  EXPECT_GT(j["triangles"].get<int>(), 12 * 6);
  EXPECT_EQ(j["walkers"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["start"]["position"][0].get<double>(), -1.5);
}

struct BadInput {
  const char* file;
  const char* expect;  // part of the message
};

class CliBadScenario : public testing::TestWithParam<BadInput> {};

TEST_P(CliBadScenario, FailsWithAMessageNamingTheFile) {
  const Result r = run("--strict world info " + data(GetParam().file));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(GetParam().file), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(GetParam().expect), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
}

INSTANTIATE_TEST_SUITE_P(Inputs, CliBadScenario,
                         testing::Values(BadInput{"malformed.yaml", "malformed.yaml:"},
                                         BadInput{"unknown_field.yaml", "colour"},
                                         BadInput{"nan_value.yaml", "bounds"},
                                         BadInput{"missing_mesh.yaml", "no_such_mesh.dae"},
                                         BadInput{"empty_world.yaml", "empty"},
                                         BadInput{"start_in_obstacle.yaml", "start"},
                                         BadInput{"does_not_exist.yaml", "does_not_exist.yaml"}),
                         [](const testing::TestParamInfo<BadInput>& param_info) {
                           std::string name = param_info.param.file;
                           return name.substr(0, name.find('.'));
                         });

TEST(Cli, MissingMeshIsAWarningWithoutStrict) {
  const Result r = run("world info " + data("missing_mesh.yaml"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no_such_mesh.dae"), std::string::npos) << r.output;
}

TEST(Cli, BadFlagsAreRejected) {
  EXPECT_NE(run("fly cafe --out /tmp/x").exit_code, 0);  // --path is required
  EXPECT_NE(run("world render cafe --out /tmp/x.png --mode sideways").exit_code, 0);
  EXPECT_NE(run("fly cafe --path x.csv --out /tmp/x --max-time -3").exit_code, 0);
  EXPECT_NE(run("no-such-command").exit_code, 0);
}

TEST(Cli, FlyWritesEveryOutput) {
  const auto out = scratch("fly_room");
  const Result r = run("fly " + data("good_room.yaml") + " --path " + data("room_path.csv") +
                       " --out " + out.string() + " --seed 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"metrics.json", "coverage.csv", "trajectory.csv", "map.bt"}) {
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  }
  const auto j = nlohmann::json::parse(dep::readFile(out / "metrics.json"));
  EXPECT_EQ(j["status"], "complete");
  EXPECT_EQ(j["mode"], "fly");
  EXPECT_GT(j["coverage_final"].get<double>(), 0.5);
  EXPECT_EQ(j["collisions"]["static"], 0);
  EXPECT_GT(j["path_length_m"].get<double>(), 3.0);
  // Same seed, same result: the metrics are byte-identical.
  const auto out2 = scratch("fly_room2");
  ASSERT_EQ(run("fly " + data("good_room.yaml") + " --path " + data("room_path.csv") + " --out " +
                out2.string() + " --seed 1 -q")
                .exit_code,
            0);
  EXPECT_EQ(dep::readFile(out / "metrics.json"), dep::readFile(out2 / "metrics.json"));
}

TEST(Cli, FlyWithABadPathWritesNothing) {
  const auto out = scratch("fly_bad");
  const Result r = run("fly " + data("good_room.yaml") + " --path " + data("bad_path.csv") +
                       " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad_path.csv:2"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Cli, WorldRenderWritesAPng) {
  const auto out = scratch("render") / "room.png";
  const Result r = run("world render " + data("good_room.yaml") + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string png = dep::readFile(out);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

}  // namespace
