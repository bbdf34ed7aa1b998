#include "dep/session/explore_session.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>

#include "dep/core/clock.h"
#include "dep/core/config_error.h"
#include "dep/core/rng.h"
#include "dep/io/params_file.h"
#include "dep/planning/profile_check.h"
#include "dep/session/coverage.h"
#include "dep/session/outputs.h"

namespace dep {
namespace {

constexpr double kTimeEps = 1e-9;
// A confirmed track this close to a walker's box counts as tracking that walker [m], and the
// window before a contact in which such a match counts as "tracked before" [s].
constexpr double kTrackMatchDistance_m = 1.0;
constexpr double kTrackedBeforeWindow_s = 3.0;
// A walker is in view when at least kSightingMinSamples returns of a grid of
// kSightingSampleColumns columns lie in its box grown by kSightingBoxMargin_m; a sighting ends
// untracked when it has been out of view for kSightingEnd_s [s].
constexpr int kSightingSampleColumns = 40;
constexpr int kSightingMinSamples = 6;
constexpr double kSightingBoxMargin_m = 0.05;
constexpr double kSightingEnd_s = 1.0;
// A trajectory whose first waypoint is farther than this from the vehicle was planned from where
// the vehicle was when the (charged) computation started [m].
constexpr double kStartTolerance_m = 1e-3;
// The static re-check skips samples this close to the robot when the robot's own box is not
// known free (as DEP's own flown-profile check does), and looks this far ahead: several times
// the 0.6 s a stop from full speed takes, with the planning delay.
constexpr double kBlockedSkip_m = 0.3;
constexpr double kBlockHorizon_s = 3.0;

std::string numberText(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::string boolText(bool v) { return v ? "true" : "false"; }

std::string groupOf(const std::string& key) { return key.substr(0, key.find('.')); }

bool isSessionGroup(const std::string& group) {
  return std::any_of(std::begin(kSessionParamGroups), std::end(kSessionParamGroups),
                     [&](const char* g) { return group == g; });
}

constexpr std::pair<const char*, ComputeChargeParams::Mode> kComputeModes[] = {
    {"measured", ComputeChargeParams::Mode::kMeasured},
    {"deterministic", ComputeChargeParams::Mode::kDeterministic}};
constexpr std::pair<const char*, RaySampling> kRaySamplings[] = {
    {"sampled", RaySampling::kSampled}, {"per_pixel", RaySampling::kPerPixel}};

// Calls f(key, field) for every parameter of the session groups, in documented order; the one
// list both reading and writing use, so they cannot disagree. `P` is ExploreSessionParams, const
// or not.
template <typename P, typename F>
void visitSessionParams(P& p, F&& f) {
  f("session.start_scan", p.session.start_scan);
  f("session.recheck_static", p.session.recheck_static);
  f("session.plan_budget_s", p.session.plan_budget_s);
  f("session.sample_period_s", p.session.sample_period_s);
  f("session.max_failed_plans", p.session.max_failed_plans);
  f("session.min_growth_voxels", p.session.min_growth_voxels);
  f("session.complete_check_period_s", p.session.complete_check_period_s);
  f("session.stall_time_s", p.session.stall_time_s);
  f("session.stall_radius_m", p.session.stall_radius_m);
  f("session.stall_growth", p.session.stall_growth);
  f("compute.mode", p.compute.mode);
  f("compute.scale", p.compute.scale);
  f("compute.fixed_s", p.compute.fixed_s);
  f("threat.horizon_s", p.threat.horizon_s);
  f("threat.step_s", p.threat.step_s);
  f("threat.margin_m", p.threat.margin_m);
  f("threat.vertical_margin_m", p.threat.vertical_margin_m);
  forEachTrackerField(p.tracker, [&f](const char* name, auto& value) {
    const std::string key = std::string("tracker.") + name;
    f(key.c_str(), value);
  });
  f("collision.safety_margin_m", p.collision.safety_margin_m);
  f("collision.vertical_extra_m", p.collision.vertical_extra_m);
  f("map.p_hit", p.map.p_hit);
  f("map.p_miss", p.map.p_miss);
  f("map.p_clamp_min", p.map.p_clamp_min);
  f("map.p_clamp_max", p.map.p_clamp_max);
  f("map.p_occupied", p.map.p_occupied);
  f("map.ray_sampling", p.map.ray_sampling);
  f("esdf.max_distance_m", p.esdf.max_distance_m);
  f("esdf.unknown_as_occupied", p.esdf.unknown_as_occupied);
  f("sim.physics_dt_s", p.sim.physics_dt_s);
  f("sim.clearance_search_m", p.sim.clearance_search_m);
}

// Reads one key over the default already in the field (and marks it used).
class FieldReader {
 public:
  explicit FieldReader(const ParamSet& params) : params_(params) {}
  void operator()(const char* key, bool& v) const { params_.get(key, &v); }
  void operator()(const char* key, int& v) const { params_.get(key, &v); }
  void operator()(const char* key, double& v) const { params_.get(key, &v); }
  void operator()(const char* key, ComputeChargeParams::Mode& v) const {
    choice(key, v, kComputeModes);
  }
  void operator()(const char* key, RaySampling& v) const { choice(key, v, kRaySamplings); }

 private:
  template <typename E, std::size_t N>
  void choice(const std::string& key, E& value,
              const std::pair<const char*, E> (&options)[N]) const {
    if (!params_.has(key)) return;
    std::string text;
    params_.get(key, &text);
    std::string expected;
    for (const auto& [name, v] : options) {
      if (text == name) {
        value = v;
        return;
      }
      expected += (expected.empty() ? "" : " or ") + std::string(name);
    }
    const std::string source = params_.source(key);
    throw ConfigError(source.empty() ? key : source + ": " + key,
                      "expected " + expected + ", got \"" + text + "\"");
  }
  const ParamSet& params_;
};

template <typename E, std::size_t N>
std::string choiceName(E value, const std::pair<const char*, E> (&options)[N]) {
  for (const auto& [name, v] : options) {
    if (v == value) return name;
  }
  return "?";
}

// Writes one field as text (numbers in the shortest form that reads back exactly).
class FieldWriter {
 public:
  explicit FieldWriter(ParamSet& out) : out_(out) {}
  void operator()(const char* key, bool v) const { set(key, boolText(v)); }
  void operator()(const char* key, int v) const { set(key, std::to_string(v)); }
  void operator()(const char* key, double v) const { set(key, numberText(v)); }
  void operator()(const char* key, ComputeChargeParams::Mode v) const {
    set(key, choiceName(v, kComputeModes));
  }
  void operator()(const char* key, RaySampling v) const { set(key, choiceName(v, kRaySamplings)); }

 private:
  void set(const char* key, const std::string& text) const { out_.set(key, text, "effective"); }
  ParamSet& out_;
};

// Distance from a point to a closed box [m] (0 inside).
double distanceToBox(const Vec3& p, const Aabb& box) {
  const Vec3 d = (box.min - p).cwiseMax(p - box.max).cwiseMax(Vec3::Zero());
  return d.norm();
}

}  // namespace

void SessionParams::validate(const std::string& prefix) const {
  requirePositive(plan_budget_s, prefix + ".plan_budget_s");
  requirePositive(sample_period_s, prefix + ".sample_period_s");
  if (max_failed_plans < 1) {
    throw ConfigError(prefix + ".max_failed_plans",
                      "expected an integer >= 1, got " + std::to_string(max_failed_plans));
  }
  if (min_growth_voxels < 0) {
    throw ConfigError(prefix + ".min_growth_voxels",
                      "expected an integer >= 0, got " + std::to_string(min_growth_voxels));
  }
  requireNonNegative(complete_check_period_s, prefix + ".complete_check_period_s");
  requireNonNegative(stall_time_s, prefix + ".stall_time_s");
  requirePositive(stall_radius_m, prefix + ".stall_radius_m");
  requireNonNegative(stall_growth, prefix + ".stall_growth");
}

void ExploreSessionParams::validate() const {
  session.validate("session");
  compute.validate("compute");
  threat.validate("threat");
  tracker.validate("tracker");
  collision.validate("collision");
  map.validate("map");
  esdf.validate("esdf");
  sim.validate("sim");
}

ExploreSessionParams readSessionParams(const ParamSet& params) {
  // A copy, so the "used" marks of this read do not leak into the caller's set.
  const ParamSet p = params;
  ExploreSessionParams out;
  visitSessionParams(out, FieldReader(p));

  // Keys outside the session groups are someone else's business (checkParamGroups).
  for (const std::string& key : p.keys()) {
    if (!isSessionGroup(groupOf(key))) {
      std::string ignored;
      p.get(key, &ignored);
    }
  }
  p.requireAllUsed("session parameters");
  try {
    out.validate();
  } catch (const ConfigError& e) {
    // The range checks name the key; add where it was set (file and line, or command line).
    const std::string what = e.what();
    for (const std::string& key : p.keys()) {
      if (what.rfind(key + ":", 0) == 0 && !p.source(key).empty()) {
        throw ConfigError(p.source(key), what);
      }
    }
    throw;
  }
  return out;
}

void checkParamGroups(const ParamSet& params, const std::string& planner,
                      const PlannerRegistry& registry) {
  const ParamSet p = params;
  for (const std::string& key : p.keys()) {
    const std::string group = groupOf(key);
    if (key.find('.') != std::string::npos &&
        (isSessionGroup(group) || group == planner || registry.has(group))) {
      std::string ignored;
      p.get(key, &ignored);
    }
  }
  try {
    p.requireAllUsed("params");
  } catch (const ConfigError& e) {
    std::string groups;
    for (const char* g : kSessionParamGroups) groups += std::string(g) + ", ";
    throw ConfigError(std::string(e.what()) + " (expected keys <group>.<name> with group one of " +
                      groups + "or a planner name such as \"" + planner + "\")");
  }
}

ParamSet toParamSet(const ExploreSessionParams& sp) {
  ParamSet out;
  visitSessionParams(sp, FieldWriter(out));
  return out;
}

ExploreResult runExploration(const Scenario& scenario, const PlannerRegistry& registry,
                             const ExploreOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  requirePositive(options.max_time_s, "max_time_s");
  requirePositive(options.progress_period_s, "progress_period_s");
  // An unknown planner is reported as such (listing the known ones), not as unknown keys.
  if (!registry.has(options.planner)) (void)registry.create(options.planner, {});
  checkParamGroups(options.params, options.planner, registry);
  ExploreSessionParams sp = readSessionParams(options.params);
  if (options.deterministic) sp.compute.mode = ComputeChargeParams::Mode::kDeterministic;
  const bool deterministic = sp.compute.mode == ComputeChargeParams::Mode::kDeterministic;
  // Built first: an unknown planner or a bad planner key fails before the simulator is built.
  std::unique_ptr<ExplorationPlanner> planner =
      registry.create(options.planner, options.params.sub(options.planner));

  ExploreResult result;
  RunRecord& rec = result.record;
  rec.scenario = scenario.name;
  rec.mode = "explore";
  rec.planner = options.planner;
  rec.seed = options.seed;
  ExploreRecord& ex = rec.explore.emplace();
  ex.deterministic = deterministic;

  Simulator sim(scenario, options.seed, sp.sim);
  OccupancyMapParams map_params = sp.map;
  map_params.resolution_m = scenario.map_resolution_m;
  result.map = std::make_unique<OccupancyMap>(map_params, scenario.bounds);
  result.esdf = std::make_unique<Esdf>(*result.map, sp.esdf);
  OccupancyMap& map = *result.map;
  Esdf& esdf = *result.esdf;
  const PlannerSpecs specs = planner->specs();
  // Only a planner that declares it reads the ESDF; for the others it is not kept up to date
  // (it is a fifth of the frame cost in the tunnel).
  Esdf* const planner_esdf = specs.uses_esdf ? &esdf : nullptr;
  const CollisionChecker collision(map, scenario.robot, sp.collision, planner_esdf);
  // The bare robot box, for re-checking the trajectory in flight (planners may pass where the
  // margin does not fit, e.g. a narrow door).
  const CollisionChecker bare_collision(map, scenario.robot, CollisionParams{}, planner_esdf);
  DynamicObstacleTracker tracker(sp.tracker);
  Rng rng = Rng(options.seed).fork(kPlannerRngStream);
  ComputeCharger charger(sp.compute);
  const CameraModel& camera = sim.camera().model();

  PlanningContext context;
  context.map = &map;
  context.esdf = planner_esdf;
  context.collision = &collision;
  context.obstacles = &tracker;
  context.clock = &sim.clock();
  context.log = options.log;
  context.bounds = scenario.bounds;
  context.robot = scenario.robot;
  context.sensor = camera.params();
  CoverageTracker coverage(sim.groundTruth().observableSet(scenario.start.position_m));
  if (specs.draws_random) context.rng = &rng;
  // The seed reaches a run only through the planner's Rng and the camera noise.
  ex.seed_independent =
      deterministic && !specs.draws_random && camera.params().noise_stddev_m == 0.0;
  // Only a planner that declares it sees the truth (the Oracle, a reference bound).
  if (specs.reads_ground_truth) {
    context.truth_grid = &sim.groundTruth().grid();
    context.truth_observable = &coverage.observable();
  }
  planner->setup(context);

  rec.observable_voxels = coverage.size();
  rec.observable_area_m2 = observableArea_m2(coverage.observable());
  rec.t_min_s = lowerBoundTime_s(rec.observable_area_m2, sim.camera().model().range_m(),
                                 scenario.robot.max_speed_mps);
  Vehicle& vehicle = sim.vehicle();
  const Vec3 robot_half_m = 0.5 * scenario.robot.size_m;
  const std::vector<Walker>& walkers = sim.walkers();

  // Per walker: the last frame time a confirmed track matched it, and that track's first sighting.
  std::vector<std::optional<double>> last_tracked_s(walkers.size());
  std::vector<std::optional<double>> track_first_seen_s(walkers.size());
  // Per walker (evaluation): the open sighting (in view while untracked) and when it was last seen.
  std::vector<std::optional<double>> sighting_since_s(walkers.size());
  std::vector<double> last_in_view_s(walkers.size(), -1.0);
  std::vector<int> walker_samples(walkers.size());
  std::vector<Aabb> walker_boxes(walkers.size());
  std::vector<int> confirmed_ids;  // ids of confirmed tracks already counted, sorted

  MapUpdate update;
  std::vector<std::uint8_t> dynamic_mask;
  auto processFrame = [&](DepthImage& frame) {
    // Evaluation only (simulator truth): how many sampled returns of the raw frame hit each walker.
    if (!walkers.empty()) {
      std::fill(walker_samples.begin(), walker_samples.end(), 0);
      for (std::size_t w = 0; w < walkers.size(); ++w)
        walker_boxes[w] = walkers[w].box().inflated(kSightingBoxMargin_m);
      const Isometry3 T_wc = camera.cameraToWorld(frame.body_pose);
      const int stride = std::max(1, camera.width() / kSightingSampleColumns);
      for (int v = stride / 2; v < camera.height(); v += stride) {
        for (int u = stride / 2; u < camera.width(); u += stride) {
          const float d = frame.at(u, v);
          if (!(d > 0.0f) || !std::isfinite(d)) continue;
          const Vec3 p = T_wc * (static_cast<double>(d) * camera.pixelRay(u, v));
          for (std::size_t w = 0; w < walkers.size(); ++w) {
            if (walker_boxes[w].contains(p)) ++walker_samples[w];
          }
        }
      }
    }
    CpuStopwatch sw;
    tracker.update(frame, camera, map, dynamic_mask);
    ex.tracker_cpu_s += sw.elapsed_s();
    // Returns from moving obstacles are left out of the map, so people leave no occupied trails.
    for (std::size_t i = 0; i < dynamic_mask.size() && i < frame.depth_m.size(); ++i) {
      if (dynamic_mask[i] != 0) frame.depth_m[i] = std::numeric_limits<float>::quiet_NaN();
    }
    sw.restart();
    map.integrate(frame, camera, update);
    ex.integrate_cpu_s += sw.elapsed_s();
    planner->mapUpdated(update);
    if (planner_esdf != nullptr) {
      sw.restart();
      esdf.update(map, update);
      ex.esdf_cpu_s += sw.elapsed_s();
    }
    coverage.update(map, update);
    rec.coverage.push_back({sim.now_s(), coverage.coverage(), map.knownVolume_m3()});
    ++rec.frames;
    // Evaluation only (simulator truth): which walkers the tracker is following now.
    const double now = sim.now_s();
    for (std::size_t w = 0; w < walkers.size(); ++w) {
      const Aabb box = walkers[w].box();
      double best = std::numeric_limits<double>::infinity();
      bool tracked_now = false;
      for (const TrackedObstacle& o : tracker.obstacles()) {
        if (o.ghost) continue;
        const double d = distanceToBox(o.position_m, box);
        if (d <= kTrackMatchDistance_m && d < best) {
          best = d;
          last_tracked_s[w] = now;
          track_first_seen_s[w] = o.first_seen_s;
          tracked_now = true;
        }
      }
      // Sightings: from the first frame the walker is in view untracked until a track matches.
      const bool in_view = walker_samples[w] >= kSightingMinSamples;
      if (in_view) last_in_view_s[w] = now;
      if (sighting_since_s[w] && tracked_now) {
        ex.detection_delay_s.push_back(now - *sighting_since_s[w]);
        sighting_since_s[w].reset();
      } else if (sighting_since_s[w] && now - last_in_view_s[w] > kSightingEnd_s + kTimeEps) {
        ++ex.missed_sightings;
        sighting_since_s[w].reset();
      } else if (!sighting_since_s[w] && in_view && !tracked_now) {
        sighting_since_s[w] = now;
      }
    }
    // Tracks confirmed for the first time: false detections if no walker is near (truth).
    for (const TrackedObstacle& o : tracker.obstacles()) {
      if (o.ghost) continue;
      const auto it = std::lower_bound(confirmed_ids.begin(), confirmed_ids.end(), o.id);
      if (it != confirmed_ids.end() && *it == o.id) continue;
      confirmed_ids.insert(it, o.id);
      double nearest = std::numeric_limits<double>::infinity();
      for (const Walker& walker : walkers) {
        nearest = std::min(nearest, distanceToBox(o.position_m, walker.box()));
      }
      const bool false_detection = nearest > kTrackMatchDistance_m;
      if (false_detection) ++ex.false_confirmed_tracks;
      char buf[256];
      std::snprintf(buf, sizeof(buf),
                    "tracker: track %d confirmed at t=%.2f s, (%.2f, %.2f, %.2f) m, half extent "
                    "(%.2f, %.2f, %.2f) m, speed %.2f m/s, first seen %.2f s, %d observations%s",
                    o.id, now, o.position_m.x(), o.position_m.y(), o.position_m.z(),
                    o.half_extent_m.x(), o.half_extent_m.y(), o.half_extent_m.z(),
                    o.velocity_mps.norm(), o.first_seen_s, o.observations,
                    false_detection ? " (no walker within 1 m: false detection)" : "");
      options.log.debug(buf);
    }
    ex.confirmed_tracks = tracker.confirmedTrackCount();
    ex.ghosts = tracker.ghostCount();
  };

  struct Pending {
    PlanningResult result;
    double apply_at_s = 0.0;
    bool replan = false;
    bool blocked = false;  // asked because the map now blocks the trajectory being flown
  };
  std::optional<Pending> pending;
  Trajectory current;  // the trajectory being flown, when flying_trajectory
  bool flying_trajectory = false;
  std::optional<double> threat_first_s;  // first frame of the threat being answered
  int failed_plans = 0;                  // consecutive failures (see SessionParams)
  double next_plan_s = 0.0;              // no plan before this time (waiting for people to pass)
  // How long to hover before asking again when moving obstacles cut every path off [s].
  constexpr double kObstacleWait_s = 0.5;
  std::int64_t known_at_failure = -1;  // map.knownCount() at the last failure

  // The vehicle's state now, and the trajectory it is flying (if any).
  auto requestNow = [&]() {
    PlanningRequest request;
    request.current = vehicle.pose();
    request.velocity_mps = vehicle.velocity_mps();
    request.time_s = sim.now_s();
    request.current_trajectory = flying_trajectory && !vehicle.idle() ? &current : nullptr;
    return request;
  };

  auto callPlanner = [&](bool replan, bool blocked = false) {
    PlanningRequest request = requestNow();
    request.replan = replan;
    const TerminationCondition stop =
        deterministic ? TerminationCondition()
                      : TerminationCondition::cpuBudget(sp.session.plan_budget_s);
    const double cpu0 = threadCpuTime_s();
    PlanningResult r = planner->plan(request, stop);
    const double cpu_s = threadCpuTime_s() - cpu0;
    const double charged_s = charger.charge(cpu_s);
    // A replan answered with a full iteration is counted, and timed, as a plan.
    const bool answered_as_replan = replan && !r.full_iteration;
    ex.plan_calls.push_back(
        {sim.now_s(), answered_as_replan, toString(r.status), cpu_s, charged_s, r.stats});
    ++(answered_as_replan ? ex.replans : ex.iterations);
    for (const auto& [name, value] : r.stats) ex.planner_stats[name].push_back(value);
    if (r.status == PlanningStatus::kComplete) {
      options.log.info("planner: exploration complete (" + r.message + ")");
    } else if (r.status == PlanningStatus::kTrajectory) {
      std::string w = std::string(replan ? "replan" : "plan") + ": trajectory through";
      char buf[64];
      for (const Pose& p : r.trajectory.waypoints) {
        std::snprintf(buf, sizeof buf, " (%.2f, %.2f, %.2f)", p.position_m.x(), p.position_m.y(),
                      p.position_m.z());
        w += buf;
      }
      options.log.debug(w);
    } else {
      options.log.debug(std::string(replan ? "replan: " : "plan: ") + toString(r.status) +
                        (r.message.empty() ? "" : " (" + r.message + ")"));
    }
    pending = Pending{std::move(r), sim.now_s() + charged_s, replan, blocked};
  };

  // The in-flight completion check: a kComplete answer is applied, like a plan's, once the
  // compute it took has been charged; any other answer is dropped (the vehicle flies on).
  double next_check_s = 0.0;
  auto checkComplete = [&]() {
    const double period = sp.session.complete_check_period_s;
    if (period <= 0.0 || !flying_trajectory || vehicle.idle() || pending) return;
    const double now = sim.now_s();
    if (now + kTimeEps < next_check_s) return;
    next_check_s = now + period;
    const double cpu0 = threadCpuTime_s();
    PlanningResult r = planner->checkComplete(requestNow());
    const double cpu_s = threadCpuTime_s() - cpu0;
    const double charged_s = charger.charge(cpu_s);
    ex.complete_checks.push_back({now, false, toString(r.status), cpu_s, charged_s, r.stats});
    if (r.status != PlanningStatus::kComplete) return;
    options.log.info("planner: exploration complete (" + r.message + ")");
    pending = Pending{std::move(r), now + charged_s, false, false};
  };

  auto fly = [&](const Trajectory& t) {
    std::vector<Pose> waypoints = t.waypoints;
    // Planned from where the vehicle was when the computation started; if it has moved on since
    // (a replan computed in flight), it flies on from where it is.
    if (waypoints.size() >= 2 &&
        (waypoints.front().position_m - vehicle.pose().position_m).norm() > kStartTolerance_m) {
      waypoints.erase(waypoints.begin());
    }
    vehicle.setTrajectory(std::move(waypoints));
    current = t;
    flying_trajectory = true;
  };

  auto recordThreatAnswered = [&]() {
    if (threat_first_s) ex.replan_latency_s.push_back(sim.now_s() - *threat_first_s);
    threat_first_s.reset();
  };

  // Applies a finished computation; returns true when the run is over.
  auto apply = [&](Pending& p) -> bool {
    const PlanningStatus status = p.result.status;
    if (p.replan) {
      if (status == PlanningStatus::kTrajectory && !p.result.trajectory.empty()) {
        fly(p.result.trajectory);
        recordThreatAnswered();
      } else if (status == PlanningStatus::kNoSafePath || p.blocked) {
        // Hover: the next frame checks the threat again. A trajectory the map now blocks is
        // not flown on whatever the answer; once the vehicle is at rest the planner plans anew.
        vehicle.stop();
        flying_trajectory = false;
        recordThreatAnswered();
      }
      return false;  // any other answer: keep going, the next frame decides again
    }
    if (status == PlanningStatus::kTrajectory && !p.result.trajectory.empty()) {
      fly(p.result.trajectory);
      failed_plans = 0;
      return false;
    }
    if (status == PlanningStatus::kComplete) {
      rec.status = "complete";
      ex.exploration_time_s = sim.now_s();
      return true;
    }
    if (status == PlanningStatus::kNoSafePath && !tracker.obstacles().empty()) {
      // Cut off by moving obstacles: hover and ask again shortly. Not a failure: people pass.
      vehicle.stop();
      flying_trajectory = false;
      next_plan_s = sim.now_s() + kObstacleWait_s;
      return false;
    }
    // A failure (or an empty trajectory): look around to see more, then plan again.
    vehicle.commandYawScan(2.0 * std::numbers::pi);
    flying_trajectory = false;
    const bool grew =
        known_at_failure < 0 || map.knownCount() - known_at_failure >= sp.session.min_growth_voxels;
    failed_plans = grew ? 1 : failed_plans + 1;
    known_at_failure = map.knownCount();
    if (failed_plans >= sp.session.max_failed_plans) {
      rec.status = "stuck";
      return true;
    }
    return false;
  };

  auto applyIfDue = [&]() -> bool {
    if (!pending || sim.now_s() + kTimeEps < pending->apply_at_s) return false;
    Pending p = std::move(*pending);
    pending.reset();
    return apply(p);
  };

  // The threat check: the vehicle's planned motion (or its hover position) against the tracks.
  auto threatened = [&]() {
    if (!specs.handles_dynamic_obstacles || tracker.obstacles().empty()) return false;
    const double now = sim.now_s();
    const auto robot_at = [&](double t_s) -> Vec3 {
      if (vehicle.idle()) return vehicle.pose().position_m;
      return vehicle.profile().sample(vehicle.profileTime_s() + t_s - now).position_m;
    };
    const Threat threat = findThreat(tracker, robot_at, now, robot_half_m, sp.threat);
    if (threat.threatened) {
      char buf[160];
      std::snprintf(buf, sizeof(buf),
                    "t %.2f s: obstacle %d threatens the vehicle at (%.2f, %.2f, %.2f) in %.2f s",
                    now, threat.obstacle_id, threat.robot_position_m.x(),
                    threat.robot_position_m.y(), threat.robot_position_m.z(), threat.time_s - now);
      options.log.debug(buf);
    }
    return threat.threatened;
  };

  // The static re-check: surfaces seen in flight (a wall first seen edge-on, the far side of a
  // door) can block the trajectory being flown, which was planned on an older map. Every frame
  // the next kBlockHorizon_s of the flown profile is sampled (at most 5 cm apart) against the bare
  // robot box; a block farther ahead may still clear (a person's returns) and is looked at again
  // as it comes nearer. The robot's own surroundings are skipped if the robot itself does not fit
  // there (its voxels may not be known free yet).
  auto blocked = [&]() {
    if (!sp.session.recheck_static || !flying_trajectory || vehicle.idle()) return false;
    ProfileCheckOptions window;
    window.from_s = vehicle.profileTime_s();
    window.horizon_s = kBlockHorizon_s;
    window.skip_near_start_m = kBlockedSkip_m;
    const std::optional<ProfileExit> exit =
        firstProfileExit(bare_collision, vehicle.profile(), vehicle.pose().position_m,
                         scenario.robot.max_speed_mps, window);
    if (!exit) return false;
    char buf[160];
    std::snprintf(buf, sizeof(buf),
                  "t %.2f s: the map now blocks the trajectory at (%.2f, %.2f, %.2f), %.2f s ahead",
                  sim.now_s(), exit->position_m.x(), exit->position_m.y(), exit->position_m.z(),
                  exit->time_s - window.from_s);
    options.log.debug(buf);
    ++ex.blocked_trajectories;
    return true;
  };

  DepthImage first = sim.captureNow();
  processFrame(first);
  bool new_frame = true;
  if (sp.session.start_scan) vehicle.commandYawScan(2.0 * std::numbers::pi);

  rec.status = "time_limit";
  // The stall watch: where and when the vehicle last moved off or the map last grew.
  Vec3 stall_anchor_m = vehicle.pose().position_m;
  double stall_anchor_s = sim.now_s();
  std::int64_t stall_anchor_known = map.knownCount();
  auto stalled = [&]() {
    if (sp.session.stall_time_s <= 0.0) return false;
    const double t = sim.now_s();
    const Vec3 p = vehicle.pose().position_m;
    const auto growth = static_cast<double>(map.knownCount() - stall_anchor_known);
    if ((p - stall_anchor_m).norm() > sp.session.stall_radius_m ||
        growth > sp.session.stall_growth * static_cast<double>(stall_anchor_known)) {
      stall_anchor_m = p;
      stall_anchor_s = t;
      stall_anchor_known = map.knownCount();
      return false;
    }
    if (t - stall_anchor_s + kTimeEps < sp.session.stall_time_s) return false;
    char buf[160];
    std::snprintf(
        buf, sizeof(buf),
        "t %.2f s: stalled: within %.2f m of (%.2f, %.2f, %.2f) since %.2f s with the map "
        "grown by %.0f voxels",
        t, sp.session.stall_radius_m, stall_anchor_m.x(), stall_anchor_m.y(), stall_anchor_m.z(),
        stall_anchor_s, growth);
    options.log.info(buf);
    return true;
  };
  std::size_t events_seen = 0;
  double next_sample_s = 0.0;
  double next_progress_s = 0.0;
  PlannerData progress_data;
  while (true) {
    const double t = sim.now_s();
    if (t + kTimeEps >= next_sample_s) {
      rec.trajectory.push_back({t, vehicle.pose(), vehicle.velocity_mps()});
      next_sample_s += sp.session.sample_period_s;
    }
    if (options.progress && t + kTimeEps >= next_progress_s) {
      planner->plannerData(progress_data);
      options.progress({t, coverage.coverage(), progress_data.nodes.size(), ex.iterations,
                        ex.replans, sim.safety().static_collisions,
                        sim.safety().dynamic_collisions});
      next_progress_s += options.progress_period_s;
    }
    if (t + kTimeEps >= options.max_time_s) break;
    if (applyIfDue()) break;
    if (!pending && new_frame) {
      if (threatened()) {
        if (!threat_first_s) threat_first_s = t;
        callPlanner(true);
        if (applyIfDue()) break;
      } else {
        threat_first_s.reset();
        if (blocked()) {
          callPlanner(true, true);
          if (applyIfDue()) break;
        }
      }
    }
    if (new_frame) {
      checkComplete();
      if (applyIfDue()) break;
      if (stalled()) {
        rec.status = "stuck";
        break;
      }
    }
    new_frame = false;
    if (!pending && vehicle.idle() && t + kTimeEps >= next_plan_s) {
      flying_trajectory = false;
      callPlanner(false);
      if (applyIfDue()) break;
    }

    std::optional<DepthImage> frame = sim.tick();
    const auto& events = sim.safety().collision_events;
    for (; events_seen < events.size(); ++events_seen) {
      const SafetyRecord::Event& e = events[events_seen];
      if (!e.dynamic || e.walker < 0 || e.walker >= static_cast<int>(walkers.size())) continue;
      const auto w = static_cast<std::size_t>(e.walker);
      DynamicCollisionCause cause;
      cause.time_s = e.time_s;
      cause.walker = e.walker;
      cause.walker_name = walkers[w].spec().name;
      cause.robot_position_m = e.robot_position_m;
      cause.walker_position_m = walkers[w].position_m();
      cause.tracked_before =
          last_tracked_s[w] && e.time_s - *last_tracked_s[w] <= kTrackedBeforeWindow_s + kTimeEps;
      cause.first_seen_s = track_first_seen_s[w];
      cause.last_tracked_s = last_tracked_s[w];
      if (last_in_view_s[w] >= 0.0) cause.last_in_view_s = last_in_view_s[w];
      ex.dynamic_collision_causes.push_back(cause);
    }
    if (frame) {
      processFrame(*frame);
      new_frame = true;
    }
  }

  rec.duration_s = sim.now_s();
  rec.trajectory.push_back({sim.now_s(), vehicle.pose(), vehicle.velocity_mps()});
  rec.path_length_m = vehicle.distanceTravelled_m();
  rec.safety = sim.safety();
  planner->plannerData(result.planner_data);

  result.effective_params = toParamSet(sp);
  const ParamSet planner_params = planner->effectiveParams();
  for (const std::string& key : planner_params.keys()) {
    result.effective_params.set(options.planner + "." + key, planner_params.peek(key).value_or(""),
                                "effective");
  }
  // The planner holds views of the checker, tracker and clock: it goes before they do.
  planner.reset();
  ex.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

void writeExploreOutputs(const ExploreResult& result, const std::filesystem::path& dir) {
  writeExploreRunOutputs(result.record, *result.map, result.planner_data,
                         paramSetToJson(result.effective_params), dir);
}

}  // namespace dep
