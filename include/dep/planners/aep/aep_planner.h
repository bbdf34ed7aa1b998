#pragma once
/// @file The AEP baseline: Selin et al., "Efficient Autonomous Exploration Planning of
/// Large-Scale 3-D Environments", RA-L 2019, as its authors' code (mseln/aeplanner) does it: a
/// receding-horizon RRT with per-node best yaw, cached gains predicted by a Gaussian process,
/// and a frontier stage that flies to cached high-gain nodes. docs/baselines.md lists the facts
/// taken from that code.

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

/// Parameters of AepPlanner ("aep.*"); defaults from aeplanner's rpl_exploration/config.
struct AepParams {
  double max_sampling_radius_m = 10.0;  ///< local samples lie within this of the robot, default 10
  double extension_range_m = 1.0;       ///< steering step, default 1
  int initial_iterations = 15;          ///< nodes grown at least, default 15
  int cutoff_iterations = 30;  ///< at most, while no node scores above zero_gain, default 30
  double lambda = 0.75;        ///< score = parent + gain * exp(-lambda * edge length)
  /// Gain radius [m], default 4: the code's r_max is 5 m for a 5 m sensor; ours is capped at our
  /// 4 m camera.
  double gain_range_m = 4.0;
  /// A best local score at most this sends the robot to the frontiers [m^3], default 25.
  double zero_gain = 25.0;
  /// Cached nodes with a gain above this are frontiers [m^3], default 2: the paper ends the
  /// exploration when no target has a positive gain, and the code treats gains of 2 or less as
  /// spent (it re-evaluates only nodes above 2). The code's frontier request uses 16, which ended
  /// cafe seed 1 at 75 % coverage (docs/baselines.md).
  double frontier_gain = 2.0;
  /// A GP prediction with a posterior variance below this replaces ray casting, default 0.2.
  double sigma_threshold = 0.2;
  double gp_length_m = 1.0;    ///< squared-exponential length scale, default 1
  double gp_sigma_f = 1.0;     ///< signal sigma, default 1
  double gp_sigma_n = 0.1;     ///< noise sigma, default 0.1
  double gp_box_half_m = 2.0;  ///< training nodes lie in this box around the query, default 2
  double reevaluate_period_s =
      5.0;  ///< cached nodes near the robot are re-cast this often, default 5
  /// Cached nodes with a gain above this within 2 * gain_range_m (box) of the robot are re-cast
  /// [m^3], default 2.
  double reevaluate_min_gain = 2.0;
  int yaw_bins = 36;  ///< 10 degree bins, as the code's ray fan
  /// Frontiers tried, nearest first, when the paths to nearer ones are threatened, default 8.
  int max_global_candidates = 8;
  MotionModelParams motion;  ///< "motion.*"
  ThreatParams threat;       ///< "threat.*"

  /// Throws ConfigError naming `<prefix>.<field>`.
  void validate(const std::string& prefix = "aep") const;
  [[nodiscard]] static AepParams fromParams(const ParamSet& params);
  [[nodiscard]] ParamSet toParams() const;
};

/// AEP. Local stage, every plan(): an RRT from the robot (samples uniform in a sphere of
/// max_sampling_radius_m, inside the bounds and in known space; parent the cheapest node within
/// extension_range_m + 0.5 m of the sample, else the nearest; pulled back to extension_range_m;
/// the edge free for the robot box) of initial_iterations nodes, grown up to cutoff_iterations
/// while no node scores above zero_gain. A node's gain is the best hfov-wide sector of the unknown
/// volume around it within gain_range_m (GainEvaluator's per-yaw frustum counts, 10 degree bins,
/// times the voxel volume), its yaw that sector's heading; or, when the Gaussian process over the
/// cached nodes in a box around it is sure enough (posterior variance below sigma_threshold), its
/// predicted mean and the nearest cached node's yaw. Every ray-cast node is cached. Score: the
/// parent's score + gain * exp(-lambda * edge length). The robot flies the first edge of the best
/// branch; the branch is kept and re-evaluated next time.
///
/// Frontier stage, when the best score is at most zero_gain: every cached node with a gain above
/// frontier_gain is a goal, scored as in the paper by gain * exp(-lambda * path length), the path
/// the shortest free one (FreeSpaceSearch, in place of the code's RRT*); the robot flies to the
/// best-scoring one and ends on it facing its best sector, after which it is no longer a goal.
/// No cached node above frontier_gain: kComplete. Every reevaluate_period_s, cached nodes near the
/// robot are cast again, so frontiers that have been seen stop being frontiers.
///
/// Moving obstacles: the shared baseline rule (docs/baselines.md).
class AepPlanner : public ExplorationPlanner {
 public:
  explicit AepPlanner(const AepParams& params = {});

  [[nodiscard]] std::string name() const override { return "aep"; }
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
    double cost_m = 0.0;  // path length from the root
    double gain = 0.0;    // [m^3]
    double score = 0.0;
  };
  struct Cached {
    Vec3 position_m;
    double gain = 0.0;
    double yaw_rad = 0.0;
  };
  // The best-sector gain and its yaw, by ray casting (cached) or the GP.
  void nodeGain(const Vec3& p, double* gain, double* yaw, bool* cast);
  void castGain(const Vec3& p, double* gain, double* yaw) const;
  void addToCache(const Vec3& p, double gain, double yaw);
  PlanningResult frontierStage(const PlanningRequest& request, const TerminationCondition& stop);

  AepParams params_;
  PlanningContext context_;
  std::unique_ptr<GainEvaluator> gain_;
  std::unique_ptr<CollisionChecker> tight_;
  std::vector<Cached> cache_;
  KdTreeNeighbors cache_index_;
  double last_reevaluation_s_ = -1e9;
  std::vector<Node> tree_;
  std::vector<Pose> kept_branch_;
  std::vector<Pose> last_path_;
  int gp_predictions_ = 0;
  int casts_ = 0;
  bool ready_ = false;
};

}  // namespace dep
