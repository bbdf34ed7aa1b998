#pragma once
/// @file The one interface every exploration planner implements (DEP, RH-NBV, AEP, Frontier,
/// Oracle), modelled on OMPL's Planner: setup / plan / clear / plannerData / specs, typed status.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/core/clock.h"
#include "dep/core/log.h"
#include "dep/core/rng.h"
#include "dep/core/robot_params.h"
#include "dep/core/types.h"
#include "dep/geometry/camera_model.h"
#include "dep/planning/param_set.h"

namespace dep {

class OccupancyMap;
class Esdf;
class CollisionChecker;
class ObstaclePredictor;
struct MapUpdate;
struct TruthGrid;
struct ObservableSet;

/// A trajectory: waypoints with yaw, flown in order by the vehicle (which translates and yaws at
/// the same time). The first waypoint is the start (the current pose).
struct Trajectory {
  std::vector<Pose> waypoints;
  double expected_time_s = 0.0;  ///< from the vehicle time model
  double score = 0.0;            ///< planner-specific (DEP: gain per second)
  [[nodiscard]] bool empty() const { return waypoints.size() < 2; }
  /// Sum of segment lengths [m].
  [[nodiscard]] double length_m() const;
};

/// Outcome of one planning call. Planning failure is a status, never an exception.
enum class PlanningStatus {
  kTrajectory,   ///< a trajectory to fly
  kComplete,     ///< nothing left worth exploring: exploration is finished
  kNoSafePath,   ///< no collision-free (or threat-free) path exists now; stop or back away
  kNoProgress,   ///< nothing to do this time (e.g. map too small yet); try again after sensing
  kTimeout,      ///< the termination condition fired before a trajectory was found
  kInvalidStart  ///< the current pose is not valid (in collision or outside known free space)
};

/// "trajectory", "complete", "no_safe_path", "no_progress", "timeout", "invalid_start".
[[nodiscard]] const char* toString(PlanningStatus status);

/// Tells a planner when to give up (OMPL's PlannerTerminationCondition). Cheap to evaluate.
class TerminationCondition {
 public:
  /// Never fires.
  TerminationCondition() = default;
  explicit TerminationCondition(std::function<bool()> fn) : fn_(std::move(fn)) {}
  /// Fires once `cpu_budget_s` of thread CPU time have passed since construction.
  static TerminationCondition cpuBudget(double cpu_budget_s);
  [[nodiscard]] bool operator()() const { return fn_ && fn_(); }

