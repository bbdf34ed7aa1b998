#include "dep/planning/roadmap.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace dep {

Roadmap::Roadmap(std::unique_ptr<NearestNeighbors> index) : index_(std::move(index)) {
  if (!index_) index_ = std::make_unique<KdTreeNeighbors>();
  if (!index_->empty()) throw std::invalid_argument("Roadmap: the spatial index must be empty");
}

Roadmap::Roadmap(Roadmap&&) noexcept = default;
Roadmap& Roadmap::operator=(Roadmap&&) noexcept = default;
Roadmap::~Roadmap() = default;

void Roadmap::check(NodeId id) const {
  if (!contains(id)) throw std::out_of_range("Roadmap: no node " + std::to_string(id));
}

RoadmapNode& Roadmap::at(NodeId id) {
  if (!contains(id)) throw std::out_of_range("Roadmap: no node " + std::to_string(id));
  return nodes_[static_cast<std::size_t>(id)];
}

const RoadmapNode& Roadmap::at(NodeId id) const {
  if (!contains(id)) throw std::out_of_range("Roadmap: no node " + std::to_string(id));
  return nodes_[static_cast<std::size_t>(id)];
}

NodeId Roadmap::addNode(const Vec3& position_m) {
  if (!position_m.allFinite()) throw std::invalid_argument("Roadmap: node position not finite");
  const auto id = static_cast<NodeId>(nodes_.size());
  index_->add(id, position_m);
  RoadmapNode n;
  n.id = id;
  n.position_m = position_m;
  nodes_.push_back(std::move(n));
  adjacency_.emplace_back();
  return id;
}

bool Roadmap::addEdge(NodeId a, NodeId b) {
  const RoadmapNode& na = at(a);
  const RoadmapNode& nb = at(b);
  if (a == b || hasEdge(a, b)) return false;
  const double length = (na.position_m - nb.position_m).norm();
  adjacency_[static_cast<std::size_t>(a)].push_back({b, length});
  adjacency_[static_cast<std::size_t>(b)].push_back({a, length});
  ++edge_count_;
  return true;
}

bool Roadmap::removeEdge(NodeId a, NodeId b) {
  check(a);
  check(b);
  auto& ea = adjacency_[static_cast<std::size_t>(a)];
  auto& eb = adjacency_[static_cast<std::size_t>(b)];
  const auto ia =
      std::find_if(ea.begin(), ea.end(), [b](const RoadmapEdge& e) { return e.to == b; });
  if (ia == ea.end()) return false;
  // erase (not swap-and-pop) keeps the remaining edges in insertion order.
  ea.erase(ia);
  eb.erase(std::find_if(eb.begin(), eb.end(), [a](const RoadmapEdge& e) { return e.to == a; }));
  --edge_count_;
  return true;
}

bool Roadmap::hasEdge(NodeId a, NodeId b) const {
  check(a);
  check(b);
  const auto& ea = adjacency_[static_cast<std::size_t>(a)];
  return std::any_of(ea.begin(), ea.end(), [b](const RoadmapEdge& e) { return e.to == b; });
}

const std::vector<RoadmapEdge>& Roadmap::neighbours(NodeId id) const {
  check(id);
  return adjacency_[static_cast<std::size_t>(id)];
}

const RoadmapNode& Roadmap::node(NodeId id) const { return at(id); }

void Roadmap::setGain(NodeId id, std::vector<double> yaw_gains, double gain, double time_s) {
  RoadmapNode& n = at(id);
  n.yaw_gains = std::move(yaw_gains);
  n.gain = gain;
  n.last_evaluated_time_s = time_s;
  n.evaluated = true;
  n.needs_update = false;
}

void Roadmap::markNeedsUpdate(NodeId id) { at(id).needs_update = true; }

void Roadmap::clear() {
  nodes_.clear();
  adjacency_.clear();
  edge_count_ = 0;
  index_->clear();
}

}  // namespace dep
