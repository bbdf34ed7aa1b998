#include "dep/bench/bench.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "dep/core/config_error.h"
#include "dep/core/files.h"
#include "dep/core/version.h"

namespace dep {
namespace {

using Json = nlohmann::ordered_json;

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

template <typename T>
void requireUnique(const std::vector<T>& values, const std::string& option) {
  std::set<T> seen;
  for (const T& v : values) {
    if (!seen.insert(v).second) {
      std::ostringstream os;
      os << v;
      throw ConfigError(option, "lists '" + os.str() + "' twice");
    }
  }
}

// Text after "<key>:" on the first line of `path` that starts with `key` (cpuinfo style).
std::string fieldOf(const std::string& path, const std::string& key, char sep) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) != 0) continue;
    const auto pos = line.find(sep);
    if (pos == std::string::npos) continue;
    std::string v = line.substr(pos + 1);
    const auto b = v.find_first_not_of(" \t\"");
    const auto e = v.find_last_not_of(" \t\"");
    return b == std::string::npos ? std::string() : v.substr(b, e - b + 1);
  }
  return {};
}

}  // namespace

std::vector<std::pair<std::string, std::string>> benchPlannerVariants() {
  return {{"dep-noopt", "DEP with the ESDF refinement off (dep.refine=false), for Fig. 8 left"}};
}

BenchPlanner resolveBenchPlanner(const std::string& name, const PlannerRegistry& registry) {
  if (registry.has(name)) return {name, name, {}};
  if (name == "dep-noopt") return {name, "dep", {"dep.refine=false"}};
  std::vector<std::string> known;
  for (const auto& [n, d] : registry.list()) known.push_back(n);
  for (const auto& [n, d] : benchPlannerVariants()) known.push_back(n);
  throw ConfigError("--planners", "unknown planner '" + name + "' (known: " + joined(known) + ")");
}

BenchShard parseShard(const std::string& text) {
  const auto slash = text.find('/');
  BenchShard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t used_i = 0;
    std::size_t used_n = 0;
    const std::string i = text.substr(0, slash);
    const std::string n = text.substr(slash + 1);
    s.index = std::stoi(i, &used_i);
    s.count = std::stoi(n, &used_n);
    if (used_i != i.size() || used_n != n.size()) throw std::invalid_argument("trailing text");
  } catch (const std::exception&) {
    throw ConfigError("--shard", "expected i/n (e.g. 2/8), got '" + text + "'");
  }
  if (s.count < 1 || s.index < 1 || s.index > s.count) {
    throw ConfigError("--shard", "expected 1 <= i <= n in i/n, got '" + text + "'");
  }
  return s;
}

void BenchSpec::validate() const {
  if (scenarios.empty()) throw ConfigError("--scenarios", "no scenario given");
  if (planners.empty()) throw ConfigError("--planners", "no planner given");
  if (seeds.empty()) throw ConfigError("--seeds", "no seed given");
  requireUnique(scenarios, "--scenarios");
  requireUnique(planners, "--planners");
  requireUnique(seeds, "--seed-list");
  for (const auto& s : scenarios) {
    if (s.empty()) throw ConfigError("--scenarios", "an empty scenario name");
  }
  requirePositive(max_time_s, "--max-time");
}

bool sameSettings(const BenchSpec& a, const BenchSpec& b) {
  return a.max_time_s == b.max_time_s && a.deterministic == b.deterministic &&
         a.params_file == b.params_file && a.overrides == b.overrides;
}

BenchSpec benchPreset(const std::string& name, const PlannerRegistry& registry) {
  BenchSpec s;
  s.deterministic = true;
  for (const auto& [n, d] : registry.list()) s.planners.push_back(n);
  if (name == "smoke") {
    s.scenarios = {"cafe", "tunnel"};
    s.seeds = {1, 2};
    s.max_time_s = 600.0;
    return s;
  }
  if (name == "paper") {
    s.scenarios = {"cafe",         "maze",         "office",         "auditorium",
                   "tunnel",       "field",        "gazebo_cafe",    "gazebo_maze",
                   "gazebo_field", "uav_corridor", "uav_floorplan2", "uav_tunnel"};
    s.planners.push_back("dep-noopt");
    for (std::uint64_t k = 1; k <= 10; ++k) s.seeds.push_back(k);
    s.max_time_s = 3600.0;
    return s;
  }
  throw ConfigError("--preset", "unknown preset '" + name + "' (known: smoke, paper)");
}

