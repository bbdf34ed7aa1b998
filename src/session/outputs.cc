#include "dep/session/outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "dep/core/config_error.h"
#include "dep/core/files.h"
#include "dep/core/version.h"
#include "dep/map/octomap_export.h"
#include "dep/planning/exploration_planner.h"
#include "dep/session/roadmap_render.h"

namespace dep {
namespace {

using Json = nlohmann::ordered_json;

// Rounds to 6 significant digits so metrics text does not depend on the last bits of a double.
double round6(double v) {
  if (!std::isfinite(v) || v == 0.0) return v;
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return std::strtod(buf, nullptr);
}

Json number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return round6(v);
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

Json vec3(const Vec3& v) { return Json::array({number(v.x()), number(v.y()), number(v.z())}); }

Json optNumber(const std::optional<double>& v) { return v ? number(*v) : Json(nullptr); }

// {median, p95, max} of a sample (nulls for an empty one, or when `hide` is set), times `scale`.
Json summaryJson(const std::vector<double>& values, double scale, bool hide, bool with_p95 = true,
                 bool with_count = false) {
  const auto s = hide ? std::nullopt : summarize(values);
  Json j = Json::object();
  if (with_count) j["count"] = values.size();
  j["median"] = s ? number(s->median * scale) : Json(nullptr);
  if (with_p95) j["p95"] = s ? number(s->p95 * scale) : Json(nullptr);
  j["max"] = s ? number(s->max * scale) : Json(nullptr);
  return j;
}

std::vector<double> callCpu(const ExploreRecord& e, bool replan) {
  std::vector<double> out;
  for (const PlanCallRecord& c : e.plan_calls) {
    if (c.replan == replan) out.push_back(c.cpu_s);
  }
  return out;
}

std::vector<double> checkCpu(const ExploreRecord& e) {
  std::vector<double> out;
  for (const PlanCallRecord& c : e.complete_checks) out.push_back(c.cpu_s);
  return out;
}

Json callsJson(const std::vector<PlanCallRecord>& records) {
  Json calls = Json::array();
  for (const PlanCallRecord& c : records) {
    Json call = {{"time_s", number(c.time_s)},
                 {"replan", c.replan},
                 {"status", c.status},
                 {"cpu_ms", number(c.cpu_s * 1e3)},
                 {"charged_s", number(c.charged_s)}};
    if (!c.stats.empty()) {
      Json stats = Json::object();
      for (const auto& [name, value] : c.stats) stats[name] = number(value);
      call["stats"] = stats;
    }
    calls.push_back(call);
  }
  return calls;
}

void addExploreMetrics(const ExploreRecord& e, Json& j) {
  const bool hide = e.deterministic;
  j["compute_mode"] = e.deterministic ? "deterministic" : "measured";
  j["seed_independent"] = e.seed_independent;
  j["exploration_time_s"] = optNumber(e.exploration_time_s);
  j["iterations"] = e.iterations;
  j["replans"] = e.replans;
  j["blocked_trajectories"] = e.blocked_trajectories;
  j["compute_time_s"] = hide ? Json(nullptr) : number(e.computeCpu_s());
  j["charged_time_s"] = number(e.charged_s());  // simulated time: fixed charges are deterministic
  j["plan_time_ms"] = summaryJson(callCpu(e, false), 1e3, hide);
  j["replan_time_ms"] = summaryJson(callCpu(e, true), 1e3, hide);
  j["replan_latency_s"] = summaryJson(e.replan_latency_s, 1.0, hide, false);
  j["complete_check_time_ms"] = summaryJson(checkCpu(e), 1e3, hide, true, true);
  std::map<std::string, int> statuses;
  for (const PlanCallRecord& c : e.plan_calls) ++statuses[c.status];
  Json st = Json::object();
  for (const auto& [name, n] : statuses) st[name] = n;
  j["plan_statuses"] = st;
  j["optimization"] = {{"time_ratio", optNumber(e.statMean("opt_time_ratio"))},
                       {"length_ratio", optNumber(e.statMean("opt_length_ratio"))},
                       {"distance_ratio", optNumber(e.statMean("opt_distance_ratio"))}};
  Json stats = Json::object();
  // A statistic named *_cpu_s is a measured time (the Oracle's precompute_cpu_s): null in
  // deterministic mode, like every measured figure, so reruns stay byte-identical.
  for (const auto& [name, values] : e.planner_stats) {
    const bool measured = name.ends_with("_cpu_s");
    stats[name] = measured && hide ? Json(nullptr) : optNumber(e.statMean(name));
  }
  j["planner_stats"] = stats;
  Json causes = Json::array();
  for (const DynamicCollisionCause& c : e.dynamic_collision_causes) {
    Json cj;
    cj["time_s"] = number(c.time_s);
    cj["walker"] = c.walker;
    cj["walker_name"] = c.walker_name;
    cj["robot_position"] = vec3(c.robot_position_m);
    cj["walker_position"] = vec3(c.walker_position_m);
    cj["tracked_before"] = c.tracked_before;
    cj["first_seen_s"] = optNumber(c.first_seen_s);
    cj["last_tracked_s"] = optNumber(c.last_tracked_s);
    cj["last_in_view_s"] = optNumber(c.last_in_view_s);
    causes.push_back(cj);
  }
  j["dynamic_collision_causes"] = causes;
  j["tracker"] = {{"confirmed_tracks", e.confirmed_tracks},
                  {"false_confirmed_tracks", e.false_confirmed_tracks},
                  {"ghosts", e.ghosts},
                  {"walker_sightings", e.detection_delay_s.size() + e.missed_sightings},
                  {"missed_sightings", e.missed_sightings},
                  {"detection_delay_s", summaryJson(e.detection_delay_s, 1.0, false, true, true)}};
}

}  // namespace

std::optional<SampleSummary> summarize(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  SampleSummary s;
  s.count = n;
  s.median = n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  // Nearest rank: the smallest value with at least 95% of the sample at or below it.
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(n)));
  s.p95 = values[std::max<std::size_t>(rank, 1) - 1];
  s.max = values.back();
  return s;
}

