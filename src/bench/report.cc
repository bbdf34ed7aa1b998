#include "dep/bench/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <sstream>
#include <tuple>

#include "dep/core/config_error.h"
#include "dep/core/files.h"
#include "dep/session/run_record.h"

namespace dep {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// Reads `file` as JSON; every error names the file and, for a missing or mistyped field, the field.
class JsonFile {
 public:
  explicit JsonFile(const fs::path& path) : path_(path) {
    try {
      json_ = Json::parse(readFile(path));
    } catch (const nlohmann::json::exception& e) {
      throw ConfigError(path.string(), std::string("not valid JSON: ") + e.what());
    }
    if (!json_.is_object()) throw ConfigError(path.string(), "expected a JSON object");
  }
  // `path` is a JSON pointer without the leading slash: "collisions/static".
  [[nodiscard]] const Json& at(const std::string& dotted) const {
    const Json* j = &json_;
    std::size_t begin = 0;
    while (true) {
      const auto dot = dotted.find('/', begin);
      const std::string key = dotted.substr(begin, dot - begin);
      if (!j->is_object() || !j->contains(key)) throw ConfigError(where(dotted), "missing field");
      j = &(*j)[key];
      if (dot == std::string::npos) return *j;
      begin = dot + 1;
    }
  }
  [[nodiscard]] bool has(const std::string& dotted) const {
    try {
      (void)at(dotted);
      return true;
    } catch (const ConfigError&) {
      return false;
    }
  }
  [[nodiscard]] double number(const std::string& key) const {
    const Json& j = at(key);
    if (!j.is_number()) throw ConfigError(where(key), "expected a number");
    return j.get<double>();
  }
  [[nodiscard]] std::optional<double> numberOrNull(const std::string& key) const {
    const Json& j = at(key);
    if (j.is_null()) return std::nullopt;
    if (!j.is_number()) throw ConfigError(where(key), "expected a number or null");
    return j.get<double>();
  }
  [[nodiscard]] std::string text(const std::string& key) const {
    const Json& j = at(key);
    if (!j.is_string()) throw ConfigError(where(key), "expected a string");
    return j.get<std::string>();
  }
  [[nodiscard]] std::string where(const std::string& key) const {
    return path_.string() + " " + key;
  }

