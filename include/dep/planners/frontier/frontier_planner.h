#pragma once
/// @file The frontier baseline: Yamauchi's frontier-based exploration (CIRA 1997) in 3D. Go to the
/// nearest reachable frontier, look around, choose again. docs/baselines.md says what was chosen
/// where the paper is open.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dep/geometry/trajectory_time.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/exploration_planner.h"
#include "dep/planning/obstacle_predictor.h"
#include "dep/planning/param_set.h"

namespace dep {

/// Parameters of FrontierPlanner ("frontier.*" in a params file).
struct FrontierParams {
  /// Smallest frontier cluster kept [voxels], default 5: Yamauchi drops frontier regions smaller
  /// than the robot; the robot's 0.4 x 0.4 m cross-section is 4 voxels of frontier surface.
  int min_cluster_voxels = 5;
  /// A goal is a voxel where the robot fits within this path distance through free space of a
  /// frontier voxel [m], default 1.0 (a quarter of the camera range: close enough to see into
  /// the unknown beyond it, far enough to fit in a doorway's free space).
  double view_distance_m = 1.0;
  /// After the look-around at a reached goal, the frontier voxels within this distance that were
  /// in its view (inside the vertical field of view, free line of sight) but are still frontier
  /// are dropped for good [m], default 2.0 (half the camera range): their unknown neighbour
  /// cannot be seen from there (under furniture, a surface seen edge-on), and coming back for
  /// them would loop for ever.
  double visited_radius_m = 2.0;
  /// A goal counts as reached when the robot plans again within this of it [m], default 0.5.
  double reached_radius_m = 0.5;
  /// Turn a full circle at every goal (Yamauchi's robot took a 360 degree sonar scan), default
  /// true.
  bool look_around = true;
  /// No full turn at a goal within this of the last one [m], default 1.0 (a quarter of the camera
  /// range): the last turn saw what it would see; the robot then only faces the cluster.
  double look_around_spacing_m = 1.0;
  /// Clusters tried, nearest first, when the paths to nearer ones are threatened by a tracked
  /// person, default 8.
  int max_candidates = 8;
  MotionModelParams motion;  ///< "motion.*": the vehicle model for timing and the flown profile
  ThreatParams threat;       ///< "threat.*": how trajectories are checked against tracked people

  /// Throws ConfigError naming `<prefix>.<field>`.
  void validate(const std::string& prefix = "frontier") const;
  /// Reads "frontier.*" keys (without the prefix) over the defaults; unknown keys are an error.
  [[nodiscard]] static FrontierParams fromParams(const ParamSet& params);
  /// Every field as a dotted key.
  [[nodiscard]] ParamSet toParams() const;
};

/// Frontier exploration in 3D.
///
/// Every plan(): frontier voxels are the known-free voxels with an unknown face neighbour
/// (6-neighbourhood, so a frontier is a surface one voxel thick, not a diagonal halo); they are
/// clustered by 26-connectivity and clusters smaller than min_cluster_voxels are dropped. Each
/// free voxel within view_distance_m (path through free space) of a cluster is labelled with the
/// nearest cluster. One Dijkstra from the robot over the voxels where the robot box fits
/// (FreeSpaceSearch) stops at the first labelled voxel: the nearest reachable frontier, by path
/// length. The path there is shortened (line of sight), flown facing the direction of travel,
/// ends facing the cluster's centroid, and turns a full circle (look_around). No reachable
/// frontier: kComplete.
///
/// Moving obstacles (not in Yamauchi's paper; the same rule for every baseline, so that the
/// comparison isolates the exploration strategy): every trajectory's flown motion is checked
/// against the tracked people; a threatened one is skipped for the next-nearest cluster (up to
/// max_candidates), and when none is safe the answer is kNoSafePath (the session stops the
/// vehicle). A replan (the session saw a threat) is an ordinary iteration.
class FrontierPlanner : public ExplorationPlanner {
 public:
  explicit FrontierPlanner(const FrontierParams& params = {});

  [[nodiscard]] std::string name() const override { return "frontier"; }
  void setup(const PlanningContext& context) override;
  PlanningResult plan(const PlanningRequest& request, const TerminationCondition& stop) override;
  void clear() override;
  void plannerData(PlannerData& data) const override;
  [[nodiscard]] PlannerSpecs specs() const override;
  [[nodiscard]] ParamSet effectiveParams() const override { return params_.toParams(); }

 private:
  struct Cluster {
    Vec3 centroid_m = Vec3::Zero();
    int voxels = 0;
  };

  FrontierParams params_;
  PlanningContext context_;
  std::unique_ptr<CollisionChecker> tight_;  // the bare box, for the flown motion
  bool ready_ = false;
  std::vector<Cluster> clusters_;          // of the last plan()
  std::vector<std::uint8_t> dropped_;      // per voxel: a frontier a look-around left unresolved
  std::vector<std::int64_t> goal_voxels_;  // the frontier voxels the current goal is for
  std::optional<Vec3> last_goal_;
  std::optional<Vec3> last_turn_;  // where the last full turn was
  std::vector<Pose> last_path_;
};

}  // namespace dep
