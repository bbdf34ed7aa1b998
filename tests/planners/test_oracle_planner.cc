// The Oracle's parts against brute force (greedy set cover, the tour's local optimality) and the
// planner on a hand-made two-room truth: what it may read, the cover, paths that stay in true
// free space, re-covering when the map lags the model, and the end.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "dep/core/config_error.h"
#include "dep/core/rng.h"
#include "dep/map/occupancy_map.h"
#include "dep/planners/oracle/oracle_planner.h"
#include "dep/planning/collision_checker.h"
#include "dep/sim/ground_truth.h"

namespace dep {
namespace {

// The textbook greedy: every step evaluates every set.
std::vector<std::size_t> naiveGreedy(const std::vector<std::vector<std::uint32_t>>& sets,
                                     std::size_t universe, std::int64_t target,
                                     std::int64_t min_gain, std::vector<std::uint8_t> covered) {
  if (covered.size() != universe) covered.assign(universe, 0);
  std::int64_t count = std::count(covered.begin(), covered.end(), 1);
  std::vector<std::size_t> chosen;
  while (count < target) {
    std::int64_t best_gain = 0;
    std::size_t best = sets.size();
    for (std::size_t i = 0; i < sets.size(); ++i) {
      std::vector<std::uint32_t> s = sets[i];
      std::sort(s.begin(), s.end());
      s.erase(std::unique(s.begin(), s.end()), s.end());
      std::int64_t g = 0;
      for (const std::uint32_t e : s) g += covered[e] == 0 ? 1 : 0;
      if (g > best_gain) {
        best_gain = g;
        best = i;
      }
    }
    if (best == sets.size() || best_gain < min_gain) break;
    chosen.push_back(best);
    for (const std::uint32_t e : sets[best]) {
      if (covered[e] == 0) {
        covered[e] = 1;
        ++count;
      }
    }
  }
  return chosen;
}

std::vector<std::vector<std::uint32_t>> randomSets(Rng& rng, std::size_t universe, int n) {
  std::vector<std::vector<std::uint32_t>> sets(static_cast<std::size_t>(n));
  for (auto& s : sets) {
    const int size = static_cast<int>(rng.uniform(1.0, 25.0));
    for (int k = 0; k < size; ++k) {
      s.push_back(static_cast<std::uint32_t>(rng.uniform(0.0, static_cast<double>(universe))));
    }
  }
  return sets;
}

TEST(GreedySetCover, MatchesTheTextbookGreedyStepForStep) {
  Rng rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t universe = 60;
    const auto sets = randomSets(rng, universe, 30);
    std::vector<std::uint8_t> covered(universe, 0);
    for (auto& c : covered) c = rng.uniform(0.0, 1.0) < 0.2 ? 1 : 0;
    const std::int64_t target = static_cast<std::int64_t>(rng.uniform(10.0, 60.0));
    const std::int64_t min_gain = trial % 3 == 0 ? 3 : 1;
    EXPECT_EQ(greedySetCover(sets, universe, target, min_gain, covered),
              naiveGreedy(sets, universe, target, min_gain, covered))
        << trial;
  }
}

TEST(SetCoverIndex, GivesTheFreshGreedyCoverWhileCoverageGrowsAndSetsAreRemoved) {
  Rng rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const std::size_t universe = 80;
    auto sets = randomSets(rng, universe, 40);
    sets[0].push_back(static_cast<std::uint32_t>(universe) + 3);  // out of range: dropped
    SetCoverIndex index(sets, universe);
    std::vector<std::uint8_t> covered(universe, 0);
    for (int round = 0; round < 5; ++round) {
      index.cover(covered);
      const std::int64_t target = trial % 2 == 0 ? 70 : static_cast<std::int64_t>(universe);
      const auto kept = index.greedy(target, 2);
      EXPECT_EQ(kept, greedySetCover(sets, universe, target, 2, covered)) << trial << " " << round;
      EXPECT_EQ(index.coveredCount(), std::count(covered.begin(), covered.end(), 1));
      // Coverage grows (the first chosen set's elements and a few random ones), and the first
      // chosen set is removed, as the Oracle removes a viewpoint it has flown to.
      if (!kept.empty()) {
        for (const std::uint32_t e : sets[kept.front()]) {
          if (e < universe) covered[e] = 1;
        }
        index.remove(kept.front());
        EXPECT_TRUE(index.set(kept.front()).empty());
        sets[kept.front()].clear();
      }
      for (int k = 0; k < 5; ++k) covered[static_cast<std::size_t>(rng.uniform(0.0, 80.0))] = 1;
    }
  }
}

