// Whole-stack flight benchmark: `dep fly` over a 5-minute tour of the built-in cafe (target: the
// whole run in < 10 s wall on one core).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "dep/io/scenario_loader.h"
#include "dep/session/fly_session.h"
#include "dep/session/outputs.h"

namespace {

// The cafe tour (scenarios/paths/cafe_tour.csv) flown back and forth until five simulated minutes
// have passed.
std::vector<dep::Pose> tour() {
  const auto once =
      dep::readWaypointsCsv(std::string(DEP_SOURCE_DIR) + "/scenarios/paths/cafe_tour.csv");
  std::vector<dep::Pose> path;
  for (int lap = 0; lap < 6; ++lap) {
    if (lap % 2 == 0) {
      path.insert(path.end(), once.begin(), once.end());
    } else {
      path.insert(path.end(), once.rbegin(), once.rend());
    }
  }
  return path;
}

void BM_FlyCafeFiveMinutes(benchmark::State& state) {
  const dep::Scenario sc = dep::loadScenario("cafe", dep::ScenarioLoadOptions{});
  dep::FlyOptions o;
  o.path = tour();
  o.max_time_s = 300.0;
  double sim_s = 0.0;
  for (auto _ : state) {
    dep::FlyResult r = dep::runFly(sc, o);
    sim_s = r.record.duration_s;
    benchmark::DoNotOptimize(r.record.frames);
  }
  state.counters["simulated_s"] = sim_s;
}
BENCHMARK(BM_FlyCafeFiveMinutes)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
