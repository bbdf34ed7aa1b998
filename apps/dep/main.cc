// The `dep` command line: one executable, one subcommand per tool.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench_command.h"
#include "dep/core/config_error.h"
#include "dep/core/paths.h"
#include "dep/core/version.h"
#include "dep/io/builtin_scenarios.h"
#include "dep/io/image.h"
#include "dep/io/params_file.h"
#include "dep/io/scenario_loader.h"
#include "dep/planners/builtin_planners.h"
#include "dep/session/explore_session.h"
#include "dep/session/fly_session.h"
#include "dep/session/outputs.h"
#include "dep/session/world_render.h"
#include "dep/sim/ground_truth.h"
#include "dep/sim/ray_scene.h"

namespace {

using Json = nlohmann::ordered_json;

struct GlobalOptions {
  std::string worlds_dir;
  bool strict = false;
  bool quiet = false;
};

dep::ScenarioLoadOptions loadOptions(const GlobalOptions& g) {
  dep::ScenarioLoadOptions o;
  o.worlds_dir = g.worlds_dir.empty() ? dep::worldsDir(DEP_DEFAULT_WORLDS_DIR)
                                      : std::filesystem::path(g.worlds_dir);
  o.strict = g.strict;
  o.log = dep::LogSink([quiet = g.quiet](dep::LogLevel level, std::string_view msg) {
    if (quiet && level < dep::LogLevel::kWarning) return;
    std::cerr << "dep: " << dep::toString(level) << ": " << msg << "\n";
  });
  return o;
}

Json vec(const dep::Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

int runScenarios(bool json) {
  const auto list = dep::builtinScenarios();
  if (json) {
    Json j = Json::array();
    for (const auto& s : list)
      j.push_back({{"name", s.name}, {"group", s.group}, {"description", s.description}});
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::string group;
  for (const auto& s : list) {
    if (s.group != group) {
      group = s.group;
      std::cout << (group == "builtin" ? "Built-in scenarios (run anywhere):\n"
                                       : "\nGazebo-world scenarios (need DEP_WORLDS_DIR):\n");
    }
    std::printf("  %-16s %s\n", s.name.c_str(), s.description.c_str());
  }
  return 0;
}

int runWorldInfo(const GlobalOptions& g, const std::string& target, bool json) {
  const dep::Scenario sc = dep::loadScenario(target, loadOptions(g));
  const dep::Aabb geo = sc.world.static_mesh.bounds();
  if (json) {
    Json j;
    j["name"] = sc.name;
    j["source"] = sc.source;
    j["description"] = sc.description;
    j["bounds"] = {{"min", vec(sc.bounds.min)}, {"max", vec(sc.bounds.max)}};
    j["geometry_bounds"] =
        geo.empty() ? Json(nullptr) : Json({{"min", vec(geo.min)}, {"max", vec(geo.max)}});
    j["triangles"] = sc.world.static_mesh.triangleCount();
    j["start"] = {{"position", vec(sc.start.position_m)},
                  {"yaw_deg", sc.start.yaw_rad * 180.0 / M_PI}};
    Json walkers = Json::array();
    for (const auto& w : sc.world.walkers) {
      Json wp = Json::array();
      for (const auto& p : w.waypoints_m) wp.push_back(vec(p));
      walkers.push_back(
          {{"name", w.name},
           {"mode", w.mode == dep::WalkerPathMode::kLoop ? "loop" : "back_and_forth"},
           {"speed_mps", w.speed_mps},
           {"behaviour", w.behaviour == dep::WalkerBehaviour::kYield ? "yield" : "ignore"},
           {"waypoints", wp}});
    }
    j["walkers"] = walkers;
    j["map_resolution_m"] = sc.map_resolution_m;
    j["warnings"] = sc.world.warnings;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("scenario   %s (%s)\n", sc.name.c_str(), sc.source.c_str());
  if (!sc.description.empty()) std::printf("           %s\n", sc.description.c_str());
  const dep::Vec3 s = sc.bounds.size();
  std::printf("bounds     [%.2f, %.2f, %.2f] .. [%.2f, %.2f, %.2f]  (%.1f x %.1f x %.1f m)\n",
              sc.bounds.min.x(), sc.bounds.min.y(), sc.bounds.min.z(), sc.bounds.max.x(),
              sc.bounds.max.y(), sc.bounds.max.z(), s.x(), s.y(), s.z());
  if (!geo.empty()) {
    std::printf("geometry   [%.2f, %.2f, %.2f] .. [%.2f, %.2f, %.2f]\n", geo.min.x(), geo.min.y(),
                geo.min.z(), geo.max.x(), geo.max.y(), geo.max.z());
  }
  std::printf("triangles  %zu\n", sc.world.static_mesh.triangleCount());
  std::printf("start      (%.2f, %.2f, %.2f) yaw %.1f deg\n", sc.start.position_m.x(),
              sc.start.position_m.y(), sc.start.position_m.z(), sc.start.yaw_rad * 180.0 / M_PI);
  std::printf("walkers    %zu\n", sc.world.walkers.size());
  for (const auto& w : sc.world.walkers) {
    std::printf("  %-20s %zu waypoints, %s, %.2f m/s%s\n", w.name.c_str(), w.waypoints_m.size(),
                w.mode == dep::WalkerPathMode::kLoop ? "loop" : "back-and-forth", w.speed_mps,
                w.behaviour == dep::WalkerBehaviour::kYield ? ", yields" : "");
  }
  std::printf("warnings   %zu\n", sc.world.warnings.size());
  for (const auto& w : sc.world.warnings) std::printf("  %s\n", w.c_str());
  return 0;
}

int runWorldRender(const GlobalOptions& g, const std::string& target, const std::string& out,
                   const std::string& mode, double z, double res, bool show_reachable) {
  const dep::Scenario sc = dep::loadScenario(target, loadOptions(g));
  dep::WorldRenderOptions o;
  if (mode == "height") {
    o.mode = dep::WorldRenderMode::kHeightMap;
    if (std::isfinite(z)) o.cut_z_m = z;
  } else {
    o.mode = dep::WorldRenderMode::kOccupancySlice;
    if (std::isfinite(z)) o.slice_z_m = z;
  }
  o.resolution_m = res;
  dep::RayScene scene(sc.world.static_mesh);
  std::optional<dep::ObservableSet> observable;
  if (show_reachable) {
    dep::GroundTruth truth(scene, sc.robot, sc.bounds, sc.map_resolution_m);
    observable = truth.observableSet(sc.start.position_m);
    o.observable = &*observable;
  }
  dep::Image img;
  dep::renderWorldTopDown(sc, scene, o, &img);
  const std::filesystem::path out_path(out);
  if (out_path.has_parent_path()) std::filesystem::create_directories(out_path.parent_path());
  img.writePng(out);
  if (!g.quiet) std::printf("wrote %s (%d x %d px)\n", out.c_str(), img.width(), img.height());
  return 0;
}

struct FlyArgs {
  std::string scenario = "cafe";
  std::string path_file;
  std::string out_dir;
  std::uint64_t seed = 0;
  double max_time_s = 3600.0;
  bool no_scan = false;
  std::string sensor_preset;
};

// --sensor-preset paper: the paper's resolution and rate, keeping the scenario's range, noise and
// mount.
void applySensorPreset(const std::string& preset, dep::Scenario& sc) {
  if (preset != "paper") return;
  dep::CameraParams p = dep::CameraParams::paper();
  p.range_m = sc.sensor.range_m;
  p.noise_stddev_m = sc.sensor.noise_stddev_m;
  p.mount_offset_m = sc.sensor.mount_offset_m;
  sc.sensor = p;
}

int runFlyCommand(const GlobalOptions& g, const FlyArgs& a) {
  dep::Scenario sc = dep::loadScenario(a.scenario, loadOptions(g));
  applySensorPreset(a.sensor_preset, sc);
  dep::FlyOptions o;
  o.path = dep::readWaypointsCsv(a.path_file);
  o.seed = a.seed;
  o.max_time_s = a.max_time_s;
  o.start_scan = !a.no_scan;
  if (!g.quiet) {
    // A terminal gets a line rewritten every simulated second; a log gets one line per 30 s.
    const bool tty = isatty(fileno(stderr)) != 0;
    o.progress = [tty](const dep::FlyProgress& p) {
      if (!tty && static_cast<long>(std::lround(p.time_s)) % 30 != 0) return;
      std::fprintf(stderr, "%s  t %7.1f s  coverage %5.1f%%  waypoint %zu/%zu  collisions %d/%d%s",
                   tty ? "\r" : "", p.time_s, 100.0 * p.coverage, p.waypoint, p.waypoints,
                   p.static_collisions, p.dynamic_collisions, tty ? "   " : "\n");
    };
  }
  const auto wall0 = std::chrono::steady_clock::now();
  dep::FlyResult result = dep::runFly(sc, o);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!g.quiet && isatty(fileno(stderr)) != 0) std::fprintf(stderr, "\n");
  Json params;
  params["path_file"] = a.path_file;
  params["waypoints"] = o.path.size();
  params["start_scan"] = o.start_scan;
  params["max_time_s"] = o.max_time_s;
  params["sensor"] = {{"width_px", sc.sensor.width_px},
                      {"height_px", sc.sensor.height_px},
                      {"rate_hz", sc.sensor.rate_hz},
                      {"range_m", sc.sensor.range_m},
                      {"hfov_deg", sc.sensor.hfov_deg},
                      {"vfov_deg", sc.sensor.vfov_deg},
                      {"noise_stddev_m", sc.sensor.noise_stddev_m}};
  dep::writeRunOutputs(result.record, *result.map, params.dump(), a.out_dir);
  const dep::RunRecord& r = result.record;
  std::printf("dep fly %s: %s after %.1f s simulated (%.2f s wall)\n", sc.name.c_str(),
              r.status.c_str(), r.duration_s, wall_s);
  std::printf("  coverage %.1f%% of %lld observable voxels, explored %.1f m^3\n",
              100.0 * r.finalCoverage(), static_cast<long long>(r.observable_voxels),
              r.finalExploredVolume_m3());
  std::printf("  path %.1f m, mean speed %.3f m/s, %lld frames\n", r.path_length_m,
              r.meanSpeed_mps(), static_cast<long long>(r.frames));
  const std::string walker_clearance =
      std::isfinite(r.safety.min_walker_clearance_m)
          ? std::to_string(r.safety.min_walker_clearance_m).substr(0, 4) + " m"
          : std::string("- (no walkers)");
  std::printf("  collisions: %d static, %d dynamic; min clearance %.2f m, to walkers %s\n",
              r.safety.static_collisions, r.safety.dynamic_collisions,
              r.safety.min_static_clearance_m, walker_clearance.c_str());
  std::printf("  wrote %s/{metrics.json,coverage.csv,trajectory.csv,map.bt}\n", a.out_dir.c_str());
  return 0;
}

struct ExploreArgs {
  std::string scenario = "cafe";
  std::string planner = "dep";
  std::string out_dir;
  std::string params_file;
  std::vector<std::string> overrides;
  std::uint64_t seed = 0;
  double max_time_s = 1800.0;
  bool deterministic = false;
  bool verbose = false;
  std::string sensor_preset;
};

std::string optSeconds(const std::optional<double>& v) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f s", *v);
  return buf;
}

int runExploreCommand(const GlobalOptions& g, const ExploreArgs& a) {
  dep::PlannerRegistry registry;
  dep::registerBuiltinPlanners(registry);
  // Cheap checks first, so a typo fails before the scenario and its ground truth are built.
  if (!registry.has(a.planner)) (void)registry.create(a.planner, {});
  dep::ParamSet params;
  if (!a.params_file.empty()) params = dep::loadParamsFile(a.params_file);
  for (const std::string& item : a.overrides) dep::applyParamOverride(params, item);
  dep::checkParamGroups(params, a.planner, registry);
  (void)dep::readSessionParams(params);

  dep::Scenario sc = dep::loadScenario(a.scenario, loadOptions(g));
  applySensorPreset(a.sensor_preset, sc);
  dep::ExploreOptions o;
  o.planner = a.planner;
  o.params = params;
  o.seed = a.seed;
  o.max_time_s = a.max_time_s;
  o.deterministic = a.deterministic;
  // The session's and the planner's per-call details (debug) would drown the progress lines.
  o.log = dep::LogSink(
      [quiet = g.quiet, verbose = a.verbose](dep::LogLevel level, std::string_view msg) {
        if ((level == dep::LogLevel::kDebug && !verbose) ||
            (quiet && level < dep::LogLevel::kWarning)) {
          return;
        }
        std::cerr << "dep: " << dep::toString(level) << ": " << msg << "\n";
      });
  const bool tty = isatty(fileno(stderr)) != 0;
  if (!g.quiet) {
    // A terminal gets a line rewritten every simulated second; a log gets one line per 30 s.
    o.progress_period_s = tty ? 1.0 : 30.0;
    o.progress = [tty](const dep::ExploreProgress& p) {
      std::fprintf(stderr,
                   "%s  t %7.1f s  coverage %5.1f%%  nodes %6zu  iterations %4d  replans %3d  "
                   "collisions %d/%d%s",
                   tty ? "\r" : "", p.time_s, 100.0 * p.coverage, p.nodes, p.iterations, p.replans,
                   p.static_collisions, p.dynamic_collisions, tty ? "   " : "\n");
    };
  }
  dep::ExploreResult result = dep::runExploration(sc, registry, o);
  if (!g.quiet && tty) std::fprintf(stderr, "\n");
  dep::writeExploreOutputs(result, a.out_dir);

  const dep::RunRecord& r = result.record;
  const dep::ExploreRecord& e = *r.explore;
  std::printf("dep explore %s with %s: %s after %.1f s simulated (%.2f s wall)\n", sc.name.c_str(),
              a.planner.c_str(), r.status.c_str(), r.duration_s, e.wall_time_s);
  std::printf(
      "  exploration time %s, coverage %.1f%% of %lld observable voxels, explored %.1f m^3\n",
      optSeconds(e.exploration_time_s).c_str(), 100.0 * r.finalCoverage(),
      static_cast<long long>(r.observable_voxels), r.finalExploredVolume_m3());
  std::printf("  path %.1f m, mean speed %.3f m/s\n", r.path_length_m, r.meanSpeed_mps());
  std::vector<double> plan_ms;
  for (const auto& c : e.plan_calls) {
    if (!c.replan) plan_ms.push_back(1e3 * c.cpu_s);
  }
  const auto s = dep::summarize(plan_ms);
  std::printf("  %d iterations, plan time median %.1f ms, p95 %.1f ms (%s); %d replans\n",
              e.iterations, s ? s->median : 0.0, s ? s->p95 : 0.0,
              e.deterministic ? "measured, charged as fixed" : "measured", e.replans);
  std::printf("  collisions: %d static, %d dynamic\n", r.safety.static_collisions,
              r.safety.dynamic_collisions);
  std::printf(
      "  wrote %s/{metrics.json,timing.json,coverage.csv,trajectory.csv,map.bt,roadmap.png}\n",
      a.out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "DEP: autonomous UAV exploration of unknown, dynamic environments.\n"
      "Scenarios are built-in names (see `dep scenarios`) or scenario YAML files "
      "(docs/scenario-format.md)."};
  app.set_version_flag("--version", std::string("dep ") + dep::kVersion);
  app.require_subcommand(1);
  app.fallthrough();  // global flags may follow the subcommand
  GlobalOptions g;
  app.add_option("--worlds-dir", g.worlds_dir,
                 "Gazebo worlds folder for ${DEP_WORLDS_DIR} (default: $DEP_WORLDS_DIR, else the "
                 "build's ../shared/worlds)");
  app.add_flag("--strict", g.strict, "Treat missing meshes and models as errors");
  app.add_flag("-q,--quiet", g.quiet, "Print only results and errors");

  bool scenarios_json = false;
  auto* scenarios = app.add_subcommand("scenarios", "List the built-in scenarios");
  scenarios->add_flag("--json", scenarios_json, "Print as JSON");

  auto* world = app.add_subcommand("world", "Inspect a scenario's world");
  world->require_subcommand(1);
  std::string info_target = "cafe";
  bool info_json = false;
  auto* info = world->add_subcommand(
      "info", "Print bounds, triangle count, walkers, start pose and warnings");
  info->add_option("scenario", info_target, "Built-in scenario name or scenario file")
      ->capture_default_str();
  info->add_flag("--json", info_json, "Print as JSON");
  std::string render_target = "cafe";
  std::string render_out;
  std::string render_mode = "height";
  double render_z = std::numeric_limits<double>::quiet_NaN();
  double render_res = 0.05;
  bool render_reachable = false;
  auto* render = world->add_subcommand(
      "render", "Write a top-down picture (height map or occupancy slice, walker paths, start)");
  render->add_option("scenario", render_target, "Built-in scenario name or scenario file")
      ->capture_default_str();
  render->add_option("--out", render_out, "Output PNG file")->required();
  render->add_option("--mode", render_mode, "height (height map) or slice (occupancy slice)")
      ->check(CLI::IsMember({"height", "slice"}))
      ->capture_default_str();
  render->add_option("--z", render_z,
                     "Cut height for height maps, slice height for slices [m] (default: 2 m above "
                     "the floor of the bounds / the start height)");
  render->add_option("--resolution", render_res, "Metres per pixel")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  render->add_flag("--reachable", render_reachable,
                   "Tint the voxels of the observable set (reachable free space)");

  FlyArgs fly_args;
  auto* fly = app.add_subcommand(
      "fly",
      "Fly a given path through the whole stack (render, map, coverage) and write "
      "metrics.json, coverage.csv, trajectory.csv and map.bt");
  fly->add_option("scenario", fly_args.scenario, "Built-in scenario name or scenario file")
      ->capture_default_str();
  fly->add_option("--path", fly_args.path_file, "Waypoint CSV: x,y,z[,yaw_deg] per line")
      ->required();
  fly->add_option("--out", fly_args.out_dir, "Output folder")->required();
  fly->add_option("--seed", fly_args.seed, "Seed for sensor noise")->capture_default_str();
  fly->add_option("--max-time", fly_args.max_time_s, "Simulated time limit [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  fly->add_flag("--no-scan", fly_args.no_scan, "Skip the 360 deg yaw scan at the start");
  fly->add_option("--sensor-preset", fly_args.sensor_preset,
                  "default (160x120 @ 10 Hz) or paper (640x480 @ 30 Hz)")
      ->check(CLI::IsMember({"default", "paper"}));

  ExploreArgs explore_args;
  auto* explore = app.add_subcommand(
      "explore",
      "Explore a scenario with a planner (closed loop) and write metrics.json, timing.json, "
      "coverage.csv, trajectory.csv, map.bt and roadmap.png");
  explore->add_option("scenario", explore_args.scenario, "Built-in scenario name or scenario file")
      ->capture_default_str();
  explore->add_option("--planner", explore_args.planner, "Planner name")->capture_default_str();
  explore->add_option("--out", explore_args.out_dir, "Output folder")->required();
  explore->add_option("--seed", explore_args.seed, "Seed (sensor noise, planner sampling)")
      ->capture_default_str();
  explore->add_option("--params", explore_args.params_file,
                      "Params file (YAML; groups session, compute, threat, tracker, collision, "
                      "map, esdf, sim and <planner>)");
  explore->add_option("--set", explore_args.overrides, "Override one parameter: key=value")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  explore->add_option("--max-time", explore_args.max_time_s, "Simulated time limit [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  explore->add_flag("--deterministic", explore_args.deterministic,
                    "Charge a fixed simulated time per planning call (compute.fixed_s) instead of "
                    "the measured CPU time, so runs repeat exactly");
  explore->add_flag("-v,--verbose", explore_args.verbose,
                    "Also print the session's and the planner's debug messages (every failed "
                    "plan, every threat)");
  explore
      ->add_option("--sensor-preset", explore_args.sensor_preset,
                   "default (160x120 @ 10 Hz) or paper (640x480 @ 30 Hz)")
      ->check(CLI::IsMember({"default", "paper"}));

  auto* planners_cmd = app.add_subcommand("planners", "List the planners and bench variants");

  depcli::BenchArgs bench_args;
  auto* bench = app.add_subcommand(
      "bench",
      "Run a benchmark sweep (scenarios x planners x seeds), one `dep explore` per episode, J at a "
      "time, resumable; then write the report (docs/benchmarking.md)");
  bench
      ->add_option("--preset", bench_args.preset,
                   "smoke (2 scenarios, every planner, 2 seeds) or paper (12 scenarios, every "
                   "planner and dep-noopt, 10 seeds); the other options override its parts")
      ->check(CLI::IsMember({"smoke", "paper"}));
  bench->add_option("--scenarios", bench_args.scenarios, "Comma-separated scenarios");
  bench->add_option("--planners", bench_args.planners,
                    "Comma-separated planners (registered names, or dep-noopt); default dep");
  bench->add_option("--seeds", bench_args.seeds, "Seeds 1..N")->check(CLI::PositiveNumber);
  bench->add_option("--seed-list", bench_args.seed_list, "Explicit seeds, comma-separated")
      ->delimiter(',');
  bench->add_option("--jobs,-j", bench_args.jobs, "Episodes run at a time")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  bench->add_option("--shard", bench_args.shard,
                    "Run only slice i of n (i/n), e.g. for a cluster array job; merge the "
                    "folders with `dep report`");
  bench->add_option("--out", bench_args.out, "Output folder (finished episodes are skipped)")
      ->capture_default_str();
  bench->add_option("--params", bench_args.params_file, "Params file for every episode");
  bench->add_option("--set", bench_args.overrides, "Override one parameter: key=value")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  bench
      ->add_option("--max-time", bench_args.max_time_s,
                   "Simulated time limit per episode [s] (default 1800, or the preset's)")
      ->check(CLI::PositiveNumber);
  bench->add_flag("--deterministic", bench_args.deterministic,
                  "Every episode with `dep explore --deterministic` (presets always are)");
  bench->add_flag("--no-report", bench_args.no_report, "Do not write the report at the end");

  depcli::ReportArgs report_args;
  auto* report = app.add_subcommand(
      "report",
      "Write results.jsonl, report.md and plots for one or more bench folders (shards merge)");
  report->add_option("dirs", report_args.dirs, "Bench folders")->required();
  report->add_option("--out", report_args.out, "Output folder (default: the first folder)");
  report->add_flag("--no-plots", report_args.no_plots, "Skip the plots (no python3 needed)");

  CLI11_PARSE(app, argc, argv);
  try {
    if (scenarios->parsed()) return runScenarios(scenarios_json);
    if (planners_cmd->parsed()) return depcli::runPlannersCommand();
    if (info->parsed()) return runWorldInfo(g, info_target, info_json);
    if (render->parsed()) {
      return runWorldRender(g, render_target, render_out, render_mode, render_z, render_res,
                            render_reachable);
    }
    if (fly->parsed()) return runFlyCommand(g, fly_args);
    if (explore->parsed()) return runExploreCommand(g, explore_args);
    const depcli::ChildGlobals cg{g.worlds_dir, g.strict, g.quiet};
    if (bench->parsed()) return depcli::runBenchCommand(cg, bench_args);
    if (report->parsed()) return depcli::runReportCommand(cg, report_args);
  } catch (const dep::ConfigError& e) {
    std::cerr << "dep: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dep: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
