// The closed exploration loop with scripted planners: run statuses, compute charging, determinism,
// coverage, threat-triggered replanning, parameter errors and the metrics it records.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dep/core/config_error.h"
#include "dep/io/params_file.h"
#include "dep/io/scenario_loader.h"
#include "dep/planning/exploration_planner.h"
#include "dep/session/explore_session.h"
#include "dep/session/outputs.h"

namespace dep {
namespace {

// A closed 6 x 4 x 2.6 m room; `walkers` is appended as the scenario's walkers section.
Scenario room(const std::string& walkers = "", const std::string& start = "[-2, 0, 1]") {
  const std::string yaml = R"(
name: explore_room
bounds: {min: [-3, -2, 0], max: [3, 2, 2.6]}
start: {position: )" + start +
                           R"(, yaw_deg: 0}
geometry:
  - box: {size: [6.4, 4.4, 0.1], pose: {position: [0, 0, -0.05]}}
  - box: {size: [6.4, 4.4, 0.1], pose: {position: [0, 0, 2.65]}}
  - box: {size: [0.1, 4.4, 2.7], pose: {position: [-3.05, 0, 1.3]}}
  - box: {size: [0.1, 4.4, 2.7], pose: {position: [3.05, 0, 1.3]}}
  - box: {size: [6.4, 0.1, 2.7], pose: {position: [0, -2.05, 1.3]}}
  - box: {size: [6.4, 0.1, 2.7], pose: {position: [0, 2.05, 1.3]}}
)" + walkers;
  return loadScenarioText(yaml, "test:explore_room", "", {});
}

// What the scripted planners were asked.
struct CallLog {
  struct Call {
    double time_s;
    bool replan;
    bool had_trajectory;
    Vec3 position_m;
  };
  std::vector<Call> calls;
  std::vector<Call> checks;  // in-flight completion checks
  [[nodiscard]] int replans() const {
    int n = 0;
    for (const Call& c : calls) n += c.replan ? 1 : 0;
    return n;
  }
};

// Flies to each goal in turn along a straight segment (the goals are chosen free in the test
// rooms), then reports completion. Replanning requests get `replan_answer` (an empty stop when it
// is kNoSafePath); with `skip_on_replan` the goal being flown to is given up too.
class GoalPlanner final : public ExplorationPlanner {
 public:
  GoalPlanner(std::vector<Vec3> goals, bool dynamic, PlanningStatus replan_answer,
              std::shared_ptr<CallLog> log)
      : goals_(std::move(goals)),
        dynamic_(dynamic),
        replan_answer_(replan_answer),
        log_(std::move(log)) {}
  [[nodiscard]] std::string name() const override { return "goals"; }
  void setup(const PlanningContext& context) override {
    ASSERT_NE(context.map, nullptr);
    ASSERT_NE(context.obstacles, nullptr);
    ASSERT_NE(context.rng, nullptr);
  }
  PlanningResult plan(const PlanningRequest& request, const TerminationCondition&) override {
    log_->calls.push_back({request.time_s, request.replan, request.current_trajectory != nullptr,
                           request.current.position_m});
    PlanningResult r;
    if (request.replan) {
      if (skip_on_replan && next_ < goals_.size()) ++next_;
      r.status = replan_answer_;
      r.full_iteration = replans_as_iterations;
      return r;
    }
    while (next_ < goals_.size() &&
           (goals_[next_] - request.current.position_m).norm() < kReached_m) {
      ++next_;
    }
    if (next_ == goals_.size()) {
      r.status = PlanningStatus::kComplete;
      return r;
    }
    const Vec3 d = goals_[next_] - request.current.position_m;
    r.status = PlanningStatus::kTrajectory;
    r.trajectory.waypoints = {request.current, Pose{goals_[next_], std::atan2(d.y(), d.x())}};
    r.stats = {{"opt_time_ratio", 0.5 + 0.25 * static_cast<double>(next_)},
               {"goal_index", static_cast<double>(next_)}};
    return r;
  }
  // Complete from complete_after_s on (never by default).
  PlanningResult checkComplete(const PlanningRequest& request) override {
    log_->checks.push_back({request.time_s, request.replan, request.current_trajectory != nullptr,
                            request.current.position_m});
    PlanningResult r;
    r.stats = {{"check_index", static_cast<double>(log_->checks.size())}};
    if (request.time_s >= complete_after_s) r.status = PlanningStatus::kComplete;
    return r;
  }
  void clear() override { next_ = 0; }
  void plannerData(PlannerData& data) const override {
    data = {};
    for (const Vec3& g : goals_) data.nodes.push_back({g, 1.0});
  }
  [[nodiscard]] PlannerSpecs specs() const override {
    PlannerSpecs s;
    s.handles_dynamic_obstacles = dynamic_;
    return s;
  }
  [[nodiscard]] ParamSet effectiveParams() const override {
    ParamSet p;
    p.set("goal_count", std::to_string(goals_.size()));
    return p;
  }
  bool skip_on_replan = false;
  bool replans_as_iterations = false;  // answers replans with PlanningResult::full_iteration
  double complete_after_s = std::numeric_limits<double>::infinity();

