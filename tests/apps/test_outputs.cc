#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "dep/core/config_error.h"
#include "dep/core/files.h"
#include "dep/session/compute_charge.h"
#include "dep/session/outputs.h"

namespace dep {
namespace {

std::filesystem::path tempFile(const std::string& name, const std::string& content) {
  const auto dir = std::filesystem::temp_directory_path() / "dep_test_outputs";
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::ofstream(p) << content;
  return p;
}

std::string errorOf(const std::filesystem::path& p) {
  try {
    (void)readWaypointsCsv(p);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(WaypointsCsv, ReadsHeaderCommentsAndYaw) {
  const auto p = tempFile("ok.csv", "x,y,z,yaw_deg\n# a comment\n0,0,1,90\n\n2,0,1\n2,2,1\n");
  const auto w = readWaypointsCsv(p);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NEAR(w[0].yaw_rad, std::numbers::pi / 2, 1e-12);
  // No yaw given: faces the next waypoint, and the last one keeps the last leg's direction.
  EXPECT_NEAR(w[1].yaw_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(w[2].yaw_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(w[1].position_m, Vec3(2, 0, 1));
}

TEST(WaypointsCsv, ErrorsNameFileAndLine) {
  EXPECT_NE(errorOf(tempFile("bad1.csv", "0,0,1\n1,2\n")).find("bad1.csv:2"), std::string::npos);
  EXPECT_NE(errorOf(tempFile("bad2.csv", "0,0,1\n1,nan,1\n")).find("bad2.csv:2"),
            std::string::npos);
  EXPECT_NE(errorOf(tempFile("bad3.csv", "x,y,z\nfoo,1,1\n")).find("bad3.csv:2"),
            std::string::npos);
  EXPECT_NE(errorOf(tempFile("empty.csv", "# nothing\n")).find("no waypoints"), std::string::npos);
  EXPECT_NE(errorOf("/nonexistent/path.csv").find("/nonexistent/path.csv"), std::string::npos);
}

RunRecord sampleRecord() {
  RunRecord r;
  r.scenario = "unit";
  r.mode = "fly";
  r.seed = 3;
  r.status = "complete";
  r.duration_s = 10.0;
  r.path_length_m = 2.0;
  r.coverage = {{1.0, 0.4, 1.0}, {2.0, 0.85, 2.0}, {3.0, 0.951, 3.0}};
  r.trajectory = {{0.0, Pose{}, Vec3::Zero()}};
  r.safety.min_static_clearance_m = 0.123456789;
  return r;
}

TEST(Metrics, TimeToCoverageAndJsonFields) {
  const RunRecord r = sampleRecord();
  EXPECT_FALSE(r.timeToCoverage(0.99).has_value());
  EXPECT_DOUBLE_EQ(*r.timeToCoverage(0.5), 2.0);
  EXPECT_DOUBLE_EQ(*r.timeToCoverage(0.95), 3.0);
  const auto j = nlohmann::json::parse(metricsJson(r, R"({"a": 1})"));
  EXPECT_EQ(j["scenario"], "unit");
  EXPECT_EQ(j["status"], "complete");
  EXPECT_TRUE(j["time_to_coverage_s"]["0.99"].is_null());
  EXPECT_DOUBLE_EQ(j["time_to_coverage_s"]["0.80"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["coverage_final"].get<double>(), 0.951);
  EXPECT_DOUBLE_EQ(j["mean_speed_mps"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(j["min_clearance_m"].get<double>(), 0.123457);
  EXPECT_TRUE(j["min_walker_clearance_m"].is_null());  // no walkers: infinite -> null
  EXPECT_EQ(j["params"]["a"], 1);
  EXPECT_EQ(metricsJson(r, "{}"), metricsJson(r, "{}"));
}

TEST(Files, AtomicWriteLeavesNoTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / "dep_test_atomic";
  std::filesystem::remove_all(dir);
  writeFileAtomic(dir / "sub" / "a.txt", "hello");
  EXPECT_EQ(readFile(dir / "sub" / "a.txt"), "hello");
  EXPECT_FALSE(std::filesystem::exists(dir / "sub" / "a.txt.tmp"));
  EXPECT_THROW(writeFileAtomic("/proc/dep_cannot_write/x.txt", "x"), ConfigError);
}

TEST(ComputeCharge, MeasuredScalesAndDeterministicIsFixed) {
  ComputeChargeParams p;
  p.scale = 2.0;
  ComputeCharger measured(p);
  EXPECT_DOUBLE_EQ(measured.charge(0.01), 0.02);
  EXPECT_DOUBLE_EQ(measured.charge(0.03), 0.06);
  EXPECT_DOUBLE_EQ(measured.totalCharged_s(), 0.08);
  EXPECT_DOUBLE_EQ(measured.totalCpu_s(), 0.04);
  p.mode = ComputeChargeParams::Mode::kDeterministic;
  p.fixed_s = 0.05;
  ComputeCharger fixed(p);
  EXPECT_DOUBLE_EQ(fixed.charge(0.5), 0.05);
  EXPECT_DOUBLE_EQ(fixed.charge(0.0001), 0.05);
  p.scale = -1;
  EXPECT_THROW(ComputeCharger{p}, ConfigError);
}

}  // namespace
}  // namespace dep
