// Roadmap bookkeeping, and Dijkstra / A* against Floyd-Warshall on small random graphs, with and
// without edge filters.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "dep/core/rng.h"
#include "dep/planning/graph_search.h"
#include "dep/planning/roadmap.h"

namespace dep {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Roadmap, NodesEdgesAndOrder) {
  Roadmap rm;
  EXPECT_EQ(rm.addNode(Vec3(0, 0, 0)), 0);
  EXPECT_EQ(rm.addNode(Vec3(3, 4, 0)), 1);
  EXPECT_EQ(rm.addNode(Vec3(0, 0, 2)), 2);
  EXPECT_EQ(rm.addNode(Vec3(1, 0, 0)), 3);
  EXPECT_EQ(rm.nodeCount(), 4u);
  EXPECT_TRUE(rm.addEdge(0, 1));
  EXPECT_FALSE(rm.addEdge(1, 0));  // already there (undirected)
  EXPECT_FALSE(rm.addEdge(2, 2));  // no self-loops
  EXPECT_TRUE(rm.addEdge(0, 3));
  EXPECT_TRUE(rm.addEdge(0, 2));
  EXPECT_EQ(rm.edgeCount(), 3u);
  EXPECT_TRUE(rm.hasEdge(1, 0));
  EXPECT_FALSE(rm.hasEdge(1, 2));
  ASSERT_EQ(rm.neighbours(0).size(), 3u);
  EXPECT_EQ(rm.neighbours(0)[0], (RoadmapEdge{1, 5.0}));
  EXPECT_EQ(rm.neighbours(0)[1], (RoadmapEdge{3, 1.0}));
  EXPECT_EQ(rm.neighbours(0)[2], (RoadmapEdge{2, 2.0}));
  EXPECT_EQ(rm.neighbours(1)[0], (RoadmapEdge{0, 5.0}));
  EXPECT_TRUE(rm.removeEdge(3, 0));
  EXPECT_FALSE(rm.removeEdge(3, 0));
  EXPECT_EQ(rm.edgeCount(), 2u);
  ASSERT_EQ(rm.neighbours(0).size(), 2u);
  EXPECT_EQ(rm.neighbours(0)[1].to, 2);  // order of the rest kept
  EXPECT_TRUE(rm.neighbours(3).empty());
  EXPECT_THROW((void)rm.neighbours(4), std::out_of_range);
  EXPECT_THROW(rm.addEdge(0, 7), std::out_of_range);
  EXPECT_THROW(rm.addNode(Vec3(kInf, 0, 0)), std::invalid_argument);
  // The spatial index holds the nodes under their ids.
  EXPECT_EQ(rm.index().size(), 4u);
  EXPECT_EQ(rm.index().nearest(Vec3(2.9, 4.1, 0))->id, 1);
  EXPECT_EQ(rm.index().nearest(Vec3(0.6, 0, 0))->id, 3);
}

TEST(Roadmap, GainFlags) {
  Roadmap rm(std::make_unique<LinearNeighbors>());
  const NodeId a = rm.addNode(Vec3(1, 1, 1));
  EXPECT_TRUE(rm.node(a).needs_update);
  EXPECT_FALSE(rm.node(a).evaluated);
  EXPECT_TRUE(rm.node(a).yaw_gains.empty());
  rm.setGain(a, {1.0, 2.0, 3.0}, 6.0, 12.5);
  EXPECT_FALSE(rm.node(a).needs_update);
  EXPECT_TRUE(rm.node(a).evaluated);
  EXPECT_EQ(rm.node(a).gain, 6.0);
  EXPECT_EQ(rm.node(a).last_evaluated_time_s, 12.5);
  EXPECT_EQ(rm.node(a).yaw_gains.size(), 3u);
  rm.markNeedsUpdate(a);
  EXPECT_TRUE(rm.node(a).needs_update);
  EXPECT_EQ(rm.node(a).gain, 6.0);  // kept until re-evaluated
  rm.clear();
  EXPECT_EQ(rm.nodeCount(), 0u);
  EXPECT_EQ(rm.edgeCount(), 0u);
  EXPECT_TRUE(rm.index().empty());
  EXPECT_EQ(rm.addNode(Vec3(0, 0, 0)), 0);
}

// A random geometric graph: n nodes in a box, each pair joined with probability p.
Roadmap randomGraph(Rng& rng, int n, double p) {
  Roadmap rm;
  for (int i = 0; i < n; ++i) {
    rm.addNode(Vec3(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 3)));
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (rng.uniform() < p) rm.addEdge(i, j);
    }
  }
  return rm;
}