std::optional<double> ExploreRecord::statMean(const std::string& name) const {
  const auto it = planner_stats.find(name);
  if (it == planner_stats.end() || it->second.empty()) return std::nullopt;
  double sum = 0.0;
  for (double v : it->second) sum += v;
  return sum / static_cast<double>(it->second.size());
}

double ExploreRecord::computeCpu_s() const {
  double sum = 0.0;
  for (const PlanCallRecord& c : plan_calls) sum += c.cpu_s;
  for (const PlanCallRecord& c : complete_checks) sum += c.cpu_s;
  return sum;
}

double ExploreRecord::charged_s() const {
  double sum = 0.0;
  for (const PlanCallRecord& c : plan_calls) sum += c.charged_s;
  for (const PlanCallRecord& c : complete_checks) sum += c.charged_s;
  return sum;
}

std::optional<double> RunRecord::timeToCoverage(double level) const {
  for (const CoverageSample& s : coverage) {
    if (s.coverage >= level) return s.time_s;
  }
  return std::nullopt;
}

double RunRecord::meanSpeed_mps() const {
  return duration_s > 0.0 ? path_length_m / duration_s : 0.0;
}

std::string metricsJson(const RunRecord& r, const std::string& params_json) {
  Json j;
  j["scenario"] = r.scenario;
  j["mode"] = r.mode;
  j["planner"] = r.planner.empty() ? Json(nullptr) : Json(r.planner);
  j["seed"] = r.seed;
  j["version"] = kVersion;
  j["status"] = r.status;
  j["duration_s"] = number(r.duration_s);
  Json ttc = Json::object();
  for (double level : kCoverageLevels) {
    const auto t = r.timeToCoverage(level);
    ttc[fmt("%.2f", level)] = t ? number(*t) : Json(nullptr);
  }
  j["time_to_coverage_s"] = ttc;
  j["coverage_final"] = number(r.finalCoverage());
  j["explored_volume_m3"] = number(r.finalExploredVolume_m3());
  j["observable_voxels"] = r.observable_voxels;
  j["reference"] = {{"observable_area_m2", number(r.observable_area_m2)},
                    {"t_min_s", number(r.t_min_s)}};
  j["path_length_m"] = number(r.path_length_m);
  j["mean_speed_mps"] = number(r.meanSpeed_mps());
  j["frames"] = r.frames;
  j["collisions"] = {{"static", r.safety.static_collisions},
                     {"dynamic", r.safety.dynamic_collisions}};
  Json events = Json::array();
  for (const auto& e : r.safety.collision_events) {
    Json ev;
    ev["time_s"] = number(e.time_s);
    ev["kind"] = e.dynamic ? "dynamic" : "static";
    ev["position_m"] = {number(e.robot_position_m.x()), number(e.robot_position_m.y()),
                        number(e.robot_position_m.z())};
    if (e.dynamic) ev["walker"] = e.walker;
    events.push_back(ev);
  }
  j["collision_events"] = events;
  j["min_clearance_m"] = number(r.safety.min_static_clearance_m);
  j["min_walker_clearance_m"] = number(r.safety.min_walker_clearance_m);
  if (r.explore) addExploreMetrics(*r.explore, j);
  for (const auto& [name, value] : r.extra) j[name] = number(value);
  Json params = Json::parse(params_json.empty() ? "{}" : params_json);
  j["params"] = params;
  return j.dump(2) + "\n";
}

