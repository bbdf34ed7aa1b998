#pragma once
/// @file An incrementally grown, undirected roadmap (PRM graph) with per-node gains and a spatial
/// index of its nodes.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "dep/core/types.h"
#include "dep/planning/nearest_neighbors.h"

namespace dep {

/// Identifier of a roadmap node: its position in insertion order (0, 1, 2, ...).
using NodeId = std::int32_t;

/// One roadmap vertex and its exploration gain.
struct RoadmapNode {
  NodeId id = 0;
  Vec3 position_m = Vec3::Zero();  ///< world frame [m]; fixed once the node is added
  /// Gain of a camera pointing at each yaw bin (bin b at yaw b * 2*pi / size()); empty until the
  /// node is first evaluated.
  std::vector<double> yaw_gains;
  double gain = 0.0;         ///< total gain over 360 degrees of yaw (paper Eq. 1)
  bool needs_update = true;  ///< the map changed near the node since its gain was computed
  bool evaluated = false;    ///< the gain was computed at least once
  /// Simulated time of the last evaluation [s]; -infinity before the first.
  double last_evaluated_time_s = -std::numeric_limits<double>::infinity();
};

/// One half of an undirected edge, stored at both end nodes.
struct RoadmapEdge {
  NodeId to = 0;
  double length_m = 0.0;  ///< Euclidean distance between the end nodes [m]
  friend bool operator==(const RoadmapEdge&, const RoadmapEdge&) = default;
};

/// Nodes with positions and gains, undirected edges weighted by their Euclidean length, and a
/// nearest-neighbour index over the node positions. Iteration order is deterministic: nodes in id
/// order, each node's edges in the order they were added. Not thread-safe for writes; const
/// queries may run concurrently.
class Roadmap {
 public:
  /// An empty roadmap indexing its nodes with `index` (a KdTreeNeighbors when null). The index
  /// must be empty.
  explicit Roadmap(std::unique_ptr<NearestNeighbors> index = nullptr);
  /// Movable (not copyable: it owns its spatial index).
  Roadmap(Roadmap&&) noexcept;
  Roadmap& operator=(Roadmap&&) noexcept;
  ~Roadmap();

  /// Adds a node at `position_m` (finite) and returns its id (== the previous nodeCount()).
  NodeId addNode(const Vec3& position_m);
  /// Connects `a` and `b` with an edge of their Euclidean length. Returns false (and changes
  /// nothing) if the edge exists or a == b. Throws std::out_of_range for an unknown id. O(degree).
  bool addEdge(NodeId a, NodeId b);
  /// Removes the edge between `a` and `b`; returns false if there was none. O(degree).
  bool removeEdge(NodeId a, NodeId b);
  /// True if `a` and `b` are connected. O(degree of a).
  [[nodiscard]] bool hasEdge(NodeId a, NodeId b) const;
  /// The edges at `id`, in the order they were added. Throws std::out_of_range for an unknown id.
  [[nodiscard]] const std::vector<RoadmapEdge>& neighbours(NodeId id) const;
  /// The node `id`. Throws std::out_of_range for an unknown id.
  [[nodiscard]] const RoadmapNode& node(NodeId id) const;
  /// All nodes, indexed by id.
  [[nodiscard]] const std::vector<RoadmapNode>& nodes() const { return nodes_; }
  /// True if `id` names a node.
  [[nodiscard]] bool contains(NodeId id) const {
    return id >= 0 && static_cast<std::size_t>(id) < nodes_.size();
  }
  /// Number of nodes (ids are 0 .. nodeCount() - 1).
  [[nodiscard]] std::size_t nodeCount() const { return nodes_.size(); }
  /// Number of undirected edges.
  [[nodiscard]] std::size_t edgeCount() const { return edge_count_; }
  /// The spatial index of the node positions (ids are NodeIds).
  [[nodiscard]] const NearestNeighbors& index() const { return *index_; }

  /// Stores an evaluated gain: sets yaw_gains, gain and last_evaluated_time_s, marks the node
  /// evaluated and up to date.
  void setGain(NodeId id, std::vector<double> yaw_gains, double gain, double time_s);
  /// Flags `id` as needing a gain update (its stored gain is kept until re-evaluated).
  void markNeedsUpdate(NodeId id);
  /// Removes every node and edge (the index too).
  void clear();

 private:
  void check(NodeId id) const;
  RoadmapNode& at(NodeId id);
  [[nodiscard]] const RoadmapNode& at(NodeId id) const;

  std::vector<RoadmapNode> nodes_;
  std::vector<std::vector<RoadmapEdge>> adjacency_;
  std::size_t edge_count_ = 0;
  std::unique_ptr<NearestNeighbors> index_;
};

}  // namespace dep