// All-pairs shortest paths over the directed edges `allowed` accepts.
std::vector<std::vector<double>> floydWarshall(const Roadmap& rm, const EdgeFilter& allowed) {
  const std::size_t n = rm.nodeCount();
  std::vector<std::vector<double>> d(n, std::vector<double>(n, kInf));
  for (std::size_t i = 0; i < n; ++i) {
    d[i][i] = 0.0;
    for (const RoadmapEdge& e : rm.neighbours(static_cast<NodeId>(i))) {
      if (!allowed || allowed(static_cast<NodeId>(i), e.to, e.length_m)) {
        d[i][static_cast<std::size_t>(e.to)] = e.length_m;
      }
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) d[i][j] = std::min(d[i][j], d[i][k] + d[k][j]);
    }
  }
  return d;
}

// The path is a chain of allowed roadmap edges from `from` to `to` whose lengths add to `length`.
void expectValidPath(const Roadmap& rm, const std::vector<NodeId>& path, NodeId from, NodeId to,
                     double length, const EdgeFilter& allowed) {
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path.front(), from);
  EXPECT_EQ(path.back(), to);
  double sum = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    ASSERT_TRUE(rm.hasEdge(path[i - 1], path[i]));
    const double l = (rm.node(path[i]).position_m - rm.node(path[i - 1]).position_m).norm();
    if (allowed) {
      EXPECT_TRUE(allowed(path[i - 1], path[i], l));
    }
    sum += l;
  }
  EXPECT_NEAR(sum, length, 1e-9);
}

void checkAgainstFloydWarshall(const Roadmap& rm, const EdgeFilter& filter) {
  const auto fw = floydWarshall(rm, filter);
  const auto n = static_cast<NodeId>(rm.nodeCount());
  for (NodeId s = 0; s < n; ++s) {
    const ShortestPathTree tree = dijkstra(rm, s, filter);
    ASSERT_EQ(tree.size(), rm.nodeCount());
    EXPECT_EQ(tree.start(), s);
    EXPECT_FALSE(tree.parent(s).has_value());
    for (NodeId g = 0; g < n; ++g) {
      const double want = fw[static_cast<std::size_t>(s)][static_cast<std::size_t>(g)];
      const auto a = astar(rm, s, g, filter);
      if (want == kInf) {
        EXPECT_FALSE(tree.reachable(g));
        EXPECT_EQ(tree.distance_m(g), kInf);
        EXPECT_TRUE(tree.pathTo(g).empty());
        EXPECT_FALSE(tree.parent(g).has_value());
        EXPECT_FALSE(a.has_value());
        continue;
      }
      ASSERT_TRUE(tree.reachable(g));
      EXPECT_NEAR(tree.distance_m(g), want, 1e-9);
      expectValidPath(rm, tree.pathTo(g), s, g, tree.distance_m(g), filter);
      ASSERT_TRUE(a.has_value()) << s << " -> " << g;
      EXPECT_NEAR(a->length_m, want, 1e-9);
      expectValidPath(rm, a->nodes, s, g, a->length_m, filter);
    }
  }
}

TEST(GraphSearch, DijkstraAndAStarMatchFloydWarshall) {
  Rng rng(21);
  for (int trial = 0; trial < 12; ++trial) {
    // Sparse graphs have several components; dense ones many alternative paths.
    const Roadmap rm = randomGraph(rng, 25, trial % 2 == 0 ? 0.08 : 0.3);
    checkAgainstFloydWarshall(rm, {});
  }
}

TEST(GraphSearch, FilterExcludesEdges) {
  Rng rng(5);
  for (int trial = 0; trial < 8; ++trial) {
    const Roadmap rm = randomGraph(rng, 20, 0.3);
    // Undirected exclusion of a random third of the edges...
    std::set<std::pair<NodeId, NodeId>> blocked;
    for (NodeId i = 0; i < 20; ++i) {
      for (const RoadmapEdge& e : rm.neighbours(i)) {
        if (i < e.to && rng.uniform() < 0.33) blocked.insert({i, e.to});
      }
    }
    const EdgeFilter undirected = [&blocked](NodeId a, NodeId b, double) {
      return blocked.count({std::min(a, b), std::max(a, b)}) == 0;
    };
    checkAgainstFloydWarshall(rm, undirected);
    // ...and a one-way filter (only moves towards higher z are allowed).
    const EdgeFilter upwards = [&rm](NodeId a, NodeId b, double) {
      return rm.node(b).position_m.z() >= rm.node(a).position_m.z();
    };
    checkAgainstFloydWarshall(rm, upwards);
  }
}

