#pragma once
/// @file The RH-NBV baseline: Bircher et al., "Receding Horizon Next-Best-View Planner for 3D
/// Exploration", ICRA 2016, as its authors' code (ethz-asl/nbvplanner) does it. docs/baselines.md
/// lists the facts taken from that code.

#include <memory>
#include <string>
#include <vector>

#include "dep/geometry/trajectory_time.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/exploration_planner.h"
#include "dep/planning/gain_evaluator.h"
#include "dep/planning/nearest_neighbors.h"
#include "dep/planning/obstacle_predictor.h"
#include "dep/planning/param_set.h"

namespace dep {

/// Parameters of RhNbvPlanner ("rhnbv.*"); defaults from nbvplanner's exploration.yaml.
struct RhNbvParams {
  double extension_range_m = 1.0;  ///< tree/extension_range, default 1
  int initial_iterations = 15;     ///< tree/initial_iterations: nodes grown at least, default 15
  /// tree/cuttoff_iterations: nodes grown at most while no node has gain; then exploration is
  /// declared complete, default 200.
  int cutoff_iterations = 200;
  double degressive_coeff = 0.5;  ///< gain/degressive_coeff: lambda of exp(-lambda d), default 0.5
  /// gain/range [m], default 1.5 (below our 4 m camera, as in the authors' 1.5 m for 5 m).
  double gain_range_m = 1.5;
  double zero_gain = 0.0;  ///< gain/zero: a best gain above this stops the growth, default 0
  double overshoot_m =
      0.5;            ///< system/bbx/overshoot: free space required beyond a node, default 0.5
  int yaw_bins = 32;  ///< resolution of the per-yaw gain the node's yaw is read from
  /// Failed samples allowed per added node before the robot goes back to the previous root
  /// (the code's getPathBackToPrevious), default 1000.
  int max_failed_samples_per_node = 1000;
  MotionModelParams motion;  ///< "motion.*"
  ThreatParams threat;       ///< "threat.*"

  /// Throws ConfigError naming `<prefix>.<field>`.
  void validate(const std::string& prefix = "rhnbv") const;
  [[nodiscard]] static RhNbvParams fromParams(const ParamSet& params);
  [[nodiscard]] ParamSet toParams() const;
};

/// RH-NBV: each plan() grows a random tree from the robot in known free space, scores each node by
/// the unknown volume its camera would see, discounted along the branch, and flies only the first
/// edge of the best branch (receding horizon); the rest of that branch seeds the next tree.
///
/// Growth: a sample is uniform in the sphere around the root whose radius is the exploration
/// bounds' diagonal, inside the bounds shrunk by half the robot box; it is joined to its nearest
/// tree node (kd-tree), pulled back to extension_range_m; the edge, extended by overshoot_m, must
/// be known free for the robot box (unknown counts as blocked); the node's yaw is uniform random.
/// Gain: the unknown voxels (weight 1; free and occupied count 0) a camera at the node's pose
/// sees within gain_range_m, rays blocked only by occupied voxels (GainEvaluator, pinhole frustum,
/// interpolated at the node's yaw), times the voxel volume [m^3]; accumulated as
/// gain(parent) + gain * exp(-degressive_coeff * distance from the root along the tree).
/// The tree grows until it has initial_iterations nodes and a best accumulated gain above
/// zero_gain; past cutoff_iterations nodes without that, kComplete. Too many failed samples: the
/// robot flies back to the previous root.
///
/// Moving obstacles (the rule every baseline follows, docs/baselines.md): the first edges of the
/// best nodes are tried best first; a threatened one is skipped; none safe: kNoSafePath.
class RhNbvPlanner : public ExplorationPlanner {
 public:
  explicit RhNbvPlanner(const RhNbvParams& params = {});

  [[nodiscard]] std::string name() const override { return "rhnbv"; }
  void setup(const PlanningContext& context) override;
  PlanningResult plan(const PlanningRequest& request, const TerminationCondition& stop) override;
  void clear() override;
  void plannerData(PlannerData& data) const override;
  [[nodiscard]] PlannerSpecs specs() const override;
  [[nodiscard]] ParamSet effectiveParams() const override { return params_.toParams(); }

 private:
  struct Node {
    Pose pose;
    int parent = -1;
    double distance_m = 0.0;  // from the root along the tree
    double gain = 0.0;        // this node's own gain [m^3]
    double score = 0.0;       // accumulated, discounted gain
  };
  // Adds a node joined to its nearest tree node; false if the edge is not free.
  bool addNode(const Vec3& target, double yaw, std::vector<Node>& tree, NearestNeighbors& nn,
               int& best) const;

  RhNbvParams params_;
  PlanningContext context_;
  std::unique_ptr<GainEvaluator> gain_;
  std::unique_ptr<CollisionChecker> tight_;
  std::vector<Node> tree_;            // the last tree, for plannerData
  std::vector<Pose> kept_branch_;     // the best branch beyond its first edge, root side first
  std::vector<Vec3> previous_roots_;  // where the robot planned from before
  std::vector<Pose> last_path_;
  bool ready_ = false;
};

}  // namespace dep
