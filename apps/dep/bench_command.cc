// `dep bench`: one `dep explore` child process per episode, J at a time, resumable, sharded.
// `dep report`: results.jsonl, report.md and the plots (tools/bench_plots.py) of bench folders.

#include "bench_command.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "dep/bench/bench.h"
#include "dep/bench/report.h"
#include "dep/core/config_error.h"
#include "dep/core/files.h"
#include "dep/core/paths.h"
#include "dep/io/builtin_scenarios.h"
#include "dep/io/params_file.h"
#include "dep/io/scenario_loader.h"
#include "dep/planners/builtin_planners.h"
#include "dep/session/explore_session.h"

extern char** environ;

namespace depcli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ',')) {
    const auto b = item.find_first_not_of(' ');
    const auto e = item.find_last_not_of(' ');
    out.push_back(b == std::string::npos ? std::string() : item.substr(b, e - b + 1));
  }
  return out;
}

fs::path selfExecutable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw dep::ConfigError("/proc/self/exe", "cannot find the dep executable: " + ec.message());
  return p;
}

// Loads the scenario once (parsing, meshes, Gazebo models), so a bad one fails before any
// episode runs. Scenario files are made absolute, so the sweep resumes from any folder.
std::string checkScenario(const std::string& name, const ChildGlobals& g) {
  dep::ScenarioLoadOptions o;
  o.worlds_dir =
      g.worlds_dir.empty() ? dep::worldsDir(DEP_DEFAULT_WORLDS_DIR) : fs::path(g.worlds_dir);
  o.strict = g.strict;
  (void)dep::loadScenario(name, o);
  if (dep::builtinScenarioText(name) && name.find('/') == std::string::npos) return name;
  return fs::absolute(name).lexically_normal().string();
}

std::string clockText(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

std::string lastLines(const fs::path& file, int count) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  std::string out;
  for (std::size_t k = lines.size() > static_cast<std::size_t>(count) ? lines.size() - count : 0;
       k < lines.size(); ++k) {
    out += "    " + lines[k] + "\n";
  }
  return out;
}

struct Child {
  dep::BenchRun run;
  fs::path partial;
  fs::path final_dir;
  Clock::time_point started;
};

// Starts `dep explore` for one episode into `partial`, stdout and stderr to partial/log.txt.
pid_t spawnEpisode(const fs::path& exe, const ChildGlobals& g, const dep::BenchSpec& spec,
                   const dep::BenchPlanner& planner, const dep::BenchRun& run,
                   const fs::path& partial) {
  std::vector<std::string> args = {exe.string(), "-q"};
  if (!g.worlds_dir.empty()) args.insert(args.end(), {"--worlds-dir", g.worlds_dir});
  if (g.strict) args.push_back("--strict");
  args.insert(args.end(), {"explore", run.scenario, "--planner", planner.planner, "--seed",
                           std::to_string(run.seed), "--out", partial.string(), "--max-time"});
  char t[64];
  std::snprintf(t, sizeof(t), "%.17g", spec.max_time_s);
  args.emplace_back(t);
  if (spec.deterministic) args.emplace_back("--deterministic");
  if (!spec.params_file.empty()) args.insert(args.end(), {"--params", spec.params_file});
  for (const auto& o : spec.overrides) args.insert(args.end(), {"--set", o});
  for (const auto& o : planner.overrides) args.insert(args.end(), {"--set", o});

  fs::create_directories(partial);
  const std::string log = (partial / "log.txt").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    throw dep::ConfigError(exe.string(),
                           std::string("cannot start an episode: ") + std::strerror(rc));
  }
  return pid;
}

// Runs `args` (no shell), its stdout to stderr (or nowhere when quiet); returns its exit code,
// or -1 if it could not start or did not exit normally.
int runTool(const std::vector<std::string>& args, bool quiet) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  } else {
    posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  }
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Where tools/bench_plots.py is: $DEP_TOOLS_DIR, the install's share/dep/tools, the source tree.
fs::path plotScript() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("DEP_TOOLS_DIR")) candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "dep" / "tools");
  candidates.emplace_back(DEP_SOURCE_TOOLS_DIR);
  for (const auto& dir : candidates) {
    if (fs::is_regular_file(dir / "bench_plots.py", ec)) return dir / "bench_plots.py";
  }
  return {};
}

}  // namespace