std::vector<BenchRun> expandRuns(const BenchSpec& spec) {
  std::vector<BenchRun> runs;
  for (const auto& sc : spec.scenarios) {
    for (const auto& p : spec.planners) {
      for (const auto seed : spec.seeds) runs.push_back({sc, p, seed});
    }
  }
  return runs;
}

std::vector<BenchRun> shardRuns(const std::vector<BenchRun>& runs, BenchShard shard) {
  std::vector<BenchRun> out;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (static_cast<int>(k % static_cast<std::size_t>(shard.count)) == shard.index - 1) {
      out.push_back(runs[k]);
    }
  }
  return out;
}

std::filesystem::path runDirectory(const std::filesystem::path& out, const BenchRun& run) {
  std::filesystem::path scenario(run.scenario);
  const std::string name = scenario.has_extension() || run.scenario.find('/') != std::string::npos
                               ? scenario.stem().string()
                               : run.scenario;
  return out / "runs" / name / run.planner / std::to_string(run.seed);
}

bool runFinished(const std::filesystem::path& run_dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(run_dir / "metrics.json", ec);
}

std::vector<BenchRun> leadsFirst(const std::vector<BenchRun>& runs) {
  std::set<std::pair<std::string, std::string>> groups;
  std::vector<BenchRun> leads;
  std::vector<BenchRun> rest;
  for (const BenchRun& r : runs) {
    (groups.insert({r.scenario, r.planner}).second ? leads : rest).push_back(r);
  }
  leads.insert(leads.end(), rest.begin(), rest.end());
  return leads;
}

std::optional<std::uint64_t> seedIndependentSource(const std::filesystem::path& out,
                                                   const BenchRun& run) {
  namespace fs = std::filesystem;
  const fs::path planner_dir = runDirectory(out, run).parent_path();
  std::error_code ec;
  if (!fs::is_directory(planner_dir, ec)) return std::nullopt;
  std::optional<std::uint64_t> best;
  for (const auto& entry : fs::directory_iterator(planner_dir, ec)) {
    const std::string name = entry.path().filename().string();
    std::uint64_t seed = 0;
    const auto [end, err] = std::from_chars(name.data(), name.data() + name.size(), seed);
    if (err != std::errc() || end != name.data() + name.size()) continue;  // not a seed folder
    if (seed == run.seed || (best && *best < seed) || !runFinished(entry.path())) continue;
    try {
      const Json m = Json::parse(readFile(entry.path() / "metrics.json"));
      // A copy is not a source: copies of copies would hide where the run came from.
      if (m.value("seed_independent", false) && !m.contains("replicated_from_seed")) best = seed;
    } catch (const nlohmann::json::exception&) {
      continue;  // an unreadable episode is reported by dep report, not copied
    }
  }
  return best;
}

