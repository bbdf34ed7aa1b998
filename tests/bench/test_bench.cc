// The sweep's episode list, shards, presets, manifests, and the report's figures computed from
// hand-made episode files with known answers.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "dep/bench/bench.h"
#include "dep/bench/report.h"
#include "dep/core/config_error.h"
#include "dep/planners/builtin_planners.h"

namespace {

namespace fs = std::filesystem;

dep::PlannerRegistry registry() {
  dep::PlannerRegistry r;
  dep::registerBuiltinPlanners(r);
  return r;
}

fs::path scratch(const std::string& name) {
  const auto p = fs::temp_directory_path() / "dep_test_bench" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const dep::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Bench, ShardsPartitionTheSweep) {
  dep::BenchSpec spec;
  spec.scenarios = {"cafe", "maze", "tunnel"};
  spec.planners = {"dep", "dep-noopt"};
  spec.seeds = {1, 2, 3, 4, 5};
  const auto all = dep::expandRuns(spec);
  ASSERT_EQ(all.size(), 30u);
  EXPECT_EQ(all.front(), (dep::BenchRun{"cafe", "dep", 1}));
  EXPECT_EQ(all[5], (dep::BenchRun{"cafe", "dep-noopt", 1}));
  EXPECT_EQ(all.back(), (dep::BenchRun{"tunnel", "dep-noopt", 5}));
  for (int n : {1, 4, 7, 30, 31}) {
    std::size_t total = 0;
    std::set<std::tuple<std::string, std::string, std::uint64_t>> seen;
    for (int i = 1; i <= n; ++i) {
      const auto part = dep::shardRuns(all, {i, n});
      // Every shard holds floor or ceil of 30 / n episodes.
      EXPECT_LE(part.size(), (30u + n - 1) / n);
      EXPECT_GE(part.size(), 30u / n);
      for (const auto& r : part) seen.insert({r.scenario, r.planner, r.seed});
      total += part.size();
    }
    EXPECT_EQ(total, 30u) << n;
    EXPECT_EQ(seen.size(), 30u) << n;
  }
}

TEST(Bench, ParsesShardsAndNamesBadOnes) {
  const auto s = dep::parseShard("3/8");
  EXPECT_EQ(s.index, 3);
  EXPECT_EQ(s.count, 8);
  for (const char* bad : {"", "3", "0/2", "3/2", "a/b", "1/0", "1/2x", "-1/2"}) {
    EXPECT_NE(errorOf([&] { (void)dep::parseShard(bad); }).find("--shard"), std::string::npos)
        << bad;
  }
}

TEST(Bench, ResolvesPlannersAndVariants) {
  const auto reg = registry();
  const auto dep = dep::resolveBenchPlanner("dep", reg);
  EXPECT_EQ(dep.planner, "dep");
  EXPECT_TRUE(dep.overrides.empty());
  const auto noopt = dep::resolveBenchPlanner("dep-noopt", reg);
  EXPECT_EQ(noopt.planner, "dep");
  EXPECT_EQ(noopt.overrides, std::vector<std::string>{"dep.refine=false"});
  const std::string e = errorOf([&] { (void)dep::resolveBenchPlanner("dpe", reg); });
  EXPECT_NE(e.find("--planners"), std::string::npos) << e;
  EXPECT_NE(e.find("dpe"), std::string::npos) << e;
  EXPECT_NE(e.find("dep-noopt"), std::string::npos) << e;
}

TEST(Bench, PresetsAreValidAndBadSpecsNameTheOption) {
  const auto reg = registry();
  const auto smoke = dep::benchPreset("smoke", reg);
  smoke.validate();
  EXPECT_EQ(smoke.scenarios.size(), 2u);
  EXPECT_EQ(smoke.seeds.size(), 2u);
  EXPECT_TRUE(smoke.deterministic);
  for (const auto& [name, d] : reg.list()) {
    EXPECT_NE(std::find(smoke.planners.begin(), smoke.planners.end(), name), smoke.planners.end());
  }
  const auto paper = dep::benchPreset("paper", reg);
  paper.validate();
  EXPECT_EQ(paper.scenarios.size(), 12u);
  EXPECT_EQ(paper.seeds.size(), 10u);
  EXPECT_NE(std::find(paper.planners.begin(), paper.planners.end(), "dep-noopt"),
            paper.planners.end());
  EXPECT_NE(errorOf([&] { (void)dep::benchPreset("quick", reg); }).find("--preset"),
            std::string::npos);

  dep::BenchSpec s = smoke;
  s.scenarios.push_back("cafe");
  EXPECT_NE(errorOf([&] { s.validate(); }).find("--scenarios"), std::string::npos);
  s = smoke;
  s.seeds.clear();
  EXPECT_NE(errorOf([&] { s.validate(); }).find("--seeds"), std::string::npos);
  s = smoke;
  s.max_time_s = 0.0;
  EXPECT_NE(errorOf([&] { s.validate(); }).find("--max-time"), std::string::npos);
}

TEST(Bench, RunDirectoriesAndManifestRoundTrip) {
  const fs::path out = scratch("manifest");
  EXPECT_EQ(dep::runDirectory(out, {"cafe", "dep", 3}), out / "runs" / "cafe" / "dep" / "3");
  EXPECT_EQ(dep::runDirectory(out, {"worlds/my_hall.yaml", "dep", 1}),
            out / "runs" / "my_hall" / "dep" / "1");
  EXPECT_FALSE(dep::readBenchManifest(out, nullptr, nullptr, nullptr));
  dep::BenchSpec spec;
  spec.scenarios = {"cafe"};
  spec.planners = {"dep"};
  spec.seeds = {4, 2};
  spec.max_time_s = 123.5;
  spec.deterministic = true;
  spec.overrides = {"dep.n_max=40"};
  const dep::MachineInfo m = dep::currentMachine();
  EXPECT_GT(m.cores, 0);
  dep::writeBenchManifest(out, spec, m);
  dep::BenchSpec back;
  dep::MachineInfo mb;
  std::string version;
  ASSERT_TRUE(dep::readBenchManifest(out, &back, &mb, &version));
  EXPECT_EQ(back.seeds, spec.seeds);
  EXPECT_TRUE(dep::sameSettings(back, spec));
  EXPECT_EQ(mb.hostname, m.hostname);
  EXPECT_FALSE(version.empty());
  back.max_time_s = 100.0;
  EXPECT_FALSE(dep::sameSettings(back, spec));

  std::ofstream(out / "bench.json") << R"({"version": "x", "scenarios": "cafe"})";
  const std::string e = errorOf([&] { (void)dep::readBenchManifest(out, &back, &mb, &version); });
  EXPECT_NE(e.find("bench.json"), std::string::npos) << e;
  EXPECT_NE(e.find("scenarios"), std::string::npos) << e;
}

// Writes a finished episode's metrics.json and timing.json with the given figures.
void writeEpisode(const fs::path& out, const dep::BenchRun& run, double exploration_s,
                  std::optional<double> t95, double length_m, int dynamic,
                  const std::vector<double>& replan_ms, const std::string& status = "complete") {
  const fs::path dir = dep::runDirectory(out, run);
  fs::create_directories(dir);
  nlohmann::json m;
  m["status"] = status;
  m["duration_s"] = exploration_s + 1.0;
  m["exploration_time_s"] = exploration_s;
  m["time_to_coverage_s"] = {{"0.50", 10.0},
                             {"0.80", 20.0},
                             {"0.90", 30.0},
                             {"0.95", t95 ? nlohmann::json(*t95) : nlohmann::json(nullptr)},
                             {"0.99", nullptr}};
  m["coverage_final"] = 0.97;
  m["path_length_m"] = length_m;
  m["mean_speed_mps"] = 0.25;
  m["iterations"] = 5;
  m["replans"] = static_cast<int>(replan_ms.size());
  m["collisions"] = {{"static", 0}, {"dynamic", dynamic}};
  m["min_walker_clearance_m"] = 0.5;
  m["optimization"] = {{"time_ratio", 0.9}, {"length_ratio", 0.8}, {"distance_ratio", 1.1}};
  m["reference"] = {{"observable_area_m2", 100.0}, {"t_min_s", 40.0}};
  m["compute_mode"] = "deterministic";
  m["version"] = "test";
  m["params"] = {{"dep", {{"n_max", 50}}}};
  nlohmann::json t;
  t["compute_time_s"] = 0.5;
  t["wall_time_s"] = 2.0;
  t["plan_calls"] = nlohmann::json::array();
  t["plan_calls"].push_back({{"replan", false}, {"cpu_ms", 12.0}});
  for (double ms : replan_ms) t["plan_calls"].push_back({{"replan", true}, {"cpu_ms", ms}});
  std::ofstream(dir / "timing.json") << t.dump();
  std::ofstream(dir / "metrics.json") << m.dump();
}

TEST(BenchReport, MergesShardsAndComputesTheTables) {
  const fs::path a = scratch("shard_a");
  const fs::path b = scratch("shard_b");
  writeEpisode(a, {"hall", "dep", 1}, 100.0, 80.0, 30.0, 0, {1.0, 3.0});
  writeEpisode(b, {"hall", "dep", 2}, 140.0, 90.0, 34.0, 1, {2.0});
  writeEpisode(a, {"hall", "frontier", 1}, 300.0, std::nullopt, 60.0, 2, {});
  writeEpisode(b, {"hall", "frontier", 2}, 200.0, 150.0, 50.0, 0, {});
  writeEpisode(a, {"hall", "oracle", 1}, 50.0, 40.0, 20.0, 0, {});
  writeEpisode(b, {"hall", "dep", 1}, 999.0, 999.0, 999.0, 9, {});   // a duplicate of a's
  fs::create_directories(dep::runDirectory(b, {"hall", "dep", 3}));  // unfinished

  const dep::BenchRows found = dep::collectBenchRows({a, b});
  ASSERT_EQ(found.rows.size(), 5u);
  EXPECT_EQ(found.duplicates.size(), 1u);
  EXPECT_EQ(found.unfinished.size(), 1u);
  // dep first, in seed order, then the baselines; the duplicate's first copy (a's) is kept.
  EXPECT_EQ(found.rows[0].run, (dep::BenchRun{"hall", "dep", 1}));
  EXPECT_DOUBLE_EQ(found.rows[0].path_length_m, 30.0);
  EXPECT_EQ(found.rows[2].run.planner, "frontier");
  EXPECT_EQ(found.rows[4].run.planner, "oracle");
  EXPECT_EQ(found.rows[0].replan_ms, (std::vector<double>{1.0, 3.0}));

  const std::string md = dep::reportMarkdown(found, {a, b}, {}, "no plots here");
  // dep: times 100, 140 -> 120 ± 28.3; times to 95 % 80, 90: T95 / T95_oracle = 85 / 40 and
  // T95 / T_min = 85 / 40.
  EXPECT_NE(md.find("| dep | 2 | 2 | 120.0 ± 28.3 | 32.0 ± 2.8 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2.12 | 2.12 |"), std::string::npos) << md;
  // frontier's ratios count the one run that reached 95 %, and say so.
  EXPECT_NE(md.find("| 3.75 (1/2) | 3.75 (1/2) |"), std::string::npos) << md;
  EXPECT_NE(md.find("T_min = 40.0 s"), std::string::npos) << md;
  // frontier reached 95 % in one run of two.
  EXPECT_NE(md.find("150.0 ± 0.0 (1/2)"), std::string::npos) << md;
  // Replans pooled over runs: 1, 3, 2 ms -> median 2.
  EXPECT_NE(md.find("| hall | dep | 1.5 | 2.00 / 3.00 | 0.00 (0) | 0.50 (1) | 1/2 |"),
            std::string::npos)
      << md;
  // Time to 95 %: dep 85; frontier's first run ended by itself below 95 %: it never gets there.
  EXPECT_NE(md.find("| hall | 85.0 | frontier | never | yes | 1 / 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("no plots here"), std::string::npos);

  const std::string jsonl = dep::resultsJsonl(found.rows, a);
  std::istringstream in(jsonl);
  std::string line;
  int count = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_TRUE(j.contains("params"));
    EXPECT_TRUE(j.contains("machine"));
    ++count;
  }
  EXPECT_EQ(count, 5);
}

TEST(BenchReport, ARunCutOffByTheCapCountsAsALowerBoundAndOneThatEndedBelow95NeverGetsThere) {
  const fs::path a = scratch("t95_rules");
  writeEpisode(a, {"hall", "dep", 1}, 500.0, 400.0, 30.0, 0, {});
  // aep: cut off at 351 s by the cap (a lower bound, ahead of dep's 400); rhnbv: ended at 201 s
  // below 95 %.
  writeEpisode(a, {"hall", "aep", 1}, 350.0, std::nullopt, 30.0, 0, {}, "time_limit");
  writeEpisode(a, {"hall", "rhnbv", 1}, 200.0, std::nullopt, 30.0, 0, {});
  const std::string md = dep::reportMarkdown(dep::collectBenchRows({a}), {a}, {}, "");
  EXPECT_NE(md.find("| hall | 400.0 | aep | 351.0 | **no** | 0 / 0 |"), std::string::npos) << md;
  // Both others now never get there (the paper order names RH-NBV first).
  writeEpisode(a, {"hall", "aep", 2}, 350.0, std::nullopt, 30.0, 0, {});
  writeEpisode(a, {"hall", "dep", 2}, 500.0, 400.0, 30.0, 0, {});
  const std::string md2 = dep::reportMarkdown(dep::collectBenchRows({a}), {a}, {}, "");
  EXPECT_NE(md2.find("| hall | 400.0 | rhnbv | never | yes | 0 / 0 |"), std::string::npos) << md2;
}

TEST(BenchReport, MalformedEpisodeFilesNameTheFileAndField) {
  const fs::path a = scratch("malformed");
  writeEpisode(a, {"hall", "dep", 1}, 100.0, 80.0, 30.0, 0, {});
  const fs::path dir = dep::runDirectory(a, {"hall", "dep", 1});
  auto m = nlohmann::json::parse(std::ifstream(dir / "metrics.json"));
  m["collisions"].erase("dynamic");
  std::ofstream(dir / "metrics.json") << m.dump();
  std::string e = errorOf([&] { (void)dep::collectBenchRows({a}); });
  EXPECT_NE(e.find("metrics.json"), std::string::npos) << e;
  EXPECT_NE(e.find("collisions/dynamic"), std::string::npos) << e;

  std::ofstream(dir / "metrics.json") << "{ not json";
  e = errorOf([&] { (void)dep::collectBenchRows({a}); });
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;

  e = errorOf([&] { (void)dep::collectBenchRows({a / "nowhere"}); });
  EXPECT_NE(e.find("no such folder"), std::string::npos) << e;
  const fs::path empty = scratch("empty");
  e = errorOf([&] { (void)dep::collectBenchRows({empty}); });
  EXPECT_NE(e.find("not a bench folder"), std::string::npos) << e;
}

TEST(BenchReport, MeanAndSampleStandardDeviation) {
  EXPECT_FALSE(dep::meanStd({}).has_value());
  const auto one = dep::meanStd({4.0});
  EXPECT_DOUBLE_EQ(one->mean, 4.0);
  EXPECT_DOUBLE_EQ(one->std, 0.0);
  const auto m = dep::meanStd({2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0});
  EXPECT_DOUBLE_EQ(m->mean, 5.0);
  EXPECT_NEAR(m->std, std::sqrt(32.0 / 7.0), 1e-12);
}

}  // namespace
