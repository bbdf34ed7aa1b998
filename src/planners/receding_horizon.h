#pragma once
// The receding-horizon step RH-NBV and AEP share (internal to the planners library): of the
// tree's nodes with a score above a threshold, best first, the first one whose branch's first
// edge is safe to fly; that edge is flown and the rest of its branch kept for the next tree.

#include <algorithm>
#include <optional>
#include <vector>

#include "dep/core/types.h"
#include "dep/geometry/trajectory_time.h"

namespace dep::detail {

struct FirstEdge {
  int goal = 0;               // the best node whose first edge is safe
  std::vector<Pose> poses;    // the robot, then the root's child on the goal's branch
  TrajectoryProfile profile;  // as flown
  std::vector<Pose> kept;     // the branch beyond its first edge, root side first
};

/// `tree[0]` is the root; Node has `pose`, `parent` (-1 for the root) and `score`. `safe(poses)`
/// returns the flown profile of a candidate, or nothing when it is not safe. Ties keep the
/// tree's order.
template <typename Node, typename Safe>
std::optional<FirstEdge> bestSafeFirstEdge(const std::vector<Node>& tree, double min_score,
                                           const Pose& robot, Safe safe) {
  std::vector<int> order;
  for (int i = 1; i < static_cast<int>(tree.size()); ++i) {
    if (tree[static_cast<std::size_t>(i)].score > min_score) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return tree[static_cast<std::size_t>(a)].score > tree[static_cast<std::size_t>(b)].score;
  });
  for (const int goal : order) {
    std::vector<int> branch;  // goal back to the root's child
    for (int k = goal; k > 0; k = tree[static_cast<std::size_t>(k)].parent) branch.push_back(k);
    FirstEdge e;
    e.goal = goal;
    e.poses = {robot, tree[static_cast<std::size_t>(branch.back())].pose};
    auto profile = safe(e.poses);
    if (!profile) continue;
    e.profile = *profile;
    for (auto it = branch.rbegin() + 1; it != branch.rend(); ++it) {
      e.kept.push_back(tree[static_cast<std::size_t>(*it)].pose);
    }
    return e;
  }
  return std::nullopt;
}

}  // namespace dep::detail