void replicateRun(const std::filesystem::path& out, const BenchRun& run, std::uint64_t from_seed) {
  namespace fs = std::filesystem;
  BenchRun source_run = run;
  source_run.seed = from_seed;
  const fs::path from = runDirectory(out, source_run);
  const fs::path to = runDirectory(out, run);
  fs::path partial = to;
  partial += ".partial";
  std::error_code ec;
  fs::remove_all(partial, ec);
  fs::create_directories(partial);
  const auto parsed = [](const fs::path& p) {
    try {
      return Json::parse(readFile(p));
    } catch (const nlohmann::json::exception& e) {
      throw ConfigError(p.string(), std::string("not valid JSON: ") + e.what());
    }
  };
  Json metrics = parsed(from / "metrics.json");
  Json timing = parsed(from / "timing.json");
  for (const auto& entry : fs::directory_iterator(from)) {
    const std::string name = entry.path().filename().string();
    if (name == "metrics.json" || name == "timing.json") continue;
    fs::copy_file(entry.path(), partial / name, fs::copy_options::overwrite_existing);
  }
  timing["seed"] = run.seed;
  writeFileAtomic(partial / "timing.json", timing.dump(2) + "\n");
  // The same fields in the same order as the episode's own run would write, plus where it came
  // from, just after the seed.
  Json copy = Json::object();
  for (auto it = metrics.begin(); it != metrics.end(); ++it) {
    if (it.key() == "replicated_from_seed") continue;
    copy[it.key()] = it.key() == "seed" ? Json(run.seed) : it.value();
    if (it.key() == "seed") copy["replicated_from_seed"] = from_seed;
  }
  writeFileAtomic(partial / "metrics.json", copy.dump(2) + "\n");
  fs::remove_all(to, ec);
  fs::rename(partial, to);
}

MachineInfo currentMachine() {
  MachineInfo m;
  char host[256] = {};
  m.hostname = gethostname(host, sizeof(host) - 1) == 0 ? host : "unknown";
  m.cpu = fieldOf("/proc/cpuinfo", "model name", ':');
  if (m.cpu.empty()) m.cpu = "unknown";
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  m.cores = cores > 0 ? static_cast<int>(cores) : 0;
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) {
    m.memory_gib = static_cast<double>(pages) * static_cast<double>(page) / (1024.0 * 1024 * 1024);
  }
  m.os = fieldOf("/etc/os-release", "PRETTY_NAME", '=');
  if (m.os.empty()) m.os = "unknown";
  return m;
}

void writeBenchManifest(const std::filesystem::path& out, const BenchSpec& spec,
                        const MachineInfo& machine) {
  Json j;
  j["version"] = kVersion;
  j["scenarios"] = spec.scenarios;
  j["planners"] = spec.planners;
  j["seeds"] = spec.seeds;
  j["max_time_s"] = spec.max_time_s;
  j["deterministic"] = spec.deterministic;
  j["params_file"] = spec.params_file;
  j["overrides"] = spec.overrides;
  j["machine"] = {{"hostname", machine.hostname},
                  {"cpu", machine.cpu},
                  {"cores", machine.cores},
                  {"memory_gib", std::round(machine.memory_gib * 10.0) / 10.0},
                  {"os", machine.os}};
  writeFileAtomic(out / "bench.json", j.dump(2) + "\n");
}

bool readBenchManifest(const std::filesystem::path& out, BenchSpec* spec, MachineInfo* machine,
                       std::string* version) {
  const auto path = out / "bench.json";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return false;
  std::string field;
  try {
    const Json j = Json::parse(readFile(path));
    auto get = [&](const char* key) -> const Json& {
      field = key;
      return j.at(key);
    };
    BenchSpec s;
    s.scenarios = get("scenarios").get<std::vector<std::string>>();
    s.planners = get("planners").get<std::vector<std::string>>();
    s.seeds = get("seeds").get<std::vector<std::uint64_t>>();
    s.max_time_s = get("max_time_s").get<double>();
    s.deterministic = get("deterministic").get<bool>();
    s.params_file = get("params_file").get<std::string>();
    s.overrides = get("overrides").get<std::vector<std::string>>();
    const Json& m = get("machine");
    MachineInfo mi;
    field = "machine";
    mi.hostname = m.at("hostname").get<std::string>();
    mi.cpu = m.at("cpu").get<std::string>();
    mi.cores = m.at("cores").get<int>();
    mi.memory_gib = m.at("memory_gib").get<double>();
    mi.os = m.at("os").get<std::string>();
    const std::string v = get("version").get<std::string>();
    if (spec != nullptr) *spec = std::move(s);
    if (machine != nullptr) *machine = std::move(mi);
    if (version != nullptr) *version = v;
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(path.string() + (field.empty() ? "" : " " + field),
                      std::string("malformed bench manifest: ") + e.what());
  }
  return true;
}

}  // namespace dep
