#include "dep/planning/graph_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

namespace dep {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct QueueEntry {
  double key;
  NodeId id;
  // std::priority_queue is a max-heap: "greater" puts the smallest (key, id) on top.
  bool operator>(const QueueEntry& o) const { return key > o.key || (key == o.key && id > o.id); }
};

using MinQueue = std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<>>;

void checkNode(const Roadmap& roadmap, NodeId id) {
  if (!roadmap.contains(id)) throw std::out_of_range("graph search: no node " + std::to_string(id));
}

}  // namespace

bool ShortestPathTree::reachable(NodeId id) const {
  return id >= 0 && static_cast<std::size_t>(id) < distance_m_.size() &&
         distance_m_[static_cast<std::size_t>(id)] < kInf;
}

double ShortestPathTree::distance_m(NodeId id) const {
  return reachable(id) ? distance_m_[static_cast<std::size_t>(id)] : kInf;
}

double ShortestPathTree::cost(NodeId id) const {
  return reachable(id) ? cost_[static_cast<std::size_t>(id)] : kInf;
}

std::optional<NodeId> ShortestPathTree::parent(NodeId id) const {
  if (!reachable(id)) return std::nullopt;
  const NodeId p = parent_[static_cast<std::size_t>(id)];
  if (p == id) return std::nullopt;  // a source
  return p;
}

std::vector<NodeId> ShortestPathTree::pathTo(NodeId goal) const {
  std::vector<NodeId> path;
  if (!reachable(goal)) return path;
  for (NodeId n = goal;; n = parent_[static_cast<std::size_t>(n)]) {
    path.push_back(n);
    if (parent_[static_cast<std::size_t>(n)] == n) break;  // a source
  }
  std::reverse(path.begin(), path.end());
  return path;
}

ShortestPathTree dijkstra(const Roadmap& roadmap, NodeId start, const EdgeFilter& filter) {
  checkNode(roadmap, start);
  if (!filter) return dijkstraFrom(roadmap, {{start, 0.0}});
  return dijkstraFrom(roadmap, {{start, 0.0}},
                      [&filter](NodeId from, NodeId to, double length_m, double) {
                        return filter(from, to, length_m);
                      });
}

ShortestPathTree dijkstraFrom(const Roadmap& roadmap, const std::vector<SearchSource>& sources,
                              const TimedEdgeFilter& filter, const EdgeCost& cost) {
  if (sources.empty()) throw std::invalid_argument("graph search: no source");
  const std::size_t n = roadmap.nodeCount();
  ShortestPathTree tree;
  tree.start_ = sources.front().node;
  tree.distance_m_.assign(n, kInf);
  tree.cost_.assign(n, kInf);
  tree.parent_.resize(n);
  for (std::size_t i = 0; i < n; ++i) tree.parent_[i] = static_cast<NodeId>(i);
  std::vector<char> settled(n, 0);
  MinQueue open;
  for (const SearchSource& s : sources) {
    checkNode(roadmap, s.node);
    if (!(s.offset_m >= 0.0) || !std::isfinite(s.offset_m))
      throw std::invalid_argument("graph search: source offset must be finite and >= 0");
    const auto i = static_cast<std::size_t>(s.node);
    if (s.offset_m < tree.cost_[i]) {
      tree.cost_[i] = s.offset_m;
      tree.distance_m_[i] = s.offset_m;
      open.push({s.offset_m, s.node});
    }
  }
  while (!open.empty()) {
    const QueueEntry top = open.top();
    open.pop();
    const auto u = static_cast<std::size_t>(top.id);
    if (settled[u]) continue;  // a stale entry (lazy deletion)
    settled[u] = 1;
    for (const RoadmapEdge& e : roadmap.neighbours(top.id)) {
      const auto v = static_cast<std::size_t>(e.to);
      if (settled[v]) continue;
      double edge_cost = e.length_m;
      if (cost) {
        edge_cost = cost(top.id, e.to, e.length_m);
        if (!(edge_cost >= 0.0) || !std::isfinite(edge_cost))
          throw std::invalid_argument("graph search: edge cost must be finite and >= 0");
      }
      const double c = top.key + edge_cost;
      if (c >= tree.cost_[v]) continue;
      const double from_distance = tree.distance_m_[u];
      if (filter && !filter(top.id, e.to, e.length_m, from_distance)) continue;
      tree.cost_[v] = c;
      tree.distance_m_[v] = from_distance + e.length_m;
      tree.parent_[v] = top.id;
      open.push({c, e.to});
    }
  }
  return tree;
}

std::optional<GraphPath> astar(const Roadmap& roadmap, NodeId start, NodeId goal,
                               const EdgeFilter& filter) {
  checkNode(roadmap, start);
  checkNode(roadmap, goal);
  const std::size_t n = roadmap.nodeCount();
  const Vec3 goal_p = roadmap.node(goal).position_m;
  std::vector<double> g(n, kInf);
  std::vector<NodeId> parent(n);
  std::vector<char> closed(n, 0);
  MinQueue open;
  g[static_cast<std::size_t>(start)] = 0.0;
  parent[static_cast<std::size_t>(start)] = start;
  open.push({(roadmap.node(start).position_m - goal_p).norm(), start});
  while (!open.empty()) {
    const QueueEntry top = open.top();
    open.pop();
    const auto u = static_cast<std::size_t>(top.id);
    if (closed[u]) continue;
    closed[u] = 1;
    if (top.id == goal) {
      GraphPath path;
      path.length_m = g[u];
      for (NodeId k = goal;; k = parent[static_cast<std::size_t>(k)]) {
        path.nodes.push_back(k);
        if (k == start) break;
      }
      std::reverse(path.nodes.begin(), path.nodes.end());
      return path;
    }
    for (const RoadmapEdge& e : roadmap.neighbours(top.id)) {
      const auto v = static_cast<std::size_t>(e.to);
      if (closed[v]) continue;
      const double d = g[u] + e.length_m;
      if (d >= g[v]) continue;
      if (filter && !filter(top.id, e.to, e.length_m)) continue;
      g[v] = d;
      parent[v] = top.id;
      open.push({d + (roadmap.node(e.to).position_m - goal_p).norm(), e.to});
    }
  }
  return std::nullopt;
}

}  // namespace dep