 private:
  static constexpr double kReached_m = 0.15;
  std::vector<Vec3> goals_;
  bool dynamic_;
  PlanningStatus replan_answer_;
  std::shared_ptr<CallLog> log_;
  std::size_t next_ = 0;
};

// Never finds anything to do.
class NoProgressPlanner final : public ExplorationPlanner {
 public:
  explicit NoProgressPlanner(std::shared_ptr<CallLog> log) : log_(std::move(log)) {}
  [[nodiscard]] std::string name() const override { return "no_progress"; }
  void setup(const PlanningContext&) override {}
  PlanningResult plan(const PlanningRequest& request, const TerminationCondition&) override {
    log_->calls.push_back({request.time_s, request.replan, false, request.current.position_m});
    return {};
  }
  void clear() override {}
  void plannerData(PlannerData& data) const override { data = {}; }
  [[nodiscard]] PlannerSpecs specs() const override { return {}; }

 private:
  std::shared_ptr<CallLog> log_;
};

// Flies 0.3 m to and fro along x forever: always a plan, never anything new to see.
class DitherPlanner final : public ExplorationPlanner {
 public:
  explicit DitherPlanner(std::shared_ptr<CallLog> log) : log_(std::move(log)) {}
  [[nodiscard]] std::string name() const override { return "dither"; }
  void setup(const PlanningContext&) override {}
  PlanningResult plan(const PlanningRequest& request, const TerminationCondition&) override {
    log_->calls.push_back({request.time_s, request.replan, false, request.current.position_m});
    PlanningResult r;
    r.status = PlanningStatus::kTrajectory;
    const double step = (log_->calls.size() % 2 == 1) ? 0.3 : -0.3;
    Pose goal = request.current;
    goal.position_m.x() += step;
    r.trajectory.waypoints = {request.current, goal};
    return r;
  }
  void clear() override {}
  void plannerData(PlannerData& data) const override { data = {}; }
  [[nodiscard]] PlannerSpecs specs() const override { return {}; }

 private:
  std::shared_ptr<CallLog> log_;
};

struct Fixture {
  std::vector<Vec3> goals{{2, 0, 1}, {2, 1.2, 1}, {-2, 1.2, 1}};
  bool dynamic = true;
  PlanningStatus replan_answer = PlanningStatus::kNoSafePath;
  bool skip_on_replan = false;
  bool replans_as_iterations = false;
  double complete_after_s = std::numeric_limits<double>::infinity();
  std::shared_ptr<CallLog> log = std::make_shared<CallLog>();
  PlannerRegistry registry;