TEST(GraphSearch, FilterIsCalledLazilyAtMostOncePerEdgeDirection) {
  Rng rng(9);
  const Roadmap rm = randomGraph(rng, 40, 0.25);
  std::map<std::pair<NodeId, NodeId>, int> calls;
  const EdgeFilter counting = [&calls](NodeId a, NodeId b, double) {
    ++calls[{a, b}];
    return true;
  };
  (void)dijkstra(rm, 0, counting);
  for (const auto& [edge, count] : calls) EXPECT_EQ(count, 1);
  calls.clear();
  (void)astar(rm, 0, 39, counting);
  for (const auto& [edge, count] : calls) EXPECT_EQ(count, 1);
  EXPECT_LE(calls.size(), 2 * rm.edgeCount());
}

TEST(GraphSearch, DeterministicAndHandBuilt) {
  // A square 0-1-2-3 with two equal routes from 0 to 2: ties settle to the lower id (via 1).
  Roadmap rm;
  rm.addNode(Vec3(0, 0, 0));
  rm.addNode(Vec3(1, 0, 0));
  rm.addNode(Vec3(1, 1, 0));
  rm.addNode(Vec3(0, 1, 0));
  rm.addNode(Vec3(5, 5, 5));  // isolated
  rm.addEdge(0, 3);
  rm.addEdge(3, 2);
  rm.addEdge(0, 1);
  rm.addEdge(1, 2);
  const ShortestPathTree t = dijkstra(rm, 0);
  EXPECT_DOUBLE_EQ(t.distance_m(2), 2.0);
  EXPECT_EQ(t.pathTo(2), (std::vector<NodeId>{0, 1, 2}));
  EXPECT_EQ(t.pathTo(0), (std::vector<NodeId>{0}));
  EXPECT_FALSE(t.reachable(4));
  EXPECT_FALSE(t.reachable(17));
  const auto a = astar(rm, 0, 2);
  ASSERT_TRUE(a.has_value());
  EXPECT_DOUBLE_EQ(a->length_m, 2.0);
  EXPECT_FALSE(astar(rm, 0, 4).has_value());
  const auto self = astar(rm, 2, 2);
  ASSERT_TRUE(self.has_value());
  EXPECT_EQ(self->nodes, (std::vector<NodeId>{2}));
  EXPECT_EQ(self->length_m, 0.0);
  // Blocking 1-2 forces the other route.
  const EdgeFilter no12 = [](NodeId x, NodeId y, double) {
    return !((x == 1 && y == 2) || (x == 2 && y == 1));
  };
  EXPECT_EQ(dijkstra(rm, 0, no12).pathTo(2), (std::vector<NodeId>{0, 3, 2}));
  EXPECT_EQ(astar(rm, 0, 2, no12)->nodes, (std::vector<NodeId>{0, 3, 2}));
  EXPECT_THROW((void)dijkstra(rm, 9), std::out_of_range);
  EXPECT_THROW((void)astar(rm, 0, 9), std::out_of_range);
}