 private:
  fs::path path_;
  Json json_;
};

std::string fmt(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string fmtMeanStd(const std::vector<double>& values, int digits) {
  const auto m = meanStd(values);
  if (!m) return "-";
  return fmt(m->mean, digits) + " ± " + fmt(m->std, digits);
}

// The values that exist.
std::vector<double> present(const std::vector<std::optional<double>>& values) {
  std::vector<double> have;
  for (const auto& v : values) {
    if (v) have.push_back(*v);
  }
  return have;
}

// "mean ± std" over the values that exist, with "(k/n)" when some runs lack one.
std::string fmtPartial(const std::vector<std::optional<double>>& values, int digits) {
  const std::vector<double> have = present(values);
  std::string s = fmtMeanStd(have, digits);
  if (have.size() != values.size()) {
    s += " (" + std::to_string(have.size()) + "/" + std::to_string(values.size()) + ")";
  }
  return s;
}

// Planners in the paper's order, then any others by name.
int plannerRank(const std::string& p) {
  static const char* order[] = {"dep", "dep-noopt", "rhnbv", "aep", "frontier", "oracle"};
  for (int k = 0; k < 6; ++k) {
    if (p == order[k]) return k;
  }
  return 6;
}

bool plannerLess(const std::string& a, const std::string& b) {
  const int ra = plannerRank(a);
  const int rb = plannerRank(b);
  return ra != rb ? ra < rb : a < b;
}

using Group = std::vector<const BenchRow*>;

// scenario -> planner -> rows, planners in plannerLess order.
std::map<std::string, std::vector<std::pair<std::string, Group>>> groupRows(
    const std::vector<BenchRow>& rows) {
  std::map<std::string, std::map<std::string, Group>> g;
  for (const auto& r : rows) g[r.run.scenario][r.run.planner].push_back(&r);
  std::map<std::string, std::vector<std::pair<std::string, Group>>> out;
  for (auto& [scenario, planners] : g) {
    auto& list = out[scenario];
    for (auto& [p, group] : planners) list.emplace_back(p, std::move(group));
    std::sort(list.begin(), list.end(),
              [](const auto& a, const auto& b) { return plannerLess(a.first, b.first); });
  }
  return out;
}

template <typename F>
std::vector<double> collect(const Group& g, F f) {
  std::vector<double> v;
  for (const BenchRow* r : g) v.push_back(f(*r));
  return v;
}

template <typename F>
std::vector<std::optional<double>> collectOpt(const Group& g, F f) {
  std::vector<std::optional<double>> v;
  for (const BenchRow* r : g) v.push_back(f(*r));
  return v;
}

std::optional<double> meanOf(const std::vector<double>& v) {
  const auto m = meanStd(v);
  return m ? std::optional<double>(m->mean) : std::nullopt;
}

const Group* findPlanner(const std::vector<std::pair<std::string, Group>>& list,
                         const std::string& planner) {
  for (const auto& [p, g] : list) {
    if (p == planner) return &g;
  }
  return nullptr;
}

std::optional<double> meanT95(const Group& g) {
  std::vector<double> v;
  for (const BenchRow* r : g) {
    const auto it = r->time_to_coverage_s.find("0.95");
    if (it != r->time_to_coverage_s.end() && it->second) {
      v.push_back(*it->second);
    } else if (r->status == "time_limit") {
      // Cut off by the cap before 95 %: it counts at the time it ran, a lower bound.
      v.push_back(r->duration_s);
    } else {
      // Ended by itself (complete, stuck) below 95 %: it never gets there.
      v.push_back(std::numeric_limits<double>::infinity());
    }
  }
  return meanOf(v);
}

}  // namespace

std::optional<MeanStd> meanStd(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  MeanStd m;
  m.count = values.size();
  for (double v : values) m.mean += v;
  m.mean /= static_cast<double>(values.size());
  if (values.size() > 1) {
    double ss = 0.0;
    for (double v : values) ss += (v - m.mean) * (v - m.mean);
    m.std = std::sqrt(ss / static_cast<double>(values.size() - 1));
  }
  return m;
}

BenchRow readBenchRow(const fs::path& run_dir, const BenchRun& run) {
  BenchRow r;
  r.run = run;
  r.dir = run_dir;
  const JsonFile m(run_dir / "metrics.json");
  r.status = m.text("status");
  r.duration_s = m.number("duration_s");
  r.exploration_time_s = m.numberOrNull("exploration_time_s");
  for (const double level : kCoverageLevels) {
    const std::string key = fmt(level, 2);
    r.time_to_coverage_s[key] = m.numberOrNull("time_to_coverage_s/" + key);
  }
  r.coverage_final = m.number("coverage_final");
  r.path_length_m = m.number("path_length_m");
  r.mean_speed_mps = m.number("mean_speed_mps");
  r.iterations = static_cast<int>(m.number("iterations"));
  r.replans = static_cast<int>(m.number("replans"));
  r.static_collisions = static_cast<int>(m.number("collisions/static"));
  r.dynamic_collisions = static_cast<int>(m.number("collisions/dynamic"));
  r.min_walker_clearance_m = m.numberOrNull("min_walker_clearance_m");
  r.opt_time_ratio = m.numberOrNull("optimization/time_ratio");
  r.opt_length_ratio = m.numberOrNull("optimization/length_ratio");
  r.opt_distance_ratio = m.numberOrNull("optimization/distance_ratio");
  if (m.has("reference/t_min_s")) r.t_min_s = m.numberOrNull("reference/t_min_s");
  r.compute_mode = m.text("compute_mode");
  if (m.has("replicated_from_seed")) {
    const Json& from = m.at("replicated_from_seed");
    if (!from.is_number_unsigned()) {
      throw ConfigError(m.where("replicated_from_seed"), "expected a seed (a whole number >= 0)");
    }
    r.replicated_from_seed = from.get<std::uint64_t>();
  }
  r.version = m.text("version");
  r.params_json = m.at("params").dump();

  const JsonFile t(run_dir / "timing.json");
  r.compute_time_s = t.number("compute_time_s");
  r.wall_time_s = t.number("wall_time_s");
  const Json& calls = t.at("plan_calls");
  if (!calls.is_array()) throw ConfigError(t.where("plan_calls"), "expected an array");
  for (const Json& c : calls) {
    if (!c.is_object() || !c.contains("replan") || !c.contains("cpu_ms") ||
        !c["replan"].is_boolean() || !c["cpu_ms"].is_number()) {
      throw ConfigError(t.where("plan_calls"), "expected objects with replan and cpu_ms");
    }
    (c["replan"].get<bool>() ? r.replan_ms : r.plan_ms).push_back(c["cpu_ms"].get<double>());
  }
  return r;
}

BenchRows collectBenchRows(const std::vector<fs::path>& dirs) {
  BenchRows found;
  std::set<std::tuple<std::string, std::string, std::uint64_t>> seen;
  for (const auto& dir : dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw ConfigError(dir.string(), "no such folder");
    const fs::path runs = dir / "runs";
    if (!fs::is_directory(runs, ec)) {
      throw ConfigError(dir.string(), "not a bench folder (it has no runs/ folder)");
    }
    std::string machine = "{}";
    MachineInfo mi;
    if (readBenchManifest(dir, nullptr, &mi, nullptr)) {
      machine = Json{
          {"hostname", mi.hostname},
          {"cpu", mi.cpu},
          {"cores", mi.cores},
          {"memory_gib", mi.memory_gib},
          {"os",
           mi.os}}.dump();
    }
    // Sorted walks, so the rows and their order do not depend on the file system.
    auto sortedDirs = [](const fs::path& p) {
      std::vector<fs::path> out;
      for (const auto& e : fs::directory_iterator(p)) {
        if (e.is_directory() && e.path().extension() != ".partial") out.push_back(e.path());
      }
      std::sort(out.begin(), out.end());
      return out;
    };
    for (const auto& sdir : sortedDirs(runs)) {
      for (const auto& pdir : sortedDirs(sdir)) {
        for (const auto& rdir : sortedDirs(pdir)) {
          const std::string seed_text = rdir.filename().string();
          if (seed_text.empty() || seed_text.find_first_not_of("0123456789") != std::string::npos) {
            continue;
          }
          if (!runFinished(rdir)) {
            found.unfinished.push_back(rdir.string());
            continue;
          }
          const BenchRun run{sdir.filename().string(), pdir.filename().string(),
                             std::stoull(seed_text)};
          if (!seen.insert({run.scenario, run.planner, run.seed}).second) {
            found.duplicates.push_back(rdir.string());
            continue;
          }
          BenchRow row = readBenchRow(rdir, run);
          row.machine_json = machine;
          found.rows.push_back(std::move(row));
        }
      }
    }
  }
  std::sort(found.rows.begin(), found.rows.end(), [](const BenchRow& a, const BenchRow& b) {
    if (a.run.scenario != b.run.scenario) return a.run.scenario < b.run.scenario;
    if (a.run.planner != b.run.planner) return plannerLess(a.run.planner, b.run.planner);
    return a.run.seed < b.run.seed;
  });
  return found;
}

std::string resultsJsonl(const std::vector<BenchRow>& rows, const fs::path& relative_to) {
  std::string out;
  auto opt = [](const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); };
  for (const auto& r : rows) {
    Json j;
    j["scenario"] = r.run.scenario;
    j["planner"] = r.run.planner;
    j["seed"] = r.run.seed;
    j["dir"] = fs::relative(r.dir, relative_to).generic_string();
    j["status"] = r.status;
    j["duration_s"] = r.duration_s;
    j["exploration_time_s"] = opt(r.exploration_time_s);
    Json ttc = Json::object();
    for (const auto& [k, v] : r.time_to_coverage_s) ttc[k] = opt(v);
    j["time_to_coverage_s"] = ttc;
    j["coverage_final"] = r.coverage_final;
    j["path_length_m"] = r.path_length_m;
    j["mean_speed_mps"] = r.mean_speed_mps;
    j["compute_time_s"] = r.compute_time_s;
    j["wall_time_s"] = r.wall_time_s;
    j["iterations"] = r.iterations;
    j["replans"] = r.replans;
    j["collisions"] = {{"static", r.static_collisions}, {"dynamic", r.dynamic_collisions}};
    j["min_walker_clearance_m"] = opt(r.min_walker_clearance_m);
    j["optimization"] = {{"time_ratio", opt(r.opt_time_ratio)},
                         {"length_ratio", opt(r.opt_length_ratio)},
                         {"distance_ratio", opt(r.opt_distance_ratio)}};
    const auto ps = summarize(r.plan_ms);
    const auto rs = summarize(r.replan_ms);
    j["plan_time_ms"] = {{"count", r.plan_ms.size()},
                         {"median", ps ? Json(ps->median) : Json(nullptr)},
                         {"p95", ps ? Json(ps->p95) : Json(nullptr)}};
    j["replan_time_ms"] = {{"count", r.replan_ms.size()},
                           {"median", rs ? Json(rs->median) : Json(nullptr)},
                           {"p95", rs ? Json(rs->p95) : Json(nullptr)}};
    j["t_min_s"] = opt(r.t_min_s);
    j["compute_mode"] = r.compute_mode;
    j["replicated_from_seed"] =
        r.replicated_from_seed ? Json(*r.replicated_from_seed) : Json(nullptr);
    j["version"] = r.version;
    j["machine"] = Json::parse(r.machine_json);
    j["params"] = Json::parse(r.params_json);
    out += j.dump() + "\n";
  }
  return out;
}