TEST(SetCoverIndex, KeepsEachSetSortedWithoutDuplicates) {
  const SetCoverIndex index({{3, 1, 3, 9}, {}, {2}}, 5);
  ASSERT_EQ(index.setCount(), 3U);
  EXPECT_EQ(std::vector<std::uint32_t>(index.set(0).begin(), index.set(0).end()),
            (std::vector<std::uint32_t>{1, 3}));
  EXPECT_TRUE(index.set(1).empty());
  EXPECT_EQ(index.greedy(5, 1), (std::vector<std::size_t>{0, 2}));
}

TEST(GreedySetCover, StopsAtTheTargetAndAtTheMinimumGain) {
  const std::vector<std::vector<std::uint32_t>> sets = {{0, 1, 2, 3}, {4, 5}, {6}};
  EXPECT_EQ(greedySetCover(sets, 7, 4, 1), (std::vector<std::size_t>{0}));
  EXPECT_EQ(greedySetCover(sets, 7, 7, 1), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(greedySetCover(sets, 7, 7, 2), (std::vector<std::size_t>{0, 1}));
  // Elements covered on entry count towards the target and add no gain.
  EXPECT_EQ(greedySetCover(sets, 7, 7, 1, {1, 1, 1, 1, 0, 0, 0}), (std::vector<std::size_t>{1, 2}));
}

std::vector<double> euclideanCosts(const std::vector<Vec3>& p) {
  const std::size_t n = p.size();
  std::vector<double> c(n * n);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) c[a * n + b] = (p[a] - p[b]).norm();
  }
  return c;
}

TEST(ShortOpenTour, IsAPermutationFromTheStartThatNoTwoOptOrNodeMoveImproves) {
  Rng rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 3 + static_cast<std::size_t>(trial % 25);
    std::vector<Vec3> p;
    for (std::size_t k = 0; k < n; ++k) p.emplace_back(rng.uniform(0, 20), rng.uniform(0, 10), 0);
    const auto cost = euclideanCosts(p);
    const auto tour = shortOpenTour(cost, n, 1000);
    ASSERT_EQ(tour.size(), n);
    EXPECT_EQ(tour.front(), 0u);
    std::vector<std::size_t> sorted = tour;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(sorted[k], k);
    const double c = openTourCost(cost, n, tour);
    // Brute force over every 2-opt reversal and every single-node move.
    for (std::size_t i = 1; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        auto t = tour;
        std::reverse(t.begin() + static_cast<std::ptrdiff_t>(i),
                     t.begin() + static_cast<std::ptrdiff_t>(j) + 1);
        EXPECT_GE(openTourCost(cost, n, t), c - 1e-6) << trial;
      }
      for (std::size_t to = 1; to < n; ++to) {
        auto t = tour;
        const std::size_t node = t[i];
        t.erase(t.begin() + static_cast<std::ptrdiff_t>(i));
        t.insert(t.begin() + static_cast<std::ptrdiff_t>(to), node);
        EXPECT_GE(openTourCost(cost, n, t), c - 1e-6) << trial;
      }
    }
  }
}

TEST(ShortOpenTour, FindsTheOptimumOnSmallInstances) {
  // Not guaranteed in general; on these seeds 2-opt + Or-opt reach the brute-force optimum, and
  // a regression in the moves shows up here first.
  Rng rng(19);
  int optimal = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const std::size_t n = 7;
    std::vector<Vec3> p;
    for (std::size_t k = 0; k < n; ++k) p.emplace_back(rng.uniform(0, 10), rng.uniform(0, 10), 0);
    const auto cost = euclideanCosts(p);
    std::vector<std::size_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    double best = 1e300;
    do {
      best = std::min(best, openTourCost(cost, n, perm));
    } while (std::next_permutation(perm.begin() + 1, perm.end()));
    const double c = openTourCost(cost, n, shortOpenTour(cost, n, 1000));
    EXPECT_LE(c, 1.15 * best + 1e-9) << trial;
    optimal += c <= best + 1e-9 ? 1 : 0;
  }
  EXPECT_GE(optimal, 24);
}