std::string timingJson(const RunRecord& r) {
  if (!r.explore) throw std::invalid_argument("timingJson: not an exploration record");
  const ExploreRecord& e = *r.explore;
  Json j;
  j["scenario"] = r.scenario;
  j["planner"] = r.planner;
  j["seed"] = r.seed;
  j["compute_mode"] = e.deterministic ? "deterministic" : "measured";
  j["wall_time_s"] = number(e.wall_time_s);
  j["simulated_time_s"] = number(r.duration_s);
  j["compute_time_s"] = number(e.computeCpu_s());
  j["charged_time_s"] = number(e.charged_s());
  j["plan_time_ms"] = summaryJson(callCpu(e, false), 1e3, false, true, true);
  j["replan_time_ms"] = summaryJson(callCpu(e, true), 1e3, false, true, true);
  j["replan_latency_s"] = summaryJson(e.replan_latency_s, 1.0, false, true, true);
  j["complete_check_time_ms"] = summaryJson(checkCpu(e), 1e3, false, true, true);
  j["session_cpu_s"] = {{"tracker", number(e.tracker_cpu_s)},
                        {"integrate", number(e.integrate_cpu_s)},
                        {"esdf", number(e.esdf_cpu_s)}};
  j["plan_calls"] = callsJson(e.plan_calls);
  j["complete_checks"] = callsJson(e.complete_checks);
  return j.dump(2) + "\n";
}

std::string coverageCsv(const RunRecord& r) {
  std::string out = "time_s,coverage,explored_volume_m3\n";
  char buf[128];
  for (const CoverageSample& s : r.coverage) {
    std::snprintf(buf, sizeof(buf), "%.3f,%.6f,%.4f\n", s.time_s, s.coverage, s.explored_volume_m3);
    out += buf;
  }
  return out;
}

std::string trajectoryCsv(const RunRecord& r) {
  std::string out = "time_s,x_m,y_m,z_m,yaw_rad,vx_mps,vy_mps,vz_mps\n";
  char buf[256];
  for (const TrajectorySample& s : r.trajectory) {
    std::snprintf(buf, sizeof(buf), "%.3f,%.4f,%.4f,%.4f,%.5f,%.4f,%.4f,%.4f\n", s.time_s,
                  s.pose.position_m.x(), s.pose.position_m.y(), s.pose.position_m.z(),
                  s.pose.yaw_rad, s.velocity_mps.x(), s.velocity_mps.y(), s.velocity_mps.z());
    out += buf;
  }
  return out;
}