TEST(GraphSearch, MultiSourceDijkstraMatchesFloydWarshallWithOffsets) {
  Rng rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    const Roadmap rm = randomGraph(rng, 30, 0.12);
    const auto fw = floydWarshall(rm, {});
    std::vector<SearchSource> sources;
    for (int s = 0; s < 3; ++s)
      sources.push_back({static_cast<NodeId>(rng.uniformIndex(30)), rng.uniform(0.0, 4.0)});
    std::vector<double> seen_from;  // from_distance_m values the filter was given
    const ShortestPathTree tree =
        dijkstraFrom(rm, sources, [&](NodeId, NodeId, double, double from_distance_m) {
          seen_from.push_back(from_distance_m);
          return true;
        });
    for (NodeId v = 0; v < 30; ++v) {
      double expected = kInf;
      for (const SearchSource& s : sources)
        expected = std::min(
            expected,
            s.offset_m + fw[static_cast<std::size_t>(s.node)][static_cast<std::size_t>(v)]);
      if (expected == kInf) {
        EXPECT_FALSE(tree.reachable(v));
        continue;
      }
      ASSERT_TRUE(tree.reachable(v));
      EXPECT_NEAR(tree.distance_m(v), expected, 1e-9);
      // The path starts at a source whose offset plus the path length is the distance.
      const std::vector<NodeId> path = tree.pathTo(v);
      ASSERT_FALSE(path.empty());
      double offset = kInf;
      for (const SearchSource& s : sources)
        if (s.node == path.front()) offset = std::min(offset, s.offset_m);
      ASSERT_LT(offset, kInf) << "path does not start at a source";
      double len = 0.0;
      for (std::size_t i = 1; i < path.size(); ++i)
        len += (rm.node(path[i]).position_m - rm.node(path[i - 1]).position_m).norm();
      EXPECT_NEAR(offset + len, expected, 1e-9);
    }
    for (double d : seen_from) EXPECT_TRUE(std::isfinite(d));
  }
  EXPECT_THROW((void)dijkstraFrom(randomGraph(rng, 3, 1.0), {}), std::invalid_argument);
  EXPECT_THROW((void)dijkstraFrom(randomGraph(rng, 3, 1.0), {{0, -1.0}}), std::invalid_argument);
}

TEST(GraphSearch, EdgeCostsOrderTheSearchAndDistancesStayMetric) {
  // Oracle: Floyd-Warshall on the costs; the tree's distance is the metric length of the path it
  // returns, and the filter sees metric lengths too.
  Rng rng(33);
  for (int trial = 0; trial < 20; ++trial) {
    const Roadmap rm = randomGraph(rng, 30, 0.12);
    const auto factor = [&](NodeId from, NodeId to) {
      return 1.0 + 3.0 * std::fabs(std::sin(1.7 * from + 0.3 * to));  // asymmetric, in [1, 4]
    };
    const std::size_t n = rm.nodeCount();
    std::vector<std::vector<double>> fw(n, std::vector<double>(n, kInf));
    for (std::size_t i = 0; i < n; ++i) {
      fw[i][i] = 0.0;
      for (const RoadmapEdge& e : rm.neighbours(static_cast<NodeId>(i)))
        fw[i][static_cast<std::size_t>(e.to)] = e.length_m * factor(static_cast<NodeId>(i), e.to);
    }
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) fw[i][j] = std::min(fw[i][j], fw[i][k] + fw[k][j]);
    const auto start = static_cast<NodeId>(rng.uniformIndex(30));
    std::vector<std::pair<NodeId, double>> seen_from;  // (from, from_distance_m) per call
    const ShortestPathTree tree = dijkstraFrom(
        rm, {{start, 0.5}},
        [&](NodeId from, NodeId, double, double from_distance_m) {
          seen_from.emplace_back(from, from_distance_m);
          return true;
        },
        [&](NodeId from, NodeId to, double length_m) { return length_m * factor(from, to); });
    for (const auto& [from, d] : seen_from) EXPECT_NEAR(d, tree.distance_m(from), 1e-9);
    for (NodeId v = 0; v < 30; ++v) {
      const double expected = fw[static_cast<std::size_t>(start)][static_cast<std::size_t>(v)];
      if (expected == kInf) {
        EXPECT_FALSE(tree.reachable(v));
        continue;
      }
      ASSERT_TRUE(tree.reachable(v));
      EXPECT_NEAR(tree.cost(v), 0.5 + expected, 1e-9);
      const std::vector<NodeId> path = tree.pathTo(v);
      double len = 0.0, cost = 0.0;
      for (std::size_t i = 1; i < path.size(); ++i) {
        const double l = (rm.node(path[i]).position_m - rm.node(path[i - 1]).position_m).norm();
        len += l;
        cost += l * factor(path[i - 1], path[i]);
      }
      EXPECT_NEAR(cost, expected, 1e-9);
      EXPECT_NEAR(tree.distance_m(v), 0.5 + len, 1e-9);
    }
  }
  const Roadmap rm = randomGraph(rng, 5, 1.0);
  EXPECT_THROW((void)dijkstraFrom(rm, {{0, 0.0}}, {}, [](NodeId, NodeId, double) { return -1.0; }),
               std::invalid_argument);
  EXPECT_THROW(
      (void)dijkstraFrom(rm, {{0, 0.0}}, {}, [](NodeId, NodeId, double) { return std::nan(""); }),
      std::invalid_argument);
}

}  // namespace
}  // namespace dep