// Two rooms, x 0-5 and 5-10 (y 0-5, z 0-3), joined by a door in the partition (y 2-3, z 0.2-2.2),
// with a pillar in the east room; walls are one voxel thick on the bounds.
struct TwoRooms {
  Aabb bounds{Vec3(0, 0, 0), Vec3(10, 5, 3)};
  TruthGrid grid;
  ObservableSet observable;
  OccupancyMap map{OccupancyMapParams{}, bounds};
  std::unique_ptr<CollisionChecker> collision;
  Rng rng{1};
  PlanningContext context;
  static Vec3 start() { return {2.0, 2.5, 1.2}; }

  TwoRooms() {
    grid.lattice = map.lattice();
    grid.range = map.range();
    const VoxelBlockRange& r = grid.range;
    grid.occupied.assign(static_cast<std::size_t>(r.count()), 0);
    for (std::int64_t k = 0; k < r.count(); ++k) {
      const VoxelIndex v = r.fromLinear(k);
      const VoxelIndex l = v - r.min;
      const Vec3 c = grid.lattice.center(v);
      const bool shell = (l.array() == 0).any() || (l.array() == r.dims.array() - 1).any();
      const bool partition =
          c.x() > 4.9 && c.x() < 5.1 && !(c.y() > 2.0 && c.y() < 3.0 && c.z() > 0.2 && c.z() < 2.2);
      const bool pillar = std::abs(c.x() - 7.5) < 0.3 && std::abs(c.y() - 2.5) < 0.3;
      grid.occupied[static_cast<std::size_t>(k)] = shell || partition || pillar ? 1 : 0;
    }
    // O: every free voxel (both rooms are reachable) and the occupied voxels next to one.
    observable.lattice = grid.lattice;
    observable.range = r;
    observable.start_m = start();
    observable.member.assign(grid.occupied.size(), 0);
    for (std::int64_t k = 0; k < r.count(); ++k) {
      const VoxelIndex v = r.fromLinear(k);
      bool member = !grid.isOccupied(v);
      for (int dz = -1; dz <= 1 && !member; ++dz) {
        for (int dy = -1; dy <= 1 && !member; ++dy) {
          for (int dx = -1; dx <= 1 && !member; ++dx) {
            const VoxelIndex w = v + VoxelIndex(dx, dy, dz);
            member = r.contains(w) && !grid.isOccupied(w);
          }
        }
      }
      if (member) {
        observable.member[static_cast<std::size_t>(k)] = 1;
        observable.voxels.push_back(v);
        ++(grid.isOccupied(v) ? observable.occupied_count : observable.free_count);
      }
    }
    collision = std::make_unique<CollisionChecker>(map, RobotParams{}, CollisionParams{0.1, 0.0});
    context.map = &map;
    context.collision = collision.get();
    context.rng = &rng;
    context.bounds = bounds;
    context.truth_grid = &grid;
    context.truth_observable = &observable;
  }
  // Makes the voxels within `radius_m` of p known as the truth says.
  void reveal(const Vec3& p, double radius_m) {
    const VoxelBlockRange& r = map.range();
    for (std::int64_t k = 0; k < r.count(); ++k) {
      const VoxelIndex v = r.fromLinear(k);
      if ((map.lattice().center(v) - p).norm() <= radius_m) {
        (void)map.setState(v, grid.isOccupied(v) ? VoxelState::kOccupied : VoxelState::kFree);
      }
    }
  }
  [[nodiscard]] double knownFraction() const {
    int known = 0;
    for (const VoxelIndex& v : observable.voxels) {
      known += map.state(v) != VoxelState::kUnknown ? 1 : 0;
    }
    return static_cast<double>(known) / static_cast<double>(observable.voxels.size());
  }
  // A checker on the truth itself, for the paths' oracle.
  [[nodiscard]] std::unique_ptr<OccupancyMap> truthMap() const {
    auto t = std::make_unique<OccupancyMap>(OccupancyMapParams{}, bounds);
    for (std::int64_t k = 0; k < grid.range.count(); ++k) {
      const VoxelIndex v = grid.range.fromLinear(k);
      (void)t->setState(v, grid.isOccupied(v) ? VoxelState::kOccupied : VoxelState::kFree);
    }
    return t;
  }
};

PlanningRequest at(const Pose& p) {
  PlanningRequest r;
  r.current = p;
  return r;
}