void writeRunOutputs(const RunRecord& record, const OccupancyMap& map,
                     const std::string& params_json, const std::filesystem::path& dir) {
  // Everything is rendered in memory first, so a formatting error cannot leave partial files.
  const std::string metrics = metricsJson(record, params_json);
  const std::string coverage = coverageCsv(record);
  const std::string trajectory = trajectoryCsv(record);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw ConfigError(dir.string(), "cannot create the output folder: " + ec.message());
  writeOctomapBinary(map, dir / "map.bt");
  writeFileAtomic(dir / "coverage.csv", coverage);
  writeFileAtomic(dir / "trajectory.csv", trajectory);
  // metrics.json last: its presence marks a finished run.
  writeFileAtomic(dir / "metrics.json", metrics);
}

void writeExploreRunOutputs(const RunRecord& record, const OccupancyMap& map,
                            const PlannerData& planner_data, const std::string& params_json,
                            const std::filesystem::path& dir) {
  const std::string metrics = metricsJson(record, params_json);
  const std::string timing = timingJson(record);
  const std::string coverage = coverageCsv(record);
  const std::string trajectory = trajectoryCsv(record);
  const Image roadmap = renderRoadmap(map, planner_data, record.trajectory);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw ConfigError(dir.string(), "cannot create the output folder: " + ec.message());
  writeOctomapBinary(map, dir / "map.bt");
  writeFileAtomic(dir / "coverage.csv", coverage);
  writeFileAtomic(dir / "trajectory.csv", trajectory);
  writeFileAtomic(dir / "timing.json", timing);
  roadmap.writePng((dir / "roadmap.png").string());
  // metrics.json last: its presence marks a finished run.
  writeFileAtomic(dir / "metrics.json", metrics);
}

std::vector<Pose> readWaypointsCsv(const std::filesystem::path& file) {
  std::istringstream in(readFile(file));
  std::vector<Pose> out;
  std::vector<bool> has_yaw;
  std::string line;
  int line_no = 0;
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = file.string() + ":" + std::to_string(line_no);
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<std::string> fields;
    std::stringstream ls(line);
    std::string f;
    while (std::getline(ls, f, ',')) fields.push_back(f);
    std::vector<double> values;
    bool numeric = true;
    for (const std::string& s : fields) {
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      while (end != nullptr && (*end == ' ' || *end == '\t' || *end == '\r')) ++end;
      if (end == s.c_str() || end == nullptr || *end != '\0') {
        numeric = false;
        break;
      }
      values.push_back(v);
    }
    if (!numeric) {
      if (header_allowed) {
        header_allowed = false;
        continue;
      }
      throw ConfigError(where, "expected numbers x,y,z[,yaw_deg], got \"" + line + "\"");
    }
    header_allowed = false;
    if (values.size() != 3 && values.size() != 4) {
      throw ConfigError(where, "expected 3 or 4 comma-separated numbers (x,y,z[,yaw_deg]), got " +
                                   std::to_string(values.size()));
    }
    for (double v : values) requireFinite(v, where);
    Pose p;
    p.position_m = Vec3(values[0], values[1], values[2]);
    p.yaw_rad = values.size() == 4 ? values[3] * std::numbers::pi / 180.0 : 0.0;
    out.push_back(p);
    has_yaw.push_back(values.size() == 4);
  }
  if (out.empty())
    throw ConfigError(file.string(), "no waypoints (expected lines x,y,z[,yaw_deg])");
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (has_yaw[i]) continue;
    // Face the direction of travel: towards the next waypoint, or along the last leg.
    Vec3 d = Vec3::Zero();
    if (i + 1 < out.size()) d = out[i + 1].position_m - out[i].position_m;
    if (d.head<2>().norm() < 1e-9 && i > 0) d = out[i].position_m - out[i - 1].position_m;
    out[i].yaw_rad =
        d.head<2>().norm() > 1e-9 ? std::atan2(d.y(), d.x()) : (i > 0 ? out[i - 1].yaw_rad : 0.0);
  }
  return out;
}

}  // namespace dep