  Fixture() {
    registry.add("goals", "scripted goals", [this](const ParamSet& params) {
      params.requireAllUsed("goals");
      auto p = std::make_unique<GoalPlanner>(goals, dynamic, replan_answer, log);
      p->skip_on_replan = skip_on_replan;
      p->replans_as_iterations = replans_as_iterations;
      p->complete_after_s = complete_after_s;
      return p;
    });
    registry.add("no_progress", "never progresses", [this](const ParamSet& params) {
      params.requireAllUsed("no_progress");
      return std::make_unique<NoProgressPlanner>(log);
    });
    registry.add("dither", "flies to and fro in place", [this](const ParamSet& params) {
      params.requireAllUsed("dither");
      return std::make_unique<DitherPlanner>(log);
    });
  }
};

ExploreOptions options(const std::string& planner, double max_time_s = 200.0) {
  ExploreOptions o;
  o.planner = planner;
  o.seed = 7;
  o.max_time_s = max_time_s;
  o.deterministic = true;
  return o;
}

std::string errorOf(const Scenario& sc, const PlannerRegistry& reg, const ExploreOptions& o) {
  try {
    (void)runExploration(sc, reg, o);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ExploreSession, CompletesAfterTheScriptedGoalsAndCoverageGrows) {
  Fixture f;
  const Scenario sc = room();
  const ExploreResult r = runExploration(sc, f.registry, options("goals"));
  const RunRecord& rec = r.record;
  ASSERT_TRUE(rec.explore.has_value());
  EXPECT_EQ(rec.status, "complete");
  EXPECT_EQ(rec.mode, "explore");
  EXPECT_EQ(rec.planner, "goals");
  ASSERT_TRUE(rec.explore->exploration_time_s.has_value());
  EXPECT_DOUBLE_EQ(*rec.explore->exploration_time_s, rec.duration_s);
  // One call per goal plus the one that reports completion; no walkers, so no replans.
  EXPECT_EQ(rec.explore->iterations, 4);
  EXPECT_EQ(rec.explore->replans, 0);
  ASSERT_EQ(f.log->calls.size(), 4u);
  // The first plan comes after the 360 deg start scan (2 pi / 0.8 rad/s > 7.8 s).
  EXPECT_GT(f.log->calls.front().time_s, 2.0 * M_PI / sc.robot.max_yaw_rate_radps);
  // The legs are 4 + 1.2 + 4 m long; the vehicle ends on the last goal.
  EXPECT_NEAR(rec.path_length_m, 9.2, 0.1);
  EXPECT_NEAR((rec.trajectory.back().pose.position_m - f.goals.back()).norm(), 0.0, 0.05);
  // Coverage never decreases and grows well beyond what the start frame saw.
  ASSERT_GT(rec.coverage.size(), 10u);
  for (std::size_t i = 1; i < rec.coverage.size(); ++i) {
    EXPECT_GE(rec.coverage[i].coverage, rec.coverage[i - 1].coverage) << i;
  }
  EXPECT_GT(rec.finalCoverage(), rec.coverage.front().coverage + 0.2);
  EXPECT_GT(rec.finalCoverage(), 0.7);
  EXPECT_EQ(rec.safety.static_collisions, 0);
  // Planner stats: per-call values by name; their means.
  EXPECT_EQ(rec.explore->planner_stats.at("goal_index").size(), 3u);
  EXPECT_DOUBLE_EQ(*rec.explore->statMean("opt_time_ratio"), 0.75);
  EXPECT_FALSE(rec.explore->statMean("opt_length_ratio").has_value());
  // Effective params: session groups with defaults, and the planner's under its name.
  EXPECT_EQ(r.effective_params.peek("session.plan_budget_s").value_or(""), "2");
  EXPECT_EQ(r.effective_params.peek("compute.mode").value_or(""), "deterministic");
  EXPECT_EQ(r.effective_params.peek("goals.goal_count").value_or(""), "3");
  EXPECT_TRUE(r.effective_params.has("tracker.gate_m"));
  EXPECT_EQ(r.planner_data.nodes.size(), 3u);
}

TEST(ExploreSession, TheInFlightCompletionCheckEndsTheRunMidTrip) {
  // The scripted planner says it is complete from t = 9 s on when asked in flight. The start
  // scan takes 7.9 s and the first 4 m leg several seconds more, so the run ends during it.
  Fixture f;
  f.complete_after_s = 9.0;
  ExploreOptions o = options("goals");
  o.params.set("session.complete_check_period_s", "1.5");
  const ExploreResult r = runExploration(room(), f.registry, o);
  const RunRecord& rec = r.record;
  EXPECT_EQ(rec.status, "complete");
  ASSERT_TRUE(rec.explore->exploration_time_s.has_value());
  // Asked at the latest one period after 9 s; applied once the fixed 0.05 s charge has passed.
  EXPECT_GE(*rec.explore->exploration_time_s, 9.0);
  EXPECT_LE(*rec.explore->exploration_time_s, 9.0 + 1.5 + 0.05 + 0.1);
  EXPECT_EQ(rec.explore->iterations, 1);  // the first leg's plan only
  EXPECT_GT((rec.trajectory.back().pose.position_m - f.goals.front()).norm(), 0.3);
  // Checks only in flight (with the trajectory flown), a period apart at least.
  ASSERT_GE(f.log->checks.size(), 2u);
  EXPECT_GT(f.log->checks.front().time_s, f.log->calls.front().time_s);
  for (std::size_t i = 0; i < f.log->checks.size(); ++i) {
    EXPECT_TRUE(f.log->checks[i].had_trajectory) << i;
    EXPECT_FALSE(f.log->checks[i].replan) << i;
    if (i > 0) {
      EXPECT_GE(f.log->checks[i].time_s - f.log->checks[i - 1].time_s, 1.5 - 1e-9);
    }
  }
  ASSERT_EQ(rec.explore->complete_checks.size(), f.log->checks.size());
  EXPECT_EQ(rec.explore->complete_checks.back().status, "complete");
  EXPECT_EQ(rec.explore->complete_checks.front().status, "no_progress");
  EXPECT_DOUBLE_EQ(rec.explore->complete_checks.back().charged_s, 0.05);
  const auto j = nlohmann::json::parse(metricsJson(rec, "{}"));
  EXPECT_EQ(j["complete_check_time_ms"]["count"], f.log->checks.size());
  const auto t = nlohmann::json::parse(timingJson(rec));
  ASSERT_EQ(t["complete_checks"].size(), f.log->checks.size());
  EXPECT_EQ(t["complete_checks"][0]["stats"]["check_index"], 1);

  // With the check off the planner is never asked, and the run ends after the last goal.
  Fixture g;
  g.complete_after_s = 9.0;
  o.params.set("session.complete_check_period_s", "0");
  const ExploreResult s = runExploration(room(), g.registry, o);
  EXPECT_TRUE(g.log->checks.empty());
  EXPECT_EQ(s.record.status, "complete");
  EXPECT_EQ(s.record.explore->iterations, 4);
  EXPECT_GT(*s.record.explore->exploration_time_s, *rec.explore->exploration_time_s + 5.0);
}

TEST(ExploreSession, StopsAtTheTimeLimit) {
  Fixture f;
  const ExploreResult r = runExploration(room(), f.registry, options("goals", 5.0));
  EXPECT_EQ(r.record.status, "time_limit");
  EXPECT_NEAR(r.record.duration_s, 5.0, 0.021);
  EXPECT_FALSE(r.record.explore->exploration_time_s.has_value());
  EXPECT_EQ(r.record.explore->iterations, 0);  // still scanning
}

TEST(ExploreSession, IsStuckAfterRepeatedFailuresWithoutMapGrowth) {
  Fixture f;
  ExploreOptions o = options("no_progress");
  o.params.set("session.max_failed_plans", "4");
  const ExploreResult r = runExploration(room(), f.registry, o);
  EXPECT_EQ(r.record.status, "stuck");
  EXPECT_FALSE(r.record.explore->exploration_time_s.has_value());
  // Every failure is followed by a 360 deg scan that sees nothing new (noise-free sensor, same
  // spot), so the run ends at the 4th failed call.
  EXPECT_EQ(r.record.explore->iterations, 4);
  ASSERT_EQ(f.log->calls.size(), 4u);
  for (std::size_t i = 1; i < f.log->calls.size(); ++i) {
    EXPECT_GT(f.log->calls[i].time_s - f.log->calls[i - 1].time_s, 7.8);
  }
  EXPECT_EQ(r.record.explore->plan_calls.back().status, "no_progress");
}

TEST(ExploreSession, IsStuckWhenTheVehicleStaysInPlaceWithoutMapGrowth) {
  // Every plan succeeds, but the vehicle never leaves a 0.3 m stretch and, after its start scan,
  // sees nothing new: the stall watch ends the run stall_time_s after the map last grew.
  Fixture f;
  ExploreOptions o = options("dither", 200.0);
  o.params.set("session.stall_time_s", "30");
  const ExploreResult r = runExploration(room(), f.registry, o);
  EXPECT_EQ(r.record.status, "stuck");
  EXPECT_FALSE(r.record.explore->exploration_time_s.has_value());
  EXPECT_GT(r.record.duration_s, 30.0);
  EXPECT_LT(r.record.duration_s, 30.0 + 12.0);  // the start scan takes about 8 s
  EXPECT_GT(f.log->calls.size(), 10u);          // it kept planning until then

  // With no growth allowed at all the dither, which sees nothing new, still stalls.
  Fixture none;
  ExploreOptions z = o;
  z.params.set("session.stall_growth", "0");
  EXPECT_EQ(runExploration(room(), none.registry, z).record.status, "stuck");

  // A wider radius than the dither still counts as in place; a narrower one does not.
  Fixture narrow;
  o.params.set("session.stall_radius_m", "0.1");
  const ExploreResult n = runExploration(room(), narrow.registry, o);
  EXPECT_EQ(n.record.status, "time_limit");

  // Off: the run goes on to the time limit.
  Fixture off;
  o = options("dither", 100.0);
  o.params.set("session.stall_time_s", "0");
  const ExploreResult t = runExploration(room(), off.registry, o);
  EXPECT_EQ(t.record.status, "time_limit");
  EXPECT_NEAR(t.record.duration_s, 100.0, 0.021);
}

// The first motion of the vehicle after the first plan at t = 0 (no start scan).
double firstMotion_s(const RunRecord& rec) {
  const Vec3 p0 = rec.trajectory.front().pose.position_m;
  for (const TrajectorySample& s : rec.trajectory) {
    if ((s.pose.position_m - p0).norm() > 1e-9) return s.time_s;
  }
  return -1.0;
}

TEST(ExploreSession, DeterministicChargingDelaysTheCommandByFixedS) {
  std::vector<double> first;
  for (const char* fixed : {"0.5", "2"}) {
    Fixture f;
    ExploreOptions o = options("goals", 6.0);
    o.params.set("session.start_scan", "false");
    o.params.set("session.sample_period_s", "0.02");
    o.params.set("compute.fixed_s", fixed);
    const ExploreResult r = runExploration(room(), f.registry, o);
    ASSERT_FALSE(r.record.explore->plan_calls.empty());
    const PlanCallRecord& c = r.record.explore->plan_calls.front();
    EXPECT_DOUBLE_EQ(c.time_s, 0.0);
    EXPECT_DOUBLE_EQ(c.charged_s, std::stod(fixed));
    first.push_back(firstMotion_s(r.record));
    // The vehicle hovers until the charged time has passed, then moves within a physics step.
    EXPECT_GT(first.back(), std::stod(fixed) - 1e-9) << fixed;
    EXPECT_LE(first.back(), std::stod(fixed) + 0.02 + 1e-9) << fixed;
  }
  EXPECT_NEAR(first[1] - first[0], 1.5, 0.021);
}

const char* kCrossingWalker = R"(
walkers:
  - name: p1
    waypoints: [[0, -1.6], [0, 1.6]]
    speed_mps: 0.5
)";

TEST(ExploreSession, DeterministicRunsGiveIdenticalMetrics) {
  std::vector<std::string> texts;
  std::vector<std::string> trajectories;
  for (int run = 0; run < 2; ++run) {
    Fixture f;
    const ExploreResult r =
        runExploration(room(kCrossingWalker), f.registry, options("goals", 40.0));
    texts.push_back(metricsJson(r.record, paramSetToJson(r.effective_params)));
    trajectories.push_back(trajectoryCsv(r.record) + coverageCsv(r.record));
  }
  EXPECT_EQ(texts[0], texts[1]);
  EXPECT_EQ(trajectories[0], trajectories[1]);
  // Measured figures are left out in deterministic mode.
  const auto j = nlohmann::json::parse(texts[0]);
  EXPECT_EQ(j["compute_mode"], "deterministic");
  EXPECT_TRUE(j["compute_time_s"].is_null());
  EXPECT_TRUE(j["plan_time_ms"]["median"].is_null());
  EXPECT_TRUE(j["replan_latency_s"]["max"].is_null());
}

// Records what the session gave it, then reports completion.
class ProbePlanner final : public ExplorationPlanner {
 public:
  struct Seen {
    bool esdf = false;
    bool rng = false;
    double pillar_distance_m = -1.0;  // the ESDF's distance 0.5 m from the pillar, at plan time
  };
  ProbePlanner(PlannerSpecs specs, std::shared_ptr<Seen> seen)
      : specs_(specs), seen_(std::move(seen)) {}
  [[nodiscard]] std::string name() const override { return "probe"; }
  void setup(const PlanningContext& context) override {
    context_ = context;
    seen_->esdf = context.esdf != nullptr;
    seen_->rng = context.rng != nullptr;
  }
  PlanningResult plan(const PlanningRequest&, const TerminationCondition&) override {
    if (context_.esdf != nullptr)
      seen_->pillar_distance_m = context_.esdf->distance(Vec3(-1, -0.3, 1));
    PlanningResult r;
    r.status = PlanningStatus::kComplete;
    r.stats = {{"setup_cpu_s", 1.5}, {"nodes", 3.0}};
    return r;
  }
  void clear() override {}
  void plannerData(PlannerData& data) const override { data = {}; }
  [[nodiscard]] PlannerSpecs specs() const override { return specs_; }

