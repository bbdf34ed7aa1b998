#pragma once
/// @file What one run (a flown path or an exploration) produced, in memory, before it is written.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dep/core/types.h"
#include "dep/sim/simulator.h"

namespace dep {

/// One sample of the vehicle's state.
struct TrajectorySample {
  double time_s = 0.0;
  Pose pose;
  Vec3 velocity_mps = Vec3::Zero();
};

/// One sample of exploration progress.
struct CoverageSample {
  double time_s = 0.0;
  double coverage = 0.0;            ///< fraction of the observable set O known
  double explored_volume_m3 = 0.0;  ///< known volume of the map inside its grid
};

/// The coverage levels reported as time_to_coverage_s.
inline constexpr double kCoverageLevels[] = {0.5, 0.8, 0.9, 0.95, 0.99};

/// Median, 95th percentile and maximum of a sample.
struct SampleSummary {
  std::size_t count = 0;
  double median = 0.0;
  double p95 = 0.0;  ///< nearest-rank 95th percentile
  double max = 0.0;
};

/// Summary of `values` (any order), nothing for an empty sample. O(n log n).
[[nodiscard]] std::optional<SampleSummary> summarize(std::vector<double> values);

/// One planning call of an exploration run.
struct PlanCallRecord {
  double time_s = 0.0;  ///< simulated time of the call [s]
  bool replan = false;  ///< a replan request answered as one (not PlanningResult::full_iteration)
  std::string status;   ///< toString(PlanningStatus)
  double cpu_s = 0.0;   ///< measured thread CPU time of plan() [s] (machine-dependent)
  double charged_s = 0.0;                             ///< simulated time charged for it [s]
  std::vector<std::pair<std::string, double>> stats;  ///< PlanningResult::stats of the call
};

/// Why a dynamic collision happened, judged with the simulator's truth (planners never see it).
struct DynamicCollisionCause {
  double time_s = 0.0;  ///< start of the contact episode [s]
  int walker = -1;      ///< walker index (scenario order)
  std::string walker_name;
  Vec3 robot_position_m = Vec3::Zero();
  Vec3 walker_position_m = Vec3::Zero();  ///< base of the walker's box (Walker::position_m)
  /// A confirmed track was within 1 m of the walker's box during the 3 s before the contact.
  bool tracked_before = false;
  /// TrackedObstacle::first_seen_s of the last confirmed track matched to this walker before the
  /// contact, if any was.
  std::optional<double> first_seen_s;
  /// Last frame time a confirmed track matched this walker before the contact, if any did.
  std::optional<double> last_tracked_s;
  /// Last frame time the walker was in the camera's view (enough returns on it) before the
  /// contact, if it ever was.
  std::optional<double> last_in_view_s;
};

/// What an exploration run adds to a RunRecord (mode "explore").
struct ExploreRecord {
  bool deterministic = false;  ///< compute mode: fixed charges, no budgets, no CPU figures
  /// Deterministic compute, a planner that draws nothing at random and a noise-free camera: every
  /// seed gives this run.
  bool seed_independent = false;
  /// Simulated time at which the planner declared completion, if it did.
  std::optional<double> exploration_time_s;
  int iterations = 0;  ///< plan() calls that ran a full iteration (replan=false, or full_iteration)
  int replans = 0;     ///< replan=true plan() calls answered as replans
  /// Frames on which the map (grown in flight) blocked the trajectory being flown, so the
  /// session asked for a replan (see the static re-check in explore_session.cc).
  int blocked_trajectories = 0;
  std::vector<PlanCallRecord> plan_calls;  ///< every plan() call in order
  /// Every in-flight completion check (ExplorationPlanner::checkComplete) in order.
  std::vector<PlanCallRecord> complete_checks;
  /// Per threat answered with a command (new trajectory or stop): simulated time from the frame
  /// the threat was first detected to the command [s].
  std::vector<double> replan_latency_s;
  /// Every PlanningResult::stats value by name (sorted by name), in call order.
  std::map<std::string, std::vector<double>> planner_stats;
  std::vector<DynamicCollisionCause> dynamic_collision_causes;
  /// Distinct tracks the tracker confirmed (DynamicObstacleTracker::confirmedTrackCount()).
  int confirmed_tracks = 0;
  /// ... of which no walker's box was within 1 m when they were confirmed (simulator truth):
  /// false detections. In a scene without walkers this equals confirmed_tracks.
  int false_confirmed_tracks = 0;
  /// Ghosts the tracker left for confirmed tracks it dropped unobserved
  /// (docs/dynamic-obstacles.md).
  int ghosts = 0;
  /// Per sighting of a walker (it came into view, >= a few sampled returns on its box, while no
  /// confirmed track followed it): simulated time until a confirmed track matched it [s].
  std::vector<double> detection_delay_s;
  /// Sightings that ended (walker out of view for 1 s) before any confirmed track matched it.
  int missed_sightings = 0;
  /// Measured CPU time [s] of the session's own per-frame work (machine-dependent).
  double tracker_cpu_s = 0.0;
  double integrate_cpu_s = 0.0;
  double esdf_cpu_s = 0.0;
  double wall_time_s = 0.0;  ///< wall-clock duration of the run [s] (machine-dependent)

  /// Mean of the planner stat `name`, if it was ever reported.
  [[nodiscard]] std::optional<double> statMean(const std::string& name) const;
  /// Total measured planner CPU time over all plan() calls and completion checks [s].
  [[nodiscard]] double computeCpu_s() const;
  /// Total simulated time charged for planning and completion checks [s].
  [[nodiscard]] double charged_s() const;
};

/// Everything a run records. Apart from the measured figures of ExploreRecord (CPU and wall
/// times, which metrics.json omits in deterministic mode), deterministic content only, so two
/// deterministic runs give identical metrics.
struct RunRecord {
  std::string scenario;
  std::string mode;     ///< "fly" or "explore"
  std::string planner;  ///< empty for fly
  std::uint64_t seed = 0;
  std::string status;  ///< "complete", "time_limit", ...
  double duration_s = 0.0;
  std::vector<TrajectorySample> trajectory;
  std::vector<CoverageSample> coverage;
  SafetyRecord safety;
  double path_length_m = 0.0;
  std::int64_t frames = 0;
  std::int64_t observable_voxels = 0;
  double observable_area_m2 = 0.0;  ///< A_obs (observableArea_m2)
  double t_min_s = 0.0;  ///< the loose lower bound on exploration time (lowerBoundTime_s)
  /// Extra scalar metrics (name, value), written into metrics.json in this order.
  std::vector<std::pair<std::string, double>> extra;
  /// Set for mode "explore" (the planner-side metrics); absent for "fly".
  std::optional<ExploreRecord> explore;

  /// First time the coverage reached `level`, if it did.
  [[nodiscard]] std::optional<double> timeToCoverage(double level) const;
  [[nodiscard]] double finalCoverage() const {
    return coverage.empty() ? 0.0 : coverage.back().coverage;
  }
  [[nodiscard]] double finalExploredVolume_m3() const {
    return coverage.empty() ? 0.0 : coverage.back().explored_volume_m3;
  }
  /// path_length_m / duration_s (0 for a zero-length run).
  [[nodiscard]] double meanSpeed_mps() const;
};

}  // namespace dep
