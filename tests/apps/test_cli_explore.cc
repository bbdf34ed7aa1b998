// Runs `dep explore` as a user would: output files, metrics fields, determinism, and the exit
// code and message for bad planners, parameters and params files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.h"
#include "dep/core/files.h"

namespace {

using dep::cli_test::Result;
using dep::cli_test::run;

std::filesystem::path scratch(const std::string& name) {
  return dep::cli_test::scratch("dep_test_cli_explore", name);
}

std::filesystem::path paramsFile(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "dep_test_cli_explore";
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p;
}

// A short deterministic run of the DEP planner on the built-in cafe.
const std::string kShortRun = "explore cafe --planner dep --max-time 20 --deterministic --seed 3";

TEST(CliExplore, HelpDescribesTheCommand) {
  const Result r = run("explore --help");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* flag : {"--planner", "--seed", "--out", "--params", "--set", "--max-time",
                           "--deterministic", "--sensor-preset"}) {
    EXPECT_NE(r.output.find(flag), std::string::npos) << flag;
  }
  EXPECT_NE(run("--help").output.find("explore"), std::string::npos);
}

TEST(CliExplore, WritesEveryOutputWithTheMetricsFields) {
  const auto params = paramsFile("short.yaml", "session:\n  plan_budget_s: 1.5\n");
  const auto out = scratch("cafe");
  const Result r = run(kShortRun + " --params " + params.string() +
                       " --set compute.fixed_s=0.1 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("coverage"), std::string::npos) << r.output;
  for (const char* f :
       {"metrics.json", "timing.json", "coverage.csv", "trajectory.csv", "map.bt", "roadmap.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  }
  const auto j = nlohmann::json::parse(dep::readFile(out / "metrics.json"));
  for (const char* k : {"scenario",
                        "planner",
                        "seed",
                        "params",
                        "version",
                        "status",
                        "exploration_time_s",
                        "time_to_coverage_s",
                        "coverage_final",
                        "explored_volume_m3",
                        "path_length_m",
                        "mean_speed_mps",
                        "compute_time_s",
                        "plan_time_ms",
                        "iterations",
                        "replans",
                        "replan_time_ms",
                        "replan_latency_s",
                        "collisions",
                        "min_clearance_m",
                        "min_walker_clearance_m",
                        "optimization",
                        "planner_stats",
                        "dynamic_collision_causes"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["mode"], "explore");
  EXPECT_EQ(j["planner"], "dep");
  EXPECT_EQ(j["scenario"], "cafe");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_TRUE(j["status"] == "time_limit" || j["status"] == "complete") << j["status"];
  EXPECT_EQ(j["compute_mode"], "deterministic");
  EXPECT_TRUE(j["compute_time_s"].is_null());
  for (const char* level : {"0.50", "0.80", "0.90", "0.95", "0.99"}) {
    EXPECT_TRUE(j["time_to_coverage_s"].contains(level)) << level;
  }
  EXPECT_GT(j["coverage_final"].get<double>(), 0.0);
  EXPECT_GE(j["iterations"].get<int>(), 1);
  // The params file, the override and the defaults all show in the effective params.
  EXPECT_DOUBLE_EQ(j["params"]["session"]["plan_budget_s"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j["params"]["compute"]["fixed_s"].get<double>(), 0.1);
  EXPECT_TRUE(j["params"].contains("dep"));
  EXPECT_TRUE(j["params"]["threat"].contains("horizon_s"));
  const auto t = nlohmann::json::parse(dep::readFile(out / "timing.json"));
  EXPECT_TRUE(t["compute_time_s"].is_number());
  EXPECT_EQ(t["plan_calls"].size(),
            j["iterations"].get<std::size_t>() + j["replans"].get<std::size_t>());
  // Every DEP iteration records what it saw (docs/explore.md), so stop rules can be replayed.
  for (const auto& call : t["plan_calls"]) {
    if (call["replan"].get<bool>()) continue;
    ASSERT_TRUE(call.contains("stats")) << call.dump();
    for (const char* k : {"max_gain", "reachable", "known_voxels", "region", "region_unknown"})
      EXPECT_TRUE(call["stats"].contains(k)) << k << " in " << call.dump();
    EXPECT_LE(call["stats"]["region_unknown"].get<double>(), call["stats"]["region"].get<double>());
  }
  EXPECT_EQ(dep::readFile(out / "roadmap.png").substr(1, 3), "PNG");
  EXPECT_EQ(dep::readFile(out / "coverage.csv").rfind("time_s,coverage,explored_volume_m3", 0), 0u);

  // Same seed, same metrics, byte for byte.
  const auto out2 = scratch("cafe2");
  ASSERT_EQ(run(kShortRun + " --params " + params.string() +
                " --set compute.fixed_s=0.1 -q --out " + out2.string())
                .exit_code,
            0);
  EXPECT_EQ(dep::readFile(out / "metrics.json"), dep::readFile(out2 / "metrics.json"));
}

TEST(CliExplore, UnknownPlannerExitsWith2AndNamesIt) {
  const auto out = scratch("bad_planner");
  const Result r = run("explore cafe --planner no_such_planner --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no_such_planner"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliExplore, BadParametersExitWith2AndNameTheKey) {
  const auto out = scratch("bad_params");
  Result r = run("explore cafe --set session.no_such_key=1 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("session.no_such_key"), std::string::npos) << r.output;

  r = run("explore cafe --set nogroup.key=1 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("nogroup.key"), std::string::npos) << r.output;

  const auto bad = paramsFile("bad.yaml", "session:\n  plan_budget_s: soon\n");
  r = run("explore cafe --params " + bad.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:2"), std::string::npos) << r.output;

  r = run("explore cafe --params /nonexistent/params.yaml --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/params.yaml"), std::string::npos) << r.output;

  r = run("explore cafe --set missing_equals --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
