#pragma once
/// @file DEP's ESDF-based refinement (paper Sec. IV-D, Eq. 4-5): moves each intermediate waypoint
/// inside its local box to trade execution time against distance to obstacles.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dep/core/robot_params.h"
#include "dep/core/types.h"
#include "dep/geometry/camera_model.h"
#include "dep/geometry/trajectory_time.h"

namespace dep {

class CollisionChecker;
class Esdf;

/// The search method of the refinement. All of them are deterministic and bounded by
/// TrajectoryOptimizerParams::max_evaluations; docs/optimization.md has the comparison.
enum class OptimizerAlgorithm : std::uint8_t {
  /// Compass (pattern) search, one waypoint at a time: an "ESDF ascent" trial move, then the six
  /// axis moves at the current step (box half extents, halved whenever a sweep over all
  /// waypoints finds no improvement, down to min_step_m); constraints as an extreme barrier (an
  /// infeasible candidate is never accepted), collision checked only for candidates that would be
  /// accepted. The default: best objective per evaluation and per millisecond in bench_optimizer.
  kPatternSearch,
  /// NLopt GN_DIRECT_L over all coordinates at once (the reference code's choice), constraints as
  /// a x100 penalty. Deterministic (the non-randomised DIRECT-L draws no random numbers).
  kDirectL,
  /// NLopt LN_BOBYQA (quadratic-model trust region) with the same penalty.
  kBobyqa,
  /// NLopt LN_SBPLX (Subplex: Nelder-Mead on subspaces) with the same penalty.
  kSubplex,
  /// NLopt LN_COBYLA (linear-approximation trust region) with the same penalty.
  kCobyla,
};

/// "pattern_search", "direct_l", "bobyqa", "subplex", "cobyla".
[[nodiscard]] std::string_view toString(OptimizerAlgorithm algorithm);
/// The algorithm named `name` (as toString() spells it), or nothing.
[[nodiscard]] std::optional<OptimizerAlgorithm> optimizerAlgorithmFromString(std::string_view name);

/// Parameters of the refinement.
struct TrajectoryOptimizerParams {
  double weight_time = 0.5;      ///< w_t >= 0, default 0.5
  double weight_distance = 0.5;  ///< w_d >= 0, default 0.5 (w_t + w_d must be > 0)
  /// Half side of each waypoint's local box [m], default 0.25 (the paper's [0.5, 0.5, 0.5] m box),
  /// each component in (0, 5].
  Vec3 box_half_m{0.25, 0.25, 0.25};
  /// Objective evaluations allowed per call (the paper's N_opt), default 200, in [1, 1000000].
  /// Every candidate counts, also those rejected by the cheap sensor / minimum-distance checks.
  int max_evaluations = 200;
  /// Minimum length of every segment of the refined path [m] (the paper's D condition), default
  /// 0.5, >= 0; a segment already shorter in the input must not get shorter.
  double min_segment_m = 0.5;
  /// Obstacle distances are capped at this value when averaged [m], default 1.0, > 0, so open
  /// space is not penalised (the reference's 2 m cut-off rewarded hugging walls).
  double distance_cap_m = 1.0;
  /// The search method, default kPatternSearch (see OptimizerAlgorithm).
  OptimizerAlgorithm algorithm = OptimizerAlgorithm::kPatternSearch;
  /// Smallest move [m], default 0.02, > 0: the pattern search stops when its step falls below it;
  /// the NLopt local methods use it as their absolute x tolerance (DIRECT-L ignores it).
  double min_step_m = 0.02;

  /// Throws ConfigError naming the field (prefixed by `prefix`).
  void validate(const std::string& prefix = "optimizer") const;
};

/// What one refinement did. Ratios compare the returned path with the input (both with the
/// intermediate yaws set to the direction of travel); all are 1 when the input comes back.
struct OptimizationResult {
  std::vector<Pose> waypoints;  ///< the refined path (the input, verbatim, when not improved)
  bool improved = false;        ///< true if the objective went down (waypoints differ from input)
  /// False if the input itself breaks a constraint that cannot be relaxed (a segment not
  /// collision-free, or a non-finite coordinate); then nothing is tried and the input comes back.
  bool input_feasible = true;
  double time_ratio = 1.0;         ///< T_opt / T_non (execution time, from the motion model)
  double length_ratio = 1.0;       ///< L_opt / L_non
  double distance_ratio = 1.0;     ///< D_opt / D_non (mean capped ESDF distance along the path)
  double initial_objective = 0.0;  ///< F of the input (= w_t + w_d by the normalisation)
  double objective = 0.0;          ///< F of the returned path (<= initial_objective)
  int evaluations = 0;             ///< objective evaluations used (<= max_evaluations)
};

/// Refines a waypoint path: the first (start) and last (goal) waypoints and the goal's yaw stay
/// fixed; every intermediate waypoint moves within its local box (input position +/- box_half_m),
/// and intermediate yaws are recomputed as the direction of travel of the outgoing segment (the
/// previous waypoint's yaw when that segment is vertical). Minimises
///   F = w_t * T / T0 + w_d * D0 / D
/// (T: motion-model execution time from rest at the start, estimateTrajectoryTime_s; D: mean of
/// min(max(ESDF, 0), distance_cap_m) over points sampled along every segment at most one map
/// resolution apart; T0 / D0 those of the input) subject to, for every segment i (waypoint i to
/// i + 1):
///  - collision: CollisionChecker::segmentFree (exact);
///  - sensor: length <= sensor range_m and elevation |atan2(dz, horizontal)| <= vfov_deg / 2, so
///    the next waypoint is inside the camera's view when the vehicle faces the direction of travel;
///  - minimum distance: length >= min_segment_m.
/// A sensor or minimum-distance limit the input segment already breaks is loosened to the input's
/// own value for that segment (it must not get worse), so the input is always feasible unless it
/// collides. Constraints are hard: the result never breaks them, and it is the input verbatim when
/// no feasible candidate with a lower F was found. Deterministic (no randomness, no wall clock);
/// const and safe to call concurrently, but not during map or ESDF updates.
class TrajectoryOptimizer {
 public:
  /// All references must outlive the optimiser. Throws ConfigError for bad params (robot.*,
  /// motion.*, sensor.*, optimizer.*).
  TrajectoryOptimizer(const CollisionChecker& collision, const Esdf& esdf, const RobotParams& robot,
                      const MotionModelParams& motion, const CameraParams& sensor,
                      const TrajectoryOptimizerParams& params = {});
  /// Refines `waypoints` (>= 3 for anything to move; shorter paths come back unchanged). The
  /// vehicle is assumed at rest at waypoints.front(). Cost: at most max_evaluations evaluations,
  /// each O(path length / resolution) plus the collision sweeps of the changed segments.
  [[nodiscard]] OptimizationResult optimize(const std::vector<Pose>& waypoints) const;
  /// The parameters (validated).
  [[nodiscard]] const TrajectoryOptimizerParams& params() const { return params_; }

 private:
  const CollisionChecker& collision_;
  const Esdf& esdf_;
  RobotParams robot_;
  MotionModelParams motion_;
  CameraParams sensor_;
  TrajectoryOptimizerParams params_;
};

}  // namespace dep
