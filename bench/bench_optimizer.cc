// bench_optimizer: DEP's ESDF-based refinement (TrajectoryOptimizer) for every algorithm at several
// evaluation budgets, on 40 DEP-like paths (5-10 waypoints, 0.8-1.5 m segments, wandering
// heading) through four random 20 x 15 x 3 m halls known only within 3 m of the paths' waypoints
// (unknown space is not free, as during exploration).
//
// Arguments: algorithm (OptimizerAlgorithm value), max_evaluations, weight_time in percent
// (weight_distance = 1 - weight_time).
//
// Each benchmark first optimises every instance once and reports, as counters, the mean objective
// F reached (1.0 = the input), its mean gap to the best objective any method found with a large
// budget ("gap"), the mean ratios T/T0, L/L0, D/D0, the mean evaluations used and the median,
// 90th percentile and maximum CPU time of one call [ms]; the timed loop then cycles over the
// instances, so the reported time is the mean time per call.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "dep/core/rng.h"
#include "dep/planning/trajectory_optimizer.h"
#include "optimizer_scenes.h"

namespace dep {
namespace {

struct Instance {
  std::size_t scene = 0;
  std::vector<Pose> path;
};

struct Suite {
  std::vector<test::OptimizerScene> scenes;
  std::vector<Instance> instances;
  // Best objective found per instance with large budgets (any method), per time weight.
  std::map<int, std::vector<double>> best_f;
};

TrajectoryOptimizer makeOptimizer(const test::OptimizerScene& s, OptimizerAlgorithm algorithm,
                                  int budget, double weight_time, double min_step_m = 0.02) {
  TrajectoryOptimizerParams p;
  p.weight_time = weight_time;
  p.weight_distance = 1.0 - weight_time;
  p.algorithm = algorithm;
  p.max_evaluations = budget;
  p.min_step_m = min_step_m;
  return TrajectoryOptimizer(*s.collision, *s.esdf, RobotParams{}, MotionModelParams{},
                             CameraParams{}, p);
}

Suite buildSuite() {
  Suite suite;
  const Aabb bounds(Vec3(0, 0, 0), Vec3(20, 15, 3));
  for (std::size_t m = 0; m < 4; ++m) {
    Rng rng(1000 + m);
    // Paths are drawn on the fully known hall, then the map keeps only what lies within 3 m of
    // their waypoints.
    OccupancyMap full(OccupancyMapParams{}, bounds);
    const std::vector<char> truth = test::hallTruth(full, 30, rng);
    test::revealAround(full, truth, {bounds.center()}, 1e9);
    const CollisionChecker full_cc(full, RobotParams{});
    std::vector<std::vector<Pose>> paths;
    std::vector<Vec3> viewpoints;
    for (int k = 0; paths.size() < 10 && k < 200; ++k) {
      std::vector<Pose> path;
      const int n = 5 + static_cast<int>((m * 10 + paths.size()) % 6);
      if (!test::randomPath(full_cc, rng, n, 0.7, path)) continue;
      for (const Pose& w : path) viewpoints.push_back(w.position_m);
      paths.push_back(path);
    }
    test::OptimizerScene s;
    s.map = std::make_unique<OccupancyMap>(OccupancyMapParams{}, bounds);
    test::revealAround(*s.map, truth, viewpoints, 3.0);
    s.finish();
    for (const auto& path : paths) {
      std::vector<Vec3> pts;
      for (const Pose& w : path) pts.push_back(w.position_m);
      if (s.collision->pathFree(pts)) suite.instances.push_back({suite.scenes.size(), path});
    }
    suite.scenes.push_back(std::move(s));
  }
  return suite;
}

// The best objective any method reaches on instance `k` with large budgets.
double bestKnown(const Suite& su, std::size_t k, double weight_time) {
  const Instance& in = su.instances[k];
  const test::OptimizerScene& s = su.scenes[in.scene];
  double best = 1e300;
  for (const OptimizerAlgorithm a : {OptimizerAlgorithm::kPatternSearch,
                                     OptimizerAlgorithm::kSubplex, OptimizerAlgorithm::kCobyla}) {
    best =
        std::min(best, makeOptimizer(s, a, 20000, weight_time, 0.001).optimize(in.path).objective);
  }
  return std::min(best, makeOptimizer(s, OptimizerAlgorithm::kDirectL, 5000, weight_time)
                            .optimize(in.path)
                            .objective);
}

Suite& suite() {
  static Suite s = buildSuite();
  return s;
}

// CPU time of this thread [ms]: per-call figures that do not depend on what else the (shared)
// machine runs.
double threadCpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[k];
}

void BM_Optimize(benchmark::State& state) {
  const auto algorithm = static_cast<OptimizerAlgorithm>(state.range(0));
  const int budget = static_cast<int>(state.range(1));
  const int wt_percent = static_cast<int>(state.range(2));
  const double weight_time = wt_percent / 100.0;
  Suite& su = suite();
  std::vector<double>& best = su.best_f[wt_percent];
  if (best.empty()) {
    for (std::size_t k = 0; k < su.instances.size(); ++k)
      best.push_back(bestKnown(su, k, weight_time));
  }
  std::vector<TrajectoryOptimizer> opts;
  for (const test::OptimizerScene& s : su.scenes) {
    opts.push_back(makeOptimizer(s, algorithm, budget, weight_time));
  }

  double f = 0, gap = 0, tr = 0, lr = 0, dr = 0, evals = 0, improved = 0;
  std::vector<double> ms;
  for (std::size_t k = 0; k < su.instances.size(); ++k) {
    const Instance& in = su.instances[k];
    const double t0 = threadCpu_ms();
    const OptimizationResult r = opts[in.scene].optimize(in.path);
    ms.push_back(threadCpu_ms() - t0);
    f += r.objective;
    gap += r.objective - best[k];
    tr += r.time_ratio;
    lr += r.length_ratio;
    dr += r.distance_ratio;
    evals += r.evaluations;
    improved += r.improved ? 1.0 : 0.0;
  }
  const double n = static_cast<double>(su.instances.size());
  std::size_t i = 0;
  for (auto _ : state) {
    const Instance& in = su.instances[i++ % su.instances.size()];
    benchmark::DoNotOptimize(opts[in.scene].optimize(in.path));
  }
  state.SetLabel(std::string(toString(algorithm)));
  state.counters["F"] = f / n;
  state.counters["gap"] = gap / n;
  state.counters["T_ratio"] = tr / n;
  state.counters["L_ratio"] = lr / n;
  state.counters["D_ratio"] = dr / n;
  state.counters["evals"] = evals / n;
  state.counters["improved"] = improved / n;
  state.counters["med_ms"] = percentile(ms, 0.5);
  state.counters["p90_ms"] = percentile(ms, 0.9);
  state.counters["max_ms"] = percentile(ms, 1.0);
  state.counters["instances"] = n;
}

void budgets(benchmark::internal::Benchmark* b) {
  for (const OptimizerAlgorithm a :
       {OptimizerAlgorithm::kPatternSearch, OptimizerAlgorithm::kDirectL,
        OptimizerAlgorithm::kBobyqa, OptimizerAlgorithm::kSubplex, OptimizerAlgorithm::kCobyla}) {
    for (const int budget : {50, 100, 200, 500, 1000}) b->Args({static_cast<long>(a), budget, 50});
    // Time-dominated weights: the straightening the paper reports, with little distance pull.
    for (const int budget : {100, 200}) b->Args({static_cast<long>(a), budget, 90});
  }
}

BENCHMARK(BM_Optimize)->Apply(budgets)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dep