 private:
  std::function<bool()> fn_;
};

/// What a planner may look at: non-owning views, valid from setup() until clear() or destruction.
/// Everything here comes from the sensor and odometry, except the two ground-truth views, which
/// the session fills only for a planner whose specs() declare reads_ground_truth (the Oracle).
struct PlanningContext {
  const OccupancyMap* map = nullptr;
  const Esdf* esdf = nullptr;  ///< may be null if the planner does not use it
  const CollisionChecker* collision = nullptr;
  const ObstaclePredictor* obstacles = nullptr;  ///< tracked moving obstacles; may be null
  Rng* rng = nullptr;
  const SimClock* clock = nullptr;
  LogSink log;
  Aabb bounds;  ///< exploration bounds
  RobotParams robot;
  CameraParams sensor;
  const TruthGrid* truth_grid = nullptr;            ///< static occupancy (ground truth) or null
  const ObservableSet* truth_observable = nullptr;  ///< the observable set (ground truth) or null
};

/// Why and from where to plan.
struct PlanningRequest {
  Pose current;  ///< odometry
  Vec3 velocity_mps = Vec3::Zero();
  double time_s = 0.0;  ///< simulated time
  /// True when the current trajectory is threatened by a moving obstacle, or the map grown in
  /// flight blocks it: plan an alternative quickly from the existing knowledge (DEP: through the
  /// roadmap with lambda_r, no sampling).
  bool replan = false;
  const Trajectory* current_trajectory = nullptr;  ///< the trajectory being flown, if any
};

/// The planner's answer.
struct PlanningResult {
  PlanningStatus status = PlanningStatus::kNoProgress;
  Trajectory trajectory;  ///< set when status == kTrajectory
  std::string message;    ///< human-readable detail
  /// Optional per-iteration figures (name, value) the session aggregates into metrics, e.g. DEP's
  /// optimisation ratios "opt_time_ratio".
  std::vector<std::pair<std::string, double>> stats;
  /// Set by a planner that answered a replan request with a full iteration (DEP after
  /// explore_every_s of replans alone). The session then counts the call, and its time, as a plan
  /// rather than a replan, so replan times stay those of the fast answers.
  bool full_iteration = false;
};

/// Capabilities, for reports and for the session to decide what to compute.
struct PlannerSpecs {
  /// Reads the ESDF. The session keeps it up to date, and gives it (context.esdf and the
  /// checkers' clearances), only to a planner that declares this.
  bool uses_esdf = false;
  bool handles_dynamic_obstacles = false;
  bool incremental = false;         ///< keeps and grows a structure across iterations
  bool reads_ground_truth = false;  ///< only the Oracle
  /// Draws from the context's Rng. A planner that declares false gets no Rng (context.rng is
  /// null), so with a noise-free camera and deterministic compute its runs do not depend on the
  /// seed, and `dep bench` runs one seed and copies it for the others.
  bool draws_random = true;
};

/// What a planner can show (for pictures and viewers).
struct PlannerData {
  struct Node {
    Vec3 position_m;
    double gain = 0.0;
  };
  std::vector<Node> nodes;
  std::vector<std::pair<std::size_t, std::size_t>> edges;  ///< indices into nodes
  std::vector<std::size_t> candidates;                     ///< goal candidates, indices into nodes
  std::vector<Pose> last_path;            ///< the last trajectory (after refinement)
  std::vector<Pose> last_unrefined_path;  ///< before refinement, if any
};

/// An exploration planner. Non-copyable; one instance per run.
class ExplorationPlanner {
 public:
  ExplorationPlanner() = default;
  virtual ~ExplorationPlanner() = default;
  ExplorationPlanner(const ExplorationPlanner&) = delete;
  ExplorationPlanner& operator=(const ExplorationPlanner&) = delete;

  /// The registry name, e.g. "dep".
  [[nodiscard]] virtual std::string name() const = 0;
  /// Binds the planner to a context (called once before the first plan()).
  virtual void setup(const PlanningContext& context) = 0;
  /// One planning iteration. Must return (with kTimeout) soon after `stop` fires.
  virtual PlanningResult plan(const PlanningRequest& request, const TerminationCondition& stop) = 0;
  /// Drops all state built so far (roadmap, caches); setup() must be called again.
  virtual void clear() = 0;
  /// Fills `data` with the planner's current structures.
  virtual void plannerData(PlannerData& data) const = 0;
  [[nodiscard]] virtual PlannerSpecs specs() const = 0;
  /// Replanning hook: called by the session after every map integration (before the ESDF and
  /// before the next plan()), so an incremental planner can flag what the change affects. The
  /// update is only valid during the call. Default: nothing.
  virtual void mapUpdated(const MapUpdate& update) { (void)update; }
  /// In-flight completion check: called by the session every session.complete_check_period_s
  /// of simulated time while a trajectory is being flown, so that a run whose map is finished
  /// partway through a long trip ends there rather than at the trip's end. Returns kComplete
  /// (with a message) to end the run, anything else to fly on. Must be cheap next to plan() and
  /// must not change what later plan() calls do. Default: never complete (kNoProgress).
  virtual PlanningResult checkComplete(const PlanningRequest& request) {
    (void)request;
    return {};
  }
  /// The parameters in effect (defaults included), as dotted keys without the planner prefix, for
  /// metrics and reports. Default: none.
  [[nodiscard]] virtual ParamSet effectiveParams() const { return {}; }
};

}  // namespace dep
