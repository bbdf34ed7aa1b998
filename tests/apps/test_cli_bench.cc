// Runs `dep bench` and `dep report` as a user would: the folder layout, resuming, shards, merged
// reports, and the exit code and message for bad options.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.h"
#include "dep/core/files.h"

namespace {

namespace fs = std::filesystem;

using dep::cli_test::Result;
using dep::cli_test::run;

fs::path scratch(const std::string& name) {
  return dep::cli_test::scratch("dep_test_cli_bench", name);
}

std::string data(const std::string& name) { return std::string(DEP_TEST_DATA_DIR) + "/" + name; }

// A small room with one walker: an episode explores it in about a second.
std::string sweep(const fs::path& out, const std::string& extra = "") {
  return "bench --scenarios " + data("good_room.yaml") +
         " --planners dep,dep-noopt --seed-list 1,2 --max-time 60 --deterministic --jobs 2 --out " +
         out.string() + " " + extra;
}

std::vector<nlohmann::json> rows(const fs::path& results) {
  std::vector<nlohmann::json> out;
  std::ifstream in(results);
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(CliBench, RunsEveryEpisodeAndWritesTheReport) {
  const fs::path out = scratch("full");
  const Result r = run(sweep(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* planner : {"dep", "dep-noopt"}) {
    for (const char* seed : {"1", "2"}) {
      const fs::path dir = out / "runs" / "good_room" / planner / seed;
      for (const char* file : {"metrics.json", "timing.json", "coverage.csv", "trajectory.csv",
                               "map.bt", "roadmap.png", "log.txt"}) {
        EXPECT_TRUE(fs::exists(dir / file)) << dir / file;
      }
    }
  }
  const auto rs = rows(out / "results.jsonl");
  ASSERT_EQ(rs.size(), 4u);
  EXPECT_EQ(rs[0]["planner"], "dep");
  EXPECT_EQ(rs[2]["planner"], "dep-noopt");
  // The variant really ran without refinement; dep with it.
  EXPECT_EQ(rs[0]["params"]["dep"]["refine"], true);
  EXPECT_EQ(rs[2]["params"]["dep"]["refine"], false);
  EXPECT_TRUE(rs[0]["machine"].contains("cpu"));
  const std::string md = dep::readFile(out / "report.md");
  EXPECT_NE(md.find("## Table V"), std::string::npos);
  EXPECT_NE(md.find("| dep-noopt | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("## Table IV"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "plots" / "exploration_rate.png")) << r.output;
  EXPECT_TRUE(fs::exists(out / "plots" / "optimization.png")) << r.output;

  // A bench episode is the same as the `dep explore` it stands for.
  const fs::path single = scratch("single");
  ASSERT_EQ(run("-q explore " + data("good_room.yaml") +
                " --planner dep --seed 2 --max-time 60 --deterministic --out " + single.string())
                .exit_code,
            0);
  EXPECT_EQ(dep::readFile(single / "metrics.json"),
            dep::readFile(out / "runs" / "good_room" / "dep" / "2" / "metrics.json"));

  // Resuming runs nothing again and leaves the episodes alone.
  const auto before =
      fs::last_write_time(out / "runs" / "good_room" / "dep" / "1" / "metrics.json");
  const Result again = run(sweep(out));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("4 already done, 0 to run"), std::string::npos) << again.output;
  EXPECT_EQ(fs::last_write_time(out / "runs" / "good_room" / "dep" / "1" / "metrics.json"), before);

  // An interrupted episode (no metrics.json) is run again.
  fs::remove(out / "runs" / "good_room" / "dep-noopt" / "1" / "metrics.json");
  const Result resume = run(sweep(out));
  ASSERT_EQ(resume.exit_code, 0) << resume.output;
  EXPECT_NE(resume.output.find("3 already done, 1 to run"), std::string::npos) << resume.output;
  EXPECT_TRUE(fs::exists(out / "runs" / "good_room" / "dep-noopt" / "1" / "metrics.json"));

  // Other settings into the same folder would mix two experiments.
  const Result other = run(sweep(out, "--set dep.n_max=40"));
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.output.find("bench.json"), std::string::npos) << other.output;
}

TEST(CliBench, SeedIndependentRunsAreRunOnceAndCopiedForTheOtherSeeds) {
  const fs::path out = scratch("copies");
  const Result r = run("bench --scenarios " + data("good_room.yaml") +
                       " --planners frontier,dep --seed-list 1,2,3 --max-time 60 --deterministic "
                       "--jobs 2 --no-report --out " +
                       out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 episodes were copies"), std::string::npos) << r.output;
  const fs::path runs = out / "runs" / "good_room";
  // The frontier planner draws nothing at random: seeds 2 and 3 are copies of seed 1 ...
  for (const char* seed : {"2", "3"}) {
    const auto m = nlohmann::json::parse(dep::readFile(runs / "frontier" / seed / "metrics.json"));
    ASSERT_TRUE(m.contains("replicated_from_seed")) << seed;
    EXPECT_EQ(m["replicated_from_seed"], 1) << seed;
    EXPECT_EQ(m["seed"], std::stoi(seed));
    EXPECT_TRUE(m["seed_independent"].get<bool>());
    for (const char* file :
         {"timing.json", "coverage.csv", "trajectory.csv", "map.bt", "roadmap.png", "log.txt"}) {
      EXPECT_TRUE(fs::exists(runs / "frontier" / seed / file)) << seed << " " << file;
    }
  }
  // ... and each copy is what `dep explore` writes for its seed, apart from where it came from.
  const fs::path single = scratch("copies_single");
  ASSERT_EQ(
      run("-q explore " + data("good_room.yaml") +
          " --planner frontier --seed 3 --max-time 60 --deterministic --out " + single.string())
          .exit_code,
      0);
  std::string copy = dep::readFile(runs / "frontier" / "3" / "metrics.json");
  const std::string marker = "  \"replicated_from_seed\": 1,\n";
  const auto at = copy.find(marker);
  ASSERT_NE(at, std::string::npos) << copy.substr(0, 300);
  copy.erase(at, marker.size());
  EXPECT_EQ(copy, dep::readFile(single / "metrics.json"));
  EXPECT_EQ(dep::readFile(runs / "frontier" / "3" / "trajectory.csv"),
            dep::readFile(single / "trajectory.csv"));
  // DEP samples at random: every seed ran.
  for (const char* seed : {"1", "2", "3"}) {
    const auto m = nlohmann::json::parse(dep::readFile(runs / "dep" / seed / "metrics.json"));
    EXPECT_FALSE(m.contains("replicated_from_seed")) << seed;
    EXPECT_FALSE(m["seed_independent"].get<bool>());
  }
  // The report lists the copies.
  const Result rep = run("report " + out.string() + " --no-plots");
  ASSERT_EQ(rep.exit_code, 0) << rep.output;
  const auto rs = rows(out / "results.jsonl");
  int copies = 0;
  for (const auto& j : rs) copies += j["replicated_from_seed"].is_null() ? 0 : 1;
  EXPECT_EQ(copies, 2);
  EXPECT_NE(dep::readFile(out / "report.md").find("2 episodes are copies"), std::string::npos);
}

TEST(CliBench, ShardsMergeIntoOneReport) {
  const fs::path a = scratch("shard1");
  const fs::path b = scratch("shard2");
  const fs::path merged = scratch("merged");
  const Result r1 = run(sweep(a, "--shard 1/2 --no-report"));
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  EXPECT_NE(r1.output.find("2 episodes (shard 1/2)"), std::string::npos) << r1.output;
  const Result r2 = run(sweep(b, "--shard 2/2 --no-report"));
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  EXPECT_FALSE(fs::exists(a / "report.md"));
  const Result rep =
      run("report " + a.string() + " " + b.string() + " --out " + merged.string() + " --no-plots");
  ASSERT_EQ(rep.exit_code, 0) << rep.output;
  const auto rs = rows(merged / "results.jsonl");
  ASSERT_EQ(rs.size(), 4u);
  std::set<std::string> seen;
  for (const auto& j : rs) {
    seen.insert(j["planner"].get<std::string>() + "/" + std::to_string(j["seed"].get<int>()));
    EXPECT_TRUE(fs::exists(merged / j["dir"].get<std::string>() / "metrics.json")) << j["dir"];
  }
  EXPECT_EQ(seen.size(), 4u);
  EXPECT_NE(dep::readFile(merged / "report.md").find("--no-plots"), std::string::npos);
}

TEST(CliBench, BadOptionsExitWith2AndNameTheProblem) {
  const fs::path out = scratch("bad");
  struct Case {
    std::string args;
    std::string expected;
  };
  const Case cases[] = {
      {"bench --scenarios cafe --planners dpe --out " + out.string(), "dpe"},
      {"bench --scenarios nowhere --out " + out.string(), "nowhere"},
      {"bench --scenarios " + data("malformed.yaml") + " --out " + out.string(), "malformed.yaml"},
      {"bench --scenarios cafe --shard 3/2 --out " + out.string(), "--shard"},
      {"bench --scenarios cafe,cafe --out " + out.string(), "--scenarios"},
      {"bench --scenarios cafe --seeds 2 --seed-list 1 --out " + out.string(), "--seed-list"},
      {"bench --scenarios cafe --set dep.nmax=3 --out " + out.string(), "dep.nmax"},
      {"report " + (out / "nowhere").string(), "no such folder"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << "\n" << r.output;
  }
  // Nothing was started, so nothing was written.
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
