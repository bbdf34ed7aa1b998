#pragma once
/// @file Shortest paths on a Roadmap: Dijkstra from one start to every node (one search serves all
/// goal candidates) and A* to a single goal, both with an optional edge filter.

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "dep/planning/roadmap.h"

namespace dep {

/// Decides whether the search may use the edge from `from` to `to` (of length `length_m`); an
/// empty filter allows every edge. Called at most once per edge direction per search, lazily (only
/// for edges the search reaches), so it may be expensive (e.g. a collision re-check).
using EdgeFilter = std::function<bool(NodeId from, NodeId to, double length_m)>;

/// Like EdgeFilter, also given the shortest distance from the search's sources to `from` (final
/// when the filter is called), e.g. to estimate when the robot would fly the edge.
using TimedEdgeFilter =
    std::function<bool(NodeId from, NodeId to, double length_m, double from_distance_m)>;

/// The cost of traversing the edge from `from` to `to` (of length `length_m`): finite and >= 0.
/// An empty function makes the cost the length. Searches order by cost and still report the
/// metric length of the cheapest path.
using EdgeCost = std::function<double(NodeId from, NodeId to, double length_m)>;

/// A start of a multi-source search: a node and the distance already travelled to reach it.
struct SearchSource {
  NodeId node = 0;
  double offset_m = 0.0;  ///< >= 0
};

/// The result of a single-source search: shortest distances and the tree of shortest paths.
class ShortestPathTree {
 public:
  /// An empty tree (no start, nothing reachable).
  ShortestPathTree() = default;

  /// The node the search started from (the first source of a multi-source search).
  [[nodiscard]] NodeId start() const { return start_; }
  /// Number of nodes the tree covers (the roadmap's node count at search time).
  [[nodiscard]] std::size_t size() const { return distance_m_.size(); }
  /// True if `id` is reachable from the start (false for an id outside the tree).
  [[nodiscard]] bool reachable(NodeId id) const;
  /// Length of the cheapest path from the start [m] (the shortest one when the search had no
  /// edge cost); +infinity if unreachable or unknown.
  [[nodiscard]] double distance_m(NodeId id) const;
  /// Cost of the cheapest path from the start (its length when the search had no edge cost);
  /// +infinity if unreachable or unknown.
  [[nodiscard]] double cost(NodeId id) const;
  /// The predecessor of `id` on its shortest path; nothing for sources and unreachable nodes.
  [[nodiscard]] std::optional<NodeId> parent(NodeId id) const;
  /// The nodes from the start (the source the path begins at) to `goal` (both included); empty if
  /// `goal` is unreachable.
  [[nodiscard]] std::vector<NodeId> pathTo(NodeId goal) const;
  /// All distances, indexed by node id (+infinity where unreachable).
  [[nodiscard]] const std::vector<double>& distances_m() const { return distance_m_; }

 private:
  friend ShortestPathTree dijkstraFrom(const Roadmap&, const std::vector<SearchSource>&,
                                       const TimedEdgeFilter&, const EdgeCost&);
  NodeId start_ = 0;
  std::vector<double> distance_m_;
  std::vector<double> cost_;
  std::vector<NodeId> parent_;  // the node itself for sources and unreachable nodes
};

/// Dijkstra's algorithm from `start` over the edges `filter` allows. Ties are settled in node id
/// order, so the result is deterministic. Throws std::out_of_range for an unknown start.
/// O((V + E) log V).
[[nodiscard]] ShortestPathTree dijkstra(const Roadmap& roadmap, NodeId start,
                                        const EdgeFilter& filter = {});

/// Dijkstra from several sources at once, each starting at its offset (a virtual start joined to
/// every source; offsets count as both length and cost), over the edges `filter` allows, ordered
/// by `cost` (the length if empty). The filter's from_distance_m is the metric length of the
/// cheapest path to `from`. Deterministic (ties by node id). Throws std::out_of_range for an
/// unknown source, std::invalid_argument for no source, a negative or non-finite offset, or an
/// edge cost that is negative or not finite. O((V + E) log V).
[[nodiscard]] ShortestPathTree dijkstraFrom(const Roadmap& roadmap,
                                            const std::vector<SearchSource>& sources,
                                            const TimedEdgeFilter& filter = {},
                                            const EdgeCost& cost = {});

/// A path through the roadmap.
struct GraphPath {
  std::vector<NodeId> nodes;  ///< from the start to the goal, both included
  double length_m = 0.0;      ///< sum of the edge lengths [m]
};

/// A* from `start` to `goal` over the edges `filter` allows, with the Euclidean distance to the
/// goal as heuristic (consistent, since edge lengths are Euclidean, so the path is shortest).
/// Nothing if the goal is unreachable. Throws std::out_of_range for unknown ids.
[[nodiscard]] std::optional<GraphPath> astar(const Roadmap& roadmap, NodeId start, NodeId goal,
                                             const EdgeFilter& filter = {});

}  // namespace dep