TEST(OraclePlanner, DeclaresThatItReadsTheTruthAndNeedsIt) {
  OraclePlanner oracle;
  EXPECT_TRUE(oracle.specs().reads_ground_truth);
  EXPECT_FALSE(oracle.specs().handles_dynamic_obstacles);
  TwoRooms w;
  PlanningContext blind = w.context;
  blind.truth_grid = nullptr;
  EXPECT_THROW(oracle.setup(blind), std::invalid_argument);
  const PlanningResult r = oracle.plan(at({TwoRooms::start(), 0.0}), {});
  EXPECT_EQ(r.status, PlanningStatus::kInvalidStart);
}

TEST(OraclePlanner, CoversBothRoomsWithViewpointsWhereTheRobotFits) {
  TwoRooms w;
  OraclePlanner oracle;
  oracle.setup(w.context);
  EXPECT_GT(oracle.candidateCount(), 100u);
  EXPECT_GT(oracle.candidateCoverage(), 0.95);
  EXPECT_GE(oracle.tourModelCoverage(), 0.97);
  const auto truth = w.truthMap();
  const CollisionChecker truth_checker(*truth, RobotParams{}, CollisionParams{0.1, 0.0});
  bool east = false;
  for (const Pose& p : oracle.tour()) {
    EXPECT_TRUE(truth_checker.isFree(p.position_m)) << p.position_m.transpose();
    east = east || p.position_m.x() > 5.2;
  }
  EXPECT_TRUE(east);
  EXPECT_GT(oracle.tourCost_s(), 0.0);
}

// Fewer candidates than the defaults, so the closed-loop tests stay quick.
OracleParams light() {
  OracleParams p;
  p.viewpoint_spacing_m = 1.2;
  p.yaw_bins = 6;
  return p;
}

TEST(OraclePlanner, FliesTrueFreeSpaceUntilTheObservableSetIsKnown) {
  TwoRooms w;
  OraclePlanner oracle(light());
  oracle.setup(w.context);
  const auto truth = w.truthMap();
  const CollisionChecker truth_checker(*truth, RobotParams{}, CollisionParams{0.1, 0.0});
  Pose here{TwoRooms::start(), 0.0};
  w.reveal(here.position_m, 1.0);
  int legs = 0;
  PlanningResult r;
  for (; legs < 300; ++legs) {
    r = oracle.plan(at(here), {});
    if (r.status != PlanningStatus::kTrajectory) break;
    const auto& wp = r.trajectory.waypoints;
    ASSERT_GE(wp.size(), 2u);
    EXPECT_LT((wp.front().position_m - here.position_m).norm(), 1e-9);
    for (std::size_t k = 1; k < wp.size(); ++k) {
      EXPECT_TRUE(truth_checker.segmentFree(wp[k - 1].position_m, wp[k].position_m)) << legs;
    }
    EXPECT_GT(r.trajectory.expected_time_s, 0.0);
    here = wp.back();
    // A weak sensor: the map learns less than the Oracle's camera model predicts, so the Oracle
    // must re-cover what is left.
    w.reveal(here.position_m, 1.5);
  }
  EXPECT_EQ(r.status, PlanningStatus::kComplete) << r.message;
  EXPECT_GE(w.knownFraction(), 0.95);
  EXPECT_GT(legs, 3);
}

TEST(OraclePlanner, CompleteAtOnceOnAKnownMapAndDeterministic) {
  TwoRooms w;
  OraclePlanner a(light());
  OraclePlanner b(light());
  a.setup(w.context);
  b.setup(w.context);
  const auto ta = a.tour();
  const auto tb = b.tour();
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t k = 0; k < ta.size(); ++k) {
    EXPECT_EQ(ta[k].position_m, tb[k].position_m);
    EXPECT_EQ(ta[k].yaw_rad, tb[k].yaw_rad);
  }
  w.reveal(w.bounds.center(), 100.0);
  EXPECT_EQ(a.plan(at({TwoRooms::start(), 0.0}), {}).status, PlanningStatus::kComplete);
}

TEST(OraclePlanner, RejectsBadParameters) {
  ParamSet p;
  p.set("no_such_parameter", "1", "test.yaml:1");
  EXPECT_THROW((void)OracleParams::fromParams(p), ConfigError);
  OracleParams bad;
  bad.coverage_target = 1.5;
  EXPECT_THROW(OraclePlanner{bad}, ConfigError);
  bad = {};
  bad.yaw_bins = 0;
  EXPECT_THROW(OraclePlanner{bad}, ConfigError);
  bad = {};
  bad.viewpoint_spacing_m = std::nan("");
  EXPECT_THROW(OraclePlanner{bad}, ConfigError);
}

}  // namespace
}  // namespace dep