int runPlannersCommand() {
  dep::PlannerRegistry registry;
  dep::registerBuiltinPlanners(registry);
  std::printf("Planners (dep explore --planner, dep bench --planners):\n");
  for (const auto& [name, description] : registry.list()) {
    std::printf("  %-12s %s\n", name.c_str(), description.c_str());
  }
  std::printf("\nBench variants (dep bench --planners):\n");
  for (const auto& [name, description] : dep::benchPlannerVariants()) {
    std::printf("  %-12s %s\n", name.c_str(), description.c_str());
  }
  return 0;
}

int runBenchCommand(const ChildGlobals& g, const BenchArgs& a) {
  dep::PlannerRegistry registry;
  dep::registerBuiltinPlanners(registry);
  dep::BenchSpec spec;
  if (!a.preset.empty()) spec = dep::benchPreset(a.preset, registry);
  if (!a.scenarios.empty()) spec.scenarios = splitList(a.scenarios);
  if (!a.planners.empty()) spec.planners = splitList(a.planners);
  if (a.seeds > 0 && !a.seed_list.empty()) {
    throw dep::ConfigError("--seeds", "give either --seeds or --seed-list, not both");
  }
  if (a.seeds > 0) {
    spec.seeds.clear();
    for (int k = 1; k <= a.seeds; ++k) spec.seeds.push_back(static_cast<std::uint64_t>(k));
  }
  if (!a.seed_list.empty()) spec.seeds = a.seed_list;
  if (a.preset.empty()) {
    if (spec.planners.empty()) spec.planners = {"dep"};
    if (spec.seeds.empty()) spec.seeds = {1};
  }
  if (a.max_time_s) spec.max_time_s = *a.max_time_s;
  if (a.deterministic) spec.deterministic = true;
  if (!a.params_file.empty()) spec.params_file = fs::absolute(a.params_file).string();
  spec.overrides = a.overrides;
  spec.validate();
  if (a.jobs < 1) throw dep::ConfigError("--jobs", "expected at least 1");
  const dep::BenchShard shard = a.shard.empty() ? dep::BenchShard{} : dep::parseShard(a.shard);

  // Everything an episode would reject is checked here, before anything runs.
  std::map<fs::path, std::string> names;
  for (auto& s : spec.scenarios) {
    s = checkScenario(s, g);
    const auto dir = dep::runDirectory({}, {s, "", 0});
    if (!names.emplace(dir, s).second) {
      throw dep::ConfigError("--scenarios", "'" + names[dir] + "' and '" + s +
                                                "' would share the folder " + dir.string());
    }
  }
  dep::ParamSet params;
  if (!spec.params_file.empty()) params = dep::loadParamsFile(spec.params_file);
  for (const auto& o : spec.overrides) dep::applyParamOverride(params, o);
  (void)dep::readSessionParams(params);
  std::map<std::string, dep::BenchPlanner> planners;
  std::set<std::string> maybe_seed_free;
  for (const auto& name : spec.planners) {
    const dep::BenchPlanner p = dep::resolveBenchPlanner(name, registry);
    dep::ParamSet with = params;
    for (const auto& o : p.overrides) dep::applyParamOverride(with, o);
    dep::checkParamGroups(with, p.planner, registry);
    const auto made = registry.create(p.planner, with.sub(p.planner));
    // Deterministic episodes of such a planner may not depend on the seed (the camera must be
    // noise-free too, which only the episode knows): its other seeds wait for the first.
    if (spec.deterministic && !made->specs().draws_random) maybe_seed_free.insert(name);
    planners.emplace(name, p);
  }

  const fs::path out = fs::absolute(a.out);
  dep::BenchSpec previous;
  if (dep::readBenchManifest(out, &previous, nullptr, nullptr)) {
    if (!dep::sameSettings(previous, spec)) {
      throw dep::ConfigError(
          (out / "bench.json").string(),
          "this folder holds a sweep with other settings (max time, --deterministic, --params or "
          "--set); resume it with the same ones or use another --out");
    }
    // The folder's manifest lists everything ever run into it.
    auto merge = [](auto& into, const auto& from) {
      for (const auto& v : from) {
        if (std::find(into.begin(), into.end(), v) == into.end()) into.push_back(v);
      }
    };
    merge(previous.scenarios, spec.scenarios);
    merge(previous.planners, spec.planners);
    merge(previous.seeds, spec.seeds);
    dep::writeBenchManifest(out, previous, dep::currentMachine());
  } else {
    dep::writeBenchManifest(out, spec, dep::currentMachine());
  }

  const auto all = dep::shardRuns(dep::expandRuns(spec), shard);
  std::vector<dep::BenchRun> todo;
  for (const auto& r : dep::leadsFirst(all)) {
    if (!dep::runFinished(dep::runDirectory(out, r))) todo.push_back(r);
  }
  const std::size_t skipped = all.size() - todo.size();
  std::fprintf(stderr,
               "dep bench: %zu episodes (shard %d/%d), %zu already done, %zu to run, %d at a "
               "time, into %s\n",
               all.size(), shard.index, shard.count, skipped, todo.size(), a.jobs,
               out.string().c_str());

  const fs::path exe = selfExecutable();
  const auto t0 = Clock::now();
  std::map<pid_t, Child> running;
  std::size_t done = 0;
  std::vector<std::string> failed;
  double episode_wall_sum = 0.0;
  std::size_t copied = 0;
  const auto progress = [&](const std::string& what, double wall, const std::string& result) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const double ran = static_cast<double>(done - copied);
    const double remaining = static_cast<double>(todo.size() - done);
    const double eta = ran > 0.0
                           ? episode_wall_sum / ran * remaining /
                                 static_cast<double>(std::min<std::size_t>(a.jobs, todo.size()))
                           : 0.0;
    const int width = 24;
    const int filled =
        static_cast<int>(width * static_cast<double>(done) / static_cast<double>(todo.size()));
    std::fprintf(stderr, "[%s%s] %zu/%zu  elapsed %s  eta %s  %s (%.0f s wall): %s\n",
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
                 todo.size(), clockText(elapsed).c_str(), clockText(eta).c_str(), what.c_str(),
                 wall, result.c_str());
  };
  std::vector<dep::BenchRun> pending = todo;
  // The next episode to start: the first pending one, except that a possibly seed-independent one
  // waits while another seed of it runs (it may then be copied instead).
  const auto startable = [&]() -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < pending.size(); ++i) {
      const dep::BenchRun& r = pending[i];
      const bool waits =
          maybe_seed_free.count(r.planner) != 0 &&
          std::any_of(running.begin(), running.end(), [&](const auto& kv) {
            return kv.second.run.scenario == r.scenario && kv.second.run.planner == r.planner;
          });
      if (!waits) return i;
    }
    return std::nullopt;
  };
  while (!pending.empty() || !running.empty()) {
    while (running.size() < static_cast<std::size_t>(a.jobs)) {
      const std::optional<std::size_t> pick = startable();
      if (!pick) break;
      const dep::BenchRun run = pending[*pick];
      pending.erase(pending.begin() + static_cast<std::ptrdiff_t>(*pick));
      // Every seed gives a seed-independent run: copy the one already done (or, if that copy
      // fails, run the episode after all).
      if (const auto from = dep::seedIndependentSource(out, run)) {
        const std::string name =
            fs::relative(dep::runDirectory(out, run), out / "runs").generic_string();
        try {
          dep::replicateRun(out, run, *from);
          ++done;
          ++copied;
          progress(name, 0.0, "copied from seed " + std::to_string(*from) + " (seed-independent)");
          continue;
        } catch (const std::exception& e) {
          std::fprintf(stderr,
                       "dep bench: warning: could not copy %s from seed %llu (%s); running it\n",
                       name.c_str(), static_cast<unsigned long long>(*from), e.what());
        }
      }
      Child c{run, {}, dep::runDirectory(out, run), Clock::now()};
      c.partial = c.final_dir;
      c.partial += ".partial";
      std::error_code ec;
      fs::remove_all(c.partial, ec);
      const pid_t pid = spawnEpisode(exe, g, spec, planners.at(run.planner), run, c.partial);
      running.emplace(pid, std::move(c));
    }
    if (running.empty()) continue;  // every episode started so far was a copy
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw dep::ConfigError("dep bench", std::string("waitpid failed: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    Child c = std::move(it->second);
    running.erase(it);
    ++done;
    const double wall = std::chrono::duration<double>(Clock::now() - c.started).count();
    episode_wall_sum += wall;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && dep::runFinished(c.partial);
    std::string result;
    if (ok) {
      std::error_code ec;
      fs::remove_all(c.final_dir, ec);
      fs::rename(c.partial, c.final_dir);
      try {
        const dep::BenchRow row = dep::readBenchRow(c.final_dir, c.run);
        char buf[160];
        std::snprintf(buf, sizeof(buf), "%s, coverage %.3f, %.0f s, collisions %d/%d",
                      row.status.c_str(), row.coverage_final, row.timeOrDuration_s(),
                      row.static_collisions, row.dynamic_collisions);
        result = buf;
      } catch (const dep::ConfigError& e) {
        result = std::string("unreadable result: ") + e.what();
      }
    } else {
      const std::string why = WIFEXITED(status) ? "exit code " + std::to_string(WEXITSTATUS(status))
                                                : "signal " + std::to_string(WTERMSIG(status));
      failed.push_back((c.partial / "log.txt").string());
      result = "FAILED (" + why + "), log " + (c.partial / "log.txt").string() + ":\n" +
               lastLines(c.partial / "log.txt", 5);
    }
    progress(fs::relative(c.final_dir, out / "runs").generic_string(), wall, result);
  }
  if (copied > 0) {
    std::fprintf(stderr,
                 "dep bench: %zu episodes were copies of seed-independent runs (planners that "
                 "draw nothing at random, noise-free camera, deterministic compute)\n",
                 copied);
  }
  if (!a.no_report) {
    ReportArgs r;
    r.dirs = {out.string()};
    (void)runReportCommand(g, r);
  }
  if (!failed.empty()) {
    std::fprintf(stderr, "dep bench: %zu episodes failed; rerun the same command to retry them\n",
                 failed.size());
    return 1;
  }
  return 0;
}

int runReportCommand(const ChildGlobals& g, const ReportArgs& a) {
  if (a.dirs.empty()) throw dep::ConfigError("dep report", "no bench folder given");
  std::vector<fs::path> dirs;
  for (const auto& d : a.dirs) dirs.emplace_back(d);
  const dep::BenchRows found = dep::collectBenchRows(dirs);
  const fs::path out = a.out.empty() ? dirs.front() : fs::path(a.out);
  dep::writeFileAtomic(out / "results.jsonl", dep::resultsJsonl(found.rows, out));

  std::vector<std::pair<std::string, std::string>> plots;
  std::string note;
  const fs::path script = plotScript();
  if (a.no_plots) {
    note = "Plots were not made (--no-plots).";
  } else if (script.empty()) {
    note = "Plots were not made: tools/bench_plots.py was not found (set DEP_TOOLS_DIR).";
  } else {
    const fs::path plot_dir = out / "plots";
    std::error_code ec;
    // Debian's interpreter first: it is the one with Debian's matplotlib.
    const std::string python = fs::exists("/usr/bin/python3", ec) ? "/usr/bin/python3" : "python3";
    const std::vector<std::string> args = {python,      script.string(),
                                           "--results", (out / "results.jsonl").string(),
                                           "--out",     plot_dir.string()};
    std::string cmd;
    for (const auto& arg : args) cmd += (cmd.empty() ? "" : " ") + arg;
    fs::remove(plot_dir / "plots.json", ec);  // a stale manifest must not pass for this run's
    const int rc = runTool(args, g.quiet);
    const fs::path manifest = plot_dir / "plots.json";
    if (rc != 0 || !fs::is_regular_file(manifest, ec)) {
      note = "Plots were not made: `" + cmd +
             "` failed (python3 with matplotlib is needed: "
             "apt install python3-matplotlib).";
      std::fprintf(stderr, "dep report: warning: %s\n", note.c_str());
    } else {
      const auto j = nlohmann::json::parse(dep::readFile(manifest));
      for (const auto& p : j) {
        plots.emplace_back("plots/" + p.at("file").get<std::string>(),
                           p.at("caption").get<std::string>());
      }
    }
  }
  dep::writeFileAtomic(out / "report.md", dep::reportMarkdown(found, dirs, plots, note));
  if (!g.quiet) {
    std::fprintf(stderr, "dep report: %zu episodes -> %s, %s\n", found.rows.size(),
                 (out / "report.md").string().c_str(), (out / "results.jsonl").string().c_str());
  }
  return 0;
}

}  // namespace depcli
