// bench_planning: nearest neighbours (kd-tree vs linear scan), graph search on PRM-like roadmaps,
// collision checks and the node gain, on office-scale synthetic maps
// (tests/planning/planning_maps.h).

#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "dep/core/rng.h"
#include "dep/map/occupancy_map.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/gain_evaluator.h"
#include "dep/planning/graph_search.h"
#include "dep/planning/nearest_neighbors.h"
#include "dep/planning/roadmap.h"
#include "planning_maps.h"

namespace dep {
namespace {

// Points spread like roadmap nodes over a 40 x 30 x 3 m office.
std::vector<Vec3> officePoints(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < n; ++i) {
    pts.emplace_back(rng.uniform(0, 40), rng.uniform(0, 30), rng.uniform(0, 3));
  }
  return pts;
}

template <class NN>
void fill(NN& nn, const std::vector<Vec3>& pts) {
  for (std::size_t i = 0; i < pts.size(); ++i) nn.add(static_cast<PointId>(i), pts[i]);
}

template <class NN>
void BM_NNBuild(benchmark::State& state) {
  const auto pts = officePoints(static_cast<std::size_t>(state.range(0)), 1);
  for (auto _ : state) {
    NN nn;
    fill(nn, pts);
    benchmark::DoNotOptimize(nn.size());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

template <class NN>
void BM_NNNearest(benchmark::State& state) {
  NN nn;
  fill(nn, officePoints(static_cast<std::size_t>(state.range(0)), 1));
  const auto queries = officePoints(1024, 2);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(nn.nearest(queries[i++ & 1023]));
  state.SetItemsProcessed(state.iterations());
}

template <class NN>
void BM_NNKNearest15(benchmark::State& state) {
  NN nn;
  fill(nn, officePoints(static_cast<std::size_t>(state.range(0)), 1));
  const auto queries = officePoints(1024, 2);
  std::vector<Neighbor> out;
  std::size_t i = 0;
  for (auto _ : state) {
    nn.kNearest(queries[i++ & 1023], 15, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}

template <class NN>
void BM_NNRadius3m(benchmark::State& state) {
  NN nn;
  fill(nn, officePoints(static_cast<std::size_t>(state.range(0)), 1));
  const auto queries = officePoints(1024, 2);
  std::vector<Neighbor> out;
  std::size_t i = 0;
  for (auto _ : state) {
    nn.radius(queries[i++ & 1023], 3.0, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK_TEMPLATE(BM_NNBuild, KdTreeNeighbors)->Arg(1000)->Arg(5000);
BENCHMARK_TEMPLATE(BM_NNBuild, LinearNeighbors)->Arg(1000)->Arg(5000);
BENCHMARK_TEMPLATE(BM_NNNearest, KdTreeNeighbors)->Arg(100)->Arg(1000)->Arg(5000);
BENCHMARK_TEMPLATE(BM_NNNearest, LinearNeighbors)->Arg(100)->Arg(1000)->Arg(5000);
BENCHMARK_TEMPLATE(BM_NNKNearest15, KdTreeNeighbors)->Arg(100)->Arg(1000)->Arg(5000);
BENCHMARK_TEMPLATE(BM_NNKNearest15, LinearNeighbors)->Arg(100)->Arg(1000)->Arg(5000);
BENCHMARK_TEMPLATE(BM_NNRadius3m, KdTreeNeighbors)->Arg(1000)->Arg(5000);
BENCHMARK_TEMPLATE(BM_NNRadius3m, LinearNeighbors)->Arg(1000)->Arg(5000);

// A PRM-like roadmap: nodes at least 0.8 m apart, each joined to its 15 nearest within 1.5 m.
Roadmap officeRoadmap(std::size_t n) {
  Roadmap rm;
  Rng rng(3);
  while (rm.nodeCount() < n) {
    const Vec3 p(rng.uniform(0, 40), rng.uniform(0, 30), rng.uniform(0, 3));
    const auto nearest = rm.index().nearest(p);
    if (nearest && nearest->distance_m < 0.8) continue;
    const NodeId id = rm.addNode(p);
    for (const Neighbor& nb : rm.index().kNearest(p, 16)) {
      if (nb.id != id && nb.distance_m <= 1.5) rm.addEdge(id, nb.id);
    }
  }
  return rm;
}

// From a node of the largest connected component.
NodeId wellConnectedStart(const Roadmap& rm) {
  NodeId best = 0;
  std::size_t best_reached = 0;
  for (NodeId s = 0; s < 20; ++s) {
    const ShortestPathTree t = dijkstra(rm, s);
    std::size_t reached = 0;
    for (const double d : t.distances_m()) reached += d < 1e300 ? 1 : 0;
    if (reached > best_reached) {
      best = s;
      best_reached = reached;
    }
  }
  return best;
}

void BM_Dijkstra(benchmark::State& state) {
  const Roadmap rm = officeRoadmap(static_cast<std::size_t>(state.range(0)));
  const NodeId start = wellConnectedStart(rm);
  std::size_t reached = 0;
  for (auto _ : state) {
    const ShortestPathTree t = dijkstra(rm, start);
    reached = 0;
    for (const double d : t.distances_m()) reached += d < 1e300 ? 1 : 0;
  }
  state.counters["edges"] = static_cast<double>(rm.edgeCount());
  state.counters["reached"] = static_cast<double>(reached);
}
BENCHMARK(BM_Dijkstra)->Arg(1000)->Arg(4000)->Unit(benchmark::kMicrosecond);

void BM_AStar(benchmark::State& state) {
  const Roadmap rm = officeRoadmap(static_cast<std::size_t>(state.range(0)));
  const NodeId start = wellConnectedStart(rm);
  const ShortestPathTree t = dijkstra(rm, start);
  std::vector<NodeId> goals;
  for (NodeId g = 0; g < static_cast<NodeId>(rm.nodeCount()); ++g) {
    if (t.reachable(g)) goals.push_back(g);
  }
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(astar(rm, start, goals[i++ % goals.size()]));
}
BENCHMARK(BM_AStar)->Arg(1000)->Arg(4000)->Unit(benchmark::kMicrosecond);

// A 20 x 15 x 3 m hall with 60 boxes, known within 4 m of five viewpoints (about half of it).
struct HallMap {
  std::unique_ptr<OccupancyMap> map;
  std::vector<char> truth;
  explicit HallMap(bool explored_fully) {
    map =
        std::make_unique<OccupancyMap>(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(20, 15, 3)));
    Rng rng(5);
    truth = test::hallTruth(*map, 60, rng);
    const std::vector<Vec3> views = {Vec3(3, 3, 1.5), Vec3(8, 6, 1.5), Vec3(12, 9, 1.5),
                                     Vec3(5, 11, 1.5), Vec3(16, 4, 1.5)};
    test::revealAround(*map, truth, views, explored_fully ? 100.0 : 4.0);
  }
};

const HallMap& hall() {
  static const HallMap h(false);
  return h;
}
const HallMap& knownHall() {
  static const HallMap h(true);
  return h;
}

// Positions where the robot box is free (what a planner queries most), plus arbitrary ones.
std::vector<Vec3> freePositions(const CollisionChecker& cc, std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3> out;
  while (out.size() < n) {
    const Vec3 p(rng.uniform(0, 20), rng.uniform(0, 15), rng.uniform(0, 3));
    if (cc.isFree(p)) out.push_back(p);
  }
  return out;
}

void BM_IsFree(benchmark::State& state) {
  const CollisionChecker cc(*hall().map, RobotParams{});
  const auto pts = freePositions(cc, 1024, 6);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(cc.isFree(pts[i++ & 1023]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_IsFree);

// 1.5 m segments (the roadmap's d_max) between free positions in random directions.
void BM_SegmentFree(benchmark::State& state) {
  const CollisionChecker cc(*hall().map, RobotParams{},
                            CollisionParams{static_cast<double>(state.range(0)) / 100.0});
  const auto pts = freePositions(cc, 1024, 7);
  Rng rng(8);
  std::vector<Vec3> ends;
  int free = 0;
  for (const Vec3& p : pts) {
    Vec3 d(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 0.3));
    ends.push_back(p + 1.5 * d.normalized());
    free += cc.segmentFree(p, ends.back()) ? 1 : 0;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    benchmark::DoNotOptimize(cc.segmentFree(pts[k], ends[k]));
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["free_fraction"] = free / 1024.0;
}
BENCHMARK(BM_SegmentFree)->Arg(0)->Arg(10);

// Gain per node; range_m = state.range(0) / 10. Nodes at free positions of the map.
void gainBench(benchmark::State& state, const OccupancyMap& map) {
  GainParams gp;
  gp.range_m = static_cast<double>(state.range(0)) / 10.0;
  const GainEvaluator ev(map, CameraParams{}, gp);
  const CollisionChecker cc(map, RobotParams{});
  std::vector<Vec3> pts;
  Rng rng(9);
  while (pts.size() < 256) {
    const Vec3 p(rng.uniform(0.5, 19.5), rng.uniform(0.5, 14.5), rng.uniform(0.5, 2.5));
    // Free positions where the map is known; anywhere where it is not.
    if (cc.isFree(p) || map.knownCount() == 0) pts.push_back(p);
  }
  NodeGain g;
  std::size_t i = 0;
  double total = 0.0;
  for (auto _ : state) {
    ev.evaluate(pts[i++ & 255], g);
    total += g.total;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["mean_gain"] = total / static_cast<double>(state.iterations());
  state.counters["template_voxels"] = static_cast<double>(ev.templateSize());
}

void BM_GainHalfExplored(benchmark::State& state) { gainBench(state, *hall().map); }
void BM_GainFullyKnown(benchmark::State& state) { gainBench(state, *knownHall().map); }
void BM_GainAllUnknown(benchmark::State& state) {
  static const OccupancyMap empty(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(20, 15, 3)));
  gainBench(state, empty);
}
BENCHMARK(BM_GainHalfExplored)->Arg(25)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GainFullyKnown)->Arg(25)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GainAllUnknown)->Arg(25)->Arg(30)->Unit(benchmark::kMicrosecond);

void BM_GainTemplateBuild(benchmark::State& state) {
  GainParams gp;
  gp.range_m = static_cast<double>(state.range(0)) / 10.0;
  for (auto _ : state) {
    const GainEvaluator ev(*hall().map, CameraParams{}, gp);
    benchmark::DoNotOptimize(ev.templateSize());
  }
}
BENCHMARK(BM_GainTemplateBuild)->Arg(30)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dep