 private:
  PlannerSpecs specs_;
  std::shared_ptr<Seen> seen_;
  PlanningContext context_;
};

TEST(ExploreSession, APlannerGetsTheEsdfAndTheRngOnlyIfItDeclaresThem) {
  for (const bool uses : {false, true}) {
    auto seen = std::make_shared<ProbePlanner::Seen>();
    PlannerRegistry registry;
    registry.add("probe", "records its context", [&](const ParamSet&) {
      PlannerSpecs specs;
      specs.uses_esdf = uses;
      specs.draws_random = uses;
      return std::make_unique<ProbePlanner>(specs, seen);
    });
    // A pillar 1.4 m from the start, which the start scan sees (the room's walls lie outside its
    // bounds, so the ESDF sees no wall).
    const ExploreResult r =
        runExploration(room("  - box: {size: [0.4, 0.4, 2.6], pose: {position: [-1, -1, 1.3]}}\n"),
                       registry, options("probe"));
    EXPECT_EQ(seen->esdf, uses);
    EXPECT_EQ(seen->rng, uses);
    if (uses) {
      EXPECT_NEAR(seen->pillar_distance_m, 0.5, 0.25);
    }
    // Deterministic, nothing random, a noise-free camera: no seed can change the run.
    const auto j = nlohmann::json::parse(metricsJson(r.record, "{}"));
    EXPECT_EQ(j["seed_independent"].get<bool>(), !uses);
  }
}

TEST(ExploreSession, MeasuredPlannerStatisticsAreLeftOutInDeterministicMode) {
  for (const bool deterministic : {true, false}) {
    auto seen = std::make_shared<ProbePlanner::Seen>();
    PlannerRegistry registry;
    registry.add("probe", "records its context", [&](const ParamSet&) {
      return std::make_unique<ProbePlanner>(PlannerSpecs{}, seen);
    });
    ExploreOptions o = options("probe");
    o.deterministic = deterministic;
    const ExploreResult r = runExploration(room(), registry, o);
    const auto j = nlohmann::json::parse(metricsJson(r.record, "{}"));
    // A *_cpu_s statistic is a measured time; other statistics are kept.
    EXPECT_EQ(j["planner_stats"]["setup_cpu_s"].is_null(), deterministic);
    EXPECT_DOUBLE_EQ(j["planner_stats"]["nodes"].get<double>(), 3.0);
  }
}

TEST(ExploreSession, AWalkerCrossingThePathTriggersReplans) {
  Fixture f;
  f.goals = {{2, 0, 1}, {-2, 0, 1}, {2, 0, 1}, {-2, 0, 1}};
  const ExploreResult r =
      runExploration(room(kCrossingWalker), f.registry, options("goals", 120.0));
  EXPECT_GT(f.log->replans(), 0);
  EXPECT_EQ(r.record.explore->replans, f.log->replans());
  // Replans for a threat answered with a stop were commands: their latency was recorded. The
  // others were asked because the walker's returns in the map blocked the trajectory.
  EXPECT_EQ(r.record.explore->replan_latency_s.size() +
                static_cast<std::size_t>(r.record.explore->blocked_trajectories),
            static_cast<std::size_t>(f.log->replans()));
  for (double l : r.record.explore->replan_latency_s) {
    EXPECT_GE(l, 0.05 - 1e-9);  // at least the charged compute (compute.fixed_s default)
  }
  // A moving vehicle's replan request carries the trajectory it is flying.
  bool moving_replan = false;
  for (const auto& c : f.log->calls)
    moving_replan = moving_replan || (c.replan && c.had_trajectory);
  EXPECT_TRUE(moving_replan);

  // The same run with a planner that does not handle moving obstacles is never asked to replan
  // for a threat, only when the walker's returns in the map block its trajectory.
  Fixture g;
  g.goals = f.goals;
  g.dynamic = false;
  const ExploreResult s =
      runExploration(room(kCrossingWalker), g.registry, options("goals", 120.0));
  EXPECT_EQ(g.log->replans(), s.record.explore->blocked_trajectories);
  EXPECT_EQ(s.record.explore->replans, g.log->replans());
  EXPECT_TRUE(s.record.explore->replan_latency_s.empty());
}

TEST(ExploreSession, AReplanAnsweredWithAFullIterationCountsAsAnIteration) {
  // The crossing walker's run again, the planner answering every replan request with a full
  // iteration (as DEP does after explore_every_s): the session counts and times those calls as
  // iterations, so replan times stay those of the fast answers.
  Fixture f;
  f.goals = {{2, 0, 1}, {-2, 0, 1}, {2, 0, 1}, {-2, 0, 1}};
  f.replans_as_iterations = true;
  const ExploreResult r =
      runExploration(room(kCrossingWalker), f.registry, options("goals", 120.0));
  ASSERT_GT(f.log->replans(), 0);
  const ExploreRecord& e = *r.record.explore;
  EXPECT_EQ(e.replans, 0);
  EXPECT_EQ(e.iterations, static_cast<int>(f.log->calls.size()));
  EXPECT_EQ(e.plan_calls.size(), f.log->calls.size());
  for (const PlanCallRecord& c : e.plan_calls) EXPECT_FALSE(c.replan) << c.time_s;
}

TEST(ExploreSession, AWallSeenInFlightStopsTheTrajectoryThroughIt) {
  // A wall across the room 4.3 m from the start, beyond the camera's 4 m range during the start
  // scan. The scripted planner flies straight through it (it ignores the map); on a replan
  // request it gives that goal up and answers no_safe_path, then flies to a free goal.
  const std::string wall = "  - box: {size: [0.1, 2.4, 2.6], pose: {position: [1.65, 0, 1.3]}}\n";
  const Scenario sc = room(wall, "[-2.7, 0, 1]");
  const auto run = [&](bool recheck, Fixture& f) {
    f.goals = {{2.6, 0, 1}, {-2, 1.5, 1}};
    f.skip_on_replan = true;
    ExploreOptions o = options("goals", 80.0);
    o.params.set("session.recheck_static", recheck ? "true" : "false");
    return runExploration(sc, f.registry, o);
  };
  Fixture f;
  const ExploreResult r = run(true, f);
  EXPECT_EQ(r.record.status, "complete");
  EXPECT_EQ(r.record.safety.static_collisions, 0);
  EXPECT_GE(r.record.explore->blocked_trajectories, 1);
  ASSERT_GE(f.log->replans(), 1);
  // Asked while still well short of the wall (robot box front at x + 0.2).
  for (const auto& c : f.log->calls) {
    if (c.replan) {
      EXPECT_LT(c.position_m.x(), 1.6 - 0.2 - 0.3);
      break;
    }
  }
  EXPECT_NEAR((r.record.trajectory.back().pose.position_m - Vec3(-2, 1.5, 1)).norm(), 0.0, 0.05);

  // Without the re-check the vehicle flies into the wall.
  Fixture g;
  const ExploreResult s = run(false, g);
  EXPECT_GT(s.record.safety.static_collisions, 0);
  EXPECT_EQ(s.record.explore->blocked_trajectories, 0);
  EXPECT_EQ(g.log->replans(), 0);
}

TEST(ExploreSession, DynamicCollisionsAreExplained) {
  // The walker walks through the drone while it does its start scan in place.
  Fixture f;
  const ExploreResult r = runExploration(room(R"(
walkers:
  - name: crossing
    waypoints: [[-2, -1.6], [-2, 1.6]]
    speed_mps: 0.8
)"),
                                         f.registry, options("goals", 7.0));
  const RunRecord& rec = r.record;
  ASSERT_GE(rec.safety.dynamic_collisions, 1);
  ASSERT_EQ(rec.explore->dynamic_collision_causes.size(),
            static_cast<std::size_t>(rec.safety.dynamic_collisions));
  const DynamicCollisionCause& c = rec.explore->dynamic_collision_causes.front();
  EXPECT_EQ(c.walker, 0);
  EXPECT_EQ(c.walker_name, "crossing");
  // In contact: the boxes (0.4 and 0.5 m wide) overlap in x and y.
  EXPECT_LE(std::abs(c.walker_position_m.x() - c.robot_position_m.x()), 0.45 + 1e-6);
  EXPECT_LE(std::abs(c.walker_position_m.y() - c.robot_position_m.y()), 0.45 + 1e-6);
  if (c.tracked_before) {
    ASSERT_TRUE(c.first_seen_s.has_value());
    EXPECT_LE(*c.first_seen_s, c.time_s);
    ASSERT_TRUE(c.last_tracked_s.has_value());
    EXPECT_GE(*c.last_tracked_s, c.time_s - 3.0 - 1e-9);
  }
  if (c.last_tracked_s) {
    EXPECT_LE(*c.last_tracked_s, c.time_s);
  }
  if (c.last_in_view_s) {
    EXPECT_LE(*c.last_in_view_s, c.time_s);
  }
  const auto j = nlohmann::json::parse(metricsJson(rec, "{}"));
  ASSERT_EQ(j["dynamic_collision_causes"].size(), 1u);
  EXPECT_EQ(j["dynamic_collision_causes"][0]["walker"], 0);
  EXPECT_TRUE(j["dynamic_collision_causes"][0]["tracked_before"].is_boolean());
  EXPECT_TRUE(j["dynamic_collision_causes"][0].contains("last_tracked_s"));
  EXPECT_TRUE(j["dynamic_collision_causes"][0].contains("last_in_view_s"));
  EXPECT_GE(j["tracker"]["ghosts"].get<int>(), 0);
}

TEST(ExploreSession, BadParametersNameTheKeyAndSource) {
  Fixture f;
  const Scenario sc = room();
  ExploreOptions o = options("goals");
  o.params.set("session.no_such_key", "1", "p.yaml:3");
  std::string e = errorOf(sc, f.registry, o);
  EXPECT_NE(e.find("session.no_such_key"), std::string::npos) << e;
  EXPECT_NE(e.find("p.yaml:3"), std::string::npos) << e;

  o = options("goals");
  o.params.set("sesion.start_scan", "false", "p.yaml:4");  // unknown group
  e = errorOf(sc, f.registry, o);
  EXPECT_NE(e.find("sesion.start_scan"), std::string::npos) << e;

  o = options("goals");
  o.params.set("threat.horizon_s", "soon", "p.yaml:5");  // wrong type
  e = errorOf(sc, f.registry, o);
  EXPECT_NE(e.find("threat.horizon_s"), std::string::npos) << e;

  o = options("goals");
  o.params.set("compute.mode", "fast", "p.yaml:6");
  e = errorOf(sc, f.registry, o);
  EXPECT_NE(e.find("compute.mode"), std::string::npos) << e;
  EXPECT_NE(e.find("p.yaml:6"), std::string::npos) << e;

  o = options("goals");
  o.params.set("session.max_failed_plans", "0");  // out of range
  e = errorOf(sc, f.registry, o);
  EXPECT_NE(e.find("session.max_failed_plans"), std::string::npos) << e;

  for (const char* bad : {"-1", "nan"}) {
    o = options("goals");
    o.params.set("session.complete_check_period_s", bad, "p.yaml:8");
    e = errorOf(sc, f.registry, o);
    EXPECT_NE(e.find("session.complete_check_period_s"), std::string::npos) << e;
    EXPECT_NE(e.find("p.yaml:8"), std::string::npos) << e;
  }

  for (const char* key :
       {"session.stall_time_s", "session.stall_radius_m", "session.stall_growth"}) {
    o = options("goals");
    o.params.set(key, key == std::string("session.stall_radius_m") ? "0" : "-1", "p.yaml:9");
    e = errorOf(sc, f.registry, o);
    EXPECT_NE(e.find(key), std::string::npos) << e;
    EXPECT_NE(e.find("p.yaml:9"), std::string::npos) << e;
  }

  o = options("goals");
  o.params.set("goals.bogus", "1", "p.yaml:7");  // reaches the planner's factory
  e = errorOf(sc, f.registry, o);
  EXPECT_NE(e.find("bogus"), std::string::npos) << e;

  o = options("no_such_planner");
  e = errorOf(sc, f.registry, o);
  EXPECT_NE(e.find("no_such_planner"), std::string::npos) << e;

  // Keys of another registered planner are not this run's business.
  o = options("goals", 1.0);
  o.params.set("no_progress.anything", "1");
  EXPECT_EQ(errorOf(sc, f.registry, o), "");
}

TEST(ExploreSession, SessionParamsRoundTripThroughAParamSet) {
  ExploreSessionParams p;
  p.session.plan_budget_s = 0.1;
  p.threat.margin_m = 0.45;
  p.map.ray_sampling = RaySampling::kPerPixel;
  p.tracker.confirm_observations = 5;
  const ExploreSessionParams q = readSessionParams(toParamSet(p));
  EXPECT_EQ(q.session.plan_budget_s, 0.1);
  EXPECT_EQ(q.threat.margin_m, 0.45);
  EXPECT_EQ(q.map.ray_sampling, RaySampling::kPerPixel);
  EXPECT_EQ(q.tracker.confirm_observations, 5);
  EXPECT_EQ(paramSetToJson(toParamSet(q)), paramSetToJson(toParamSet(p)));
}

TEST(ExploreSession, MetricsAndTimingJsonHoldTheExploreFields) {
  Fixture f;
  ExploreOptions o = options("goals");
  o.deterministic = false;  // measured: the CPU figures appear in metrics.json too
  const ExploreResult r = runExploration(room(), f.registry, o);
  const auto j = nlohmann::json::parse(metricsJson(r.record, paramSetToJson(r.effective_params)));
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
                        "dynamic_collision_causes",
                        "compute_mode"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["compute_mode"], "measured");
  EXPECT_TRUE(j["compute_time_s"].is_number());
  EXPECT_TRUE(j["plan_time_ms"]["p95"].is_number());
  EXPECT_TRUE(j["replan_time_ms"]["median"].is_null());  // no replans
  EXPECT_DOUBLE_EQ(j["optimization"]["time_ratio"].get<double>(), 0.75);
  EXPECT_TRUE(j["optimization"]["length_ratio"].is_null());
  EXPECT_TRUE(j["min_walker_clearance_m"].is_null());  // no walkers
  EXPECT_EQ(j["params"]["session"]["start_scan"], true);
  EXPECT_EQ(j["params"]["goals"]["goal_count"], 3);
  const auto t = nlohmann::json::parse(timingJson(r.record));
  EXPECT_EQ(t["plan_time_ms"]["count"], 4);
  EXPECT_EQ(t["plan_calls"].size(), 4u);
  EXPECT_TRUE(t["session_cpu_s"]["integrate"].is_number());
}

TEST(SampleSummary, MedianP95AndMax) {
  EXPECT_FALSE(summarize({}).has_value());
  const auto s = summarize({5, 1, 3});
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->median, 3);
  EXPECT_EQ(s->max, 5);
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  const auto t = summarize(v);
  EXPECT_EQ(t->median, 50.5);
  EXPECT_EQ(t->p95, 95);
  EXPECT_EQ(t->count, 100u);
}

}  // namespace
}  // namespace dep
