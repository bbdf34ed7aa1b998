// Closed-loop DEP explorations of built-in scenarios (label `slow`): the issue-3 targets on one
// seed each, checked against the simulator's ground truth. scripts/explore-targets.sh runs the
// full 10-seed sweep.

#include <gtest/gtest.h>

#include <cmath>

#include "dep/io/scenario_loader.h"
#include "dep/planners/builtin_planners.h"
#include "dep/session/explore_session.h"

namespace dep {
namespace {

struct Outcome {
  RunRecord record;
  double late_s = 0.0;  // completion time minus the time coverage reached final - 1%
};

Outcome explore(const std::string& scenario, std::uint64_t seed) {
  PlannerRegistry registry;
  registerBuiltinPlanners(registry);
  ExploreOptions options;
  options.seed = seed;
  options.deterministic = true;
  options.max_time_s = 3600.0;
  const ExploreResult r = runExploration(loadScenario(scenario, {}), registry, options);
  Outcome out{r.record, 0.0};
  const double final_coverage = r.record.finalCoverage();
  for (const CoverageSample& s : r.record.coverage) {
    if (s.coverage >= final_coverage - 0.01) {
      out.late_s = r.record.duration_s - s.time_s;
      break;
    }
  }
  return out;
}

TEST(DepExploreSlow, CafeIsExploredToCompletionWithoutStaticCollisions) {
  const Outcome o = explore("cafe", 1);
  EXPECT_EQ(o.record.status, "complete");
  EXPECT_GE(o.record.finalCoverage(), 0.95);
  EXPECT_LE(o.late_s, 60.0) << "the run went on after coverage stopped growing";
  EXPECT_EQ(o.record.safety.static_collisions, 0);
}

TEST(DepExploreSlow, MazeIsExploredToCompletionWithoutStaticCollisions) {
  const Outcome o = explore("maze", 1);
  EXPECT_EQ(o.record.status, "complete");
  EXPECT_GE(o.record.finalCoverage(), 0.95);
  EXPECT_LE(o.late_s, 60.0);
  EXPECT_EQ(o.record.safety.static_collisions, 0);
}

}  // namespace
}  // namespace dep