std::string reportMarkdown(const BenchRows& found, const std::vector<fs::path>& dirs,
                           const std::vector<std::pair<std::string, std::string>>& plots,
                           const std::string& plot_note) {
  std::ostringstream md;
  const auto& rows = found.rows;
  const auto groups = groupRows(rows);
  std::set<std::string> versions;
  std::set<std::string> modes;
  std::set<std::string> machines;
  for (const auto& r : rows) {
    versions.insert(r.version);
    modes.insert(r.compute_mode);
    machines.insert(r.machine_json);
  }
  auto list = [](const std::set<std::string>& s) {
    std::string out;
    for (const auto& v : s) out += (out.empty() ? "" : ", ") + v;
    return out.empty() ? std::string("-") : out;
  };

  md << "# DEP benchmark report\n\n";
  md << "Folders:";
  for (const auto& d : dirs) md << " `" << d.generic_string() << "`";
  md << "\n\n";
  md << "- episodes: " << rows.size() << " finished";
  if (!found.unfinished.empty()) md << ", " << found.unfinished.size() << " unfinished";
  if (!found.duplicates.empty()) {
    md << ", " << found.duplicates.size() << " duplicates ignored (first folder kept)";
  }
  md << "\n- version: " << list(versions) << "; compute mode: " << list(modes) << "\n";
  const auto copies = std::count_if(rows.begin(), rows.end(),
                                    [](const BenchRow& r) { return r.replicated_from_seed; });
  if (copies > 0) {
    md << "- " << copies
       << " episodes are copies of a seed-independent run of the same scenario and planner (a "
          "planner that draws nothing at random, a noise-free camera, deterministic compute: "
          "every seed gives the same run); their measured times are the source's\n";
  }
  for (const auto& m : machines) md << "- machine: `" << m << "`\n";
  md << "\nMeans ± sample standard deviations over seeds. Times are simulated seconds; "
        "\"exploration time\" runs until the planner declared completion (the episode's length "
        "when it did not: status stuck or time_limit). Compute time is the measured CPU time of "
        "the planner's calls on the machine above. (k/n): only k of n runs reached that "
        "level.\n\n";

  md << "## Table V: exploration\n\n";
  for (const auto& [scenario, planners] : groups) {
    const auto t95 = [](const BenchRow& r) { return r.time_to_coverage_s.at("0.95"); };
    // The ratios compare times to 95 % coverage, the level the Oracle covers: mean over the runs
    // that reached it, "(k/n)" when some did not. 0 when no oracle run reached it.
    const Group* oracle = findPlanner(planners, "oracle");
    double t_oracle = 0.0;
    if (oracle != nullptr) t_oracle = meanOf(present(collectOpt(*oracle, t95))).value_or(0.0);
    std::optional<double> t_min;
    for (const auto& [p, g] : planners) {
      for (const BenchRow* row : g) {
        if (row->t_min_s) t_min = row->t_min_s;
      }
    }
    md << "### " << scenario << "\n\n";
    if (t_min) {
      md << "Loose lower bound T_min = " << fmt(*t_min, 1)
         << " s (the observable floor swept by the camera's range at top speed; "
            "docs/benchmarking.md).\n\n";
    }
    md << "| planner | runs | complete | exploration time [s] | path length [m] | compute time "
          "[s] | compute / time | time to 90 % [s] | time to 95 % [s] | final coverage | mean "
          "speed [m/s] | T95 / T95_oracle | T95 / T_min |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& [planner, g] : planners) {
      int complete = 0;
      for (const BenchRow* r : g) complete += r->status == "complete" ? 1 : 0;
      const auto times = collect(g, [](const BenchRow& r) { return r.timeOrDuration_s(); });
      const auto fractions = collect(g, [](const BenchRow& r) {
        return r.timeOrDuration_s() > 0 ? r.compute_time_s / r.timeOrDuration_s() : 0.0;
      });
      const auto mean_fraction = meanOf(fractions);
      const auto t95s = collectOpt(g, t95);
      const std::vector<double> reached = present(t95s);
      const std::string partial =
          reached.size() == t95s.size()
              ? ""
              : " (" + std::to_string(reached.size()) + "/" + std::to_string(t95s.size()) + ")";
      std::string ratio = "-";
      if (t_oracle > 0 && !reached.empty()) ratio = fmt(*meanOf(reached) / t_oracle, 2) + partial;
      std::string ratio_min = "-";
      if (t_min && *t_min > 0 && !reached.empty()) {
        ratio_min = fmt(*meanOf(reached) / *t_min, 2) + partial;
      }
      md << "| " << planner << " | " << g.size() << " | " << complete << " | "
         << fmtMeanStd(times, 1) << " | "
         << fmtMeanStd(collect(g, [](const BenchRow& r) { return r.path_length_m; }), 1) << " | "
         << fmtMeanStd(collect(g, [](const BenchRow& r) { return r.compute_time_s; }), 2) << " | "
         << (mean_fraction ? fmt(100.0 * *mean_fraction, 2) + " %" : "-") << " | "
         << fmtPartial(
                collectOpt(g, [](const BenchRow& r) { return r.time_to_coverage_s.at("0.90"); }), 1)
         << " | "
         << fmtPartial(
                collectOpt(g, [](const BenchRow& r) { return r.time_to_coverage_s.at("0.95"); }), 1)
         << " | " << fmtMeanStd(collect(g, [](const BenchRow& r) { return r.coverage_final; }), 3)
         << " | " << fmtMeanStd(collect(g, [](const BenchRow& r) { return r.mean_speed_mps; }), 3)
         << " | " << ratio << " | " << ratio_min << " |\n";
    }
    md << "\n";
  }

  md << "## Table IV: DEP's refinement, per iteration (T_opt/T_non, L_opt/L_non, "
        "D_opt/D_non)\n\n";
  md << "| scenario | runs | T_opt / T_non | L_opt / L_non | D_opt / D_non "
        "|\n|---|---|---|---|---|\n";
  bool any_dep = false;
  for (const auto& [scenario, planners] : groups) {
    const Group* dep = findPlanner(planners, "dep");
    if (dep == nullptr) continue;
    any_dep = true;
    md << "| " << scenario << " | " << dep->size() << " | "
       << fmtPartial(collectOpt(*dep, [](const BenchRow& r) { return r.opt_time_ratio; }), 3)
       << " | "
       << fmtPartial(collectOpt(*dep, [](const BenchRow& r) { return r.opt_length_ratio; }), 3)
       << " | "
       << fmtPartial(collectOpt(*dep, [](const BenchRow& r) { return r.opt_distance_ratio; }), 3)
       << " |\n";
  }
  if (!any_dep) md << "| (no dep runs) | | | | |\n";
  md << "\n";

  md << "## Safety and replanning\n\n";
  md << "Replanning time: the measured CPU time of every replan call of all runs together "
        "(median / p95). Collisions: per run (total over runs). Minimum walker clearance: the "
        "smallest over runs, and the mean of the runs' minima.\n\n";
  md << "| scenario | planner | replans per run | replan time [ms] median / p95 | static "
        "collisions | dynamic collisions | runs without a dynamic collision | min walker "
        "clearance [m] min / mean |\n";
  md << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& [scenario, planners] : groups) {
    for (const auto& [planner, g] : planners) {
      std::vector<double> replan_ms;
      std::vector<double> clearances;
      int st = 0;
      int dy = 0;
      int clean = 0;
      for (const BenchRow* r : g) {
        replan_ms.insert(replan_ms.end(), r->replan_ms.begin(), r->replan_ms.end());
        if (r->min_walker_clearance_m) clearances.push_back(*r->min_walker_clearance_m);
        st += r->static_collisions;
        dy += r->dynamic_collisions;
        clean += r->dynamic_collisions == 0 ? 1 : 0;
      }
      const auto rs = summarize(replan_ms);
      const double n = static_cast<double>(g.size());
      md << "| " << scenario << " | " << planner << " | "
         << fmt(std::accumulate(g.begin(), g.end(), 0.0,
                                [](double s, const BenchRow* r) { return s + r->replans; }) /
                    n,
                1)
         << " | " << (rs ? fmt(rs->median, 2) + " / " + fmt(rs->p95, 2) : std::string("-")) << " | "
         << fmt(st / n, 2) << " (" << st << ") | " << fmt(dy / n, 2) << " (" << dy << ") | "
         << clean << "/" << g.size() << " | "
         << (clearances.empty() ? std::string("-")
                                : fmt(*std::min_element(clearances.begin(), clearances.end()), 2) +
                                      " / " + fmt(*meanOf(clearances), 2))
         << " |\n";
    }
  }
  md << "\n";

  md << "## DEP against the others: time to 95 % coverage\n\n";
  md << "Mean time to 95 % coverage. A run the time cap cut off before 95 % counts with the time "
        "it ran (the mean is then a lower bound); a run that ended by itself below 95 % never "
        "gets there (\"never\").\n\n";
  md << "| scenario | dep [s] | best other | its time [s] | DEP ahead | dynamic collisions dep / "
        "fewest other |\n|---|---|---|---|---|---|\n";
  for (const auto& [scenario, planners] : groups) {
    const Group* dep = findPlanner(planners, "dep");
    if (dep == nullptr) continue;
    const auto t_dep = meanT95(*dep);
    std::string best = "-";
    std::optional<double> t_best;
    int dep_dyn = 0;
    for (const BenchRow* r : *dep) dep_dyn += r->dynamic_collisions;
    std::optional<int> fewest;
    for (const auto& [planner, g] : planners) {
      if (planner == "dep" || planner == "dep-noopt" || planner == "oracle") continue;
      const auto t = meanT95(g);
      if (t && (!t_best || *t < *t_best)) {
        t_best = t;
        best = planner;
      }
      int dyn = 0;
      for (const BenchRow* r : g) dyn += r->dynamic_collisions;
      if (!fewest || dyn < *fewest) fewest = dyn;
    }
    const auto show = [](const std::optional<double>& t) {
      if (!t) return std::string("-");
      return std::isfinite(*t) ? fmt(*t, 1) : std::string("never");
    };
    std::string ahead = "-";
    if (t_dep && t_best && (std::isfinite(*t_dep) || std::isfinite(*t_best))) {
      ahead = *t_dep < *t_best ? "yes" : "**no**";
    }
    md << "| " << scenario << " | " << show(t_dep) << " | " << best << " | " << show(t_best)
       << " | " << ahead << " | " << dep_dyn << " / " << (fewest ? std::to_string(*fewest) : "-")
       << " |\n";
  }
  md << "\n## Plots\n\n";
  if (plots.empty()) md << plot_note << "\n";
  for (const auto& [file, caption] : plots) {
    md << "![" << caption << "](" << file << ")\n\n" << caption << "\n\n";
  }
  return md.str();
}

}  // namespace dep
