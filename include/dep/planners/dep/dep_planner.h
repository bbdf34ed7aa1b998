#pragma once
/// @file The Dynamic Exploration Planner (Xu, Deng & Shimada, RA-L 2021): incremental PRM,
/// weighted per-yaw information gain, gain-rate trajectory selection, ESDF-based refinement and
/// fast replanning through the roadmap around moving obstacles.

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "dep/map/reachable_census.h"
#include "dep/planners/dep/dep_params.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/exploration_planner.h"
#include "dep/planning/gain_evaluator.h"
#include "dep/planning/graph_search.h"
#include "dep/planning/roadmap.h"
#include "dep/planning/trajectory_optimizer.h"

namespace dep {

/// Figures of the last plan() call, for tests, metrics and docs.
struct DepIterationStats {
  int new_nodes = 0;             ///< nodes added by sampling
  int new_edges = 0;             ///< edges added by connection
  int evaluated = 0;             ///< gain evaluations run
  int zeroed = 0;                ///< nodes set to zero by the update rule
  int candidates = 0;            ///< goal candidates (Eq. 2)
  int reachable = 0;             ///< nodes reachable from the robot
  int edges_rechecked = 0;       ///< edges re-checked against the map during the search
  double max_gain = 0.0;         ///< the largest reachable gain
  bool refined = false;          ///< the ESDF refinement ran and improved the path
  bool tight = false;            ///< the path needs the bare robot box (no safety margin) somewhere
  bool low_yield = false;        ///< the trajectory just finished fell short (the low-yield rule)
  bool unseen_goals = false;     ///< goals below min_goal_gain taken: much is unseen (census)
  int islands_linked = 0;        ///< unreachable goal nodes joined by linkIslands()
  int held_goals = 0;            ///< reachable goals left out because they are on hold
  bool judged = false;           ///< the trajectory just finished was judged (reached its goal)
  double outing_gain = 0.0;      ///< the path gain it was chosen for
  double outing_revealed = 0.0;  ///< voxels it made known
  ReachableCensus census;        ///< the space the robot could still get to, at the start
};

/// DEP behind the ExplorationPlanner interface. One plan() call is one iteration of the paper's
/// loop (Fig. 2): grow the roadmap (local then global sampling until saturated, Alg. 1; connect
/// new nodes, Alg. 2), update gains (Eq. 1 and the update rule), pick the trajectory with the
/// highest gain rate (Eq. 2-3), refine it on the ESDF (Eq. 4-5). With request.replan it skips
/// sampling and gain updates and searches the existing roadmap with lambda_replan for a path that
/// the tracked obstacles' predicted motion does not threaten, fleeing to a safe node when no goal
/// is safe. See docs/dep-planner.md for the choices beyond the paper.
///
/// Reads only the PlanningContext (the map, ESDF, collision checker, obstacle predictor, Rng);
/// deterministic for a given sequence of maps and requests.
class DepPlanner final : public ExplorationPlanner {
 public:
  /// Throws ConfigError for invalid params.
  explicit DepPlanner(const DepParams& params = DepParams::paper());
  ~DepPlanner() override;

  [[nodiscard]] std::string name() const override { return "dep"; }
  /// Needs map, collision and rng; esdf for the refinement (skipped without one). Throws
  /// std::invalid_argument for a missing map, collision checker or rng.
  void setup(const PlanningContext& context) override;
  PlanningResult plan(const PlanningRequest& request, const TerminationCondition& stop) override;
  /// The census stop of plan() (complete_known_fraction), taken in flight: kComplete when the
  /// reachable space from the current position is known enough. Touches no roadmap state.
  PlanningResult checkComplete(const PlanningRequest& request) override;
  void clear() override;
  void plannerData(PlannerData& data) const override;
  [[nodiscard]] PlannerSpecs specs() const override;
  void mapUpdated(const MapUpdate& update) override;
  [[nodiscard]] ParamSet effectiveParams() const override { return params_.toParams(); }

  /// The roadmap built so far.
  [[nodiscard]] const Roadmap& roadmap() const { return roadmap_; }
  [[nodiscard]] const DepParams& params() const { return params_; }
  [[nodiscard]] const DepIterationStats& lastIteration() const { return stats_; }
  /// True if the update rule has permanently zeroed node `id`.
  [[nodiscard]] bool zeroed(NodeId id) const;
  /// True if node `id` no longer fits the bare robot box and is out of use with its edges.
  [[nodiscard]] bool dead(NodeId id) const;
  /// Trajectories flown to their goal that revealed little so far (the low-yield rule).
  [[nodiscard]] int lowYieldGoals() const { return low_yield_goals_; }
  /// True once the obstacle predictor has reported a confirmed track (people pricing is on).
  [[nodiscard]] bool peopleSeen() const { return people_seen_; }
  /// Cost per metre of flying with the robot's centre at `p` (PeopleParams): 1 before people
  /// are seen or above head height over the local floor, else layer_cost, or trace_cost near
  /// where people were seen.
  [[nodiscard]] double exposureCost(const Vec3& p) const;

  /// How an escape is judged (docs/dep-planner.md, "Replanning around moving obstacles").
  struct EscapeScore {
    double penalty = 0.0;    ///< lane exposure [m^2 s], lower is better
    double clearance = 0.0;  ///< gap to the grown predicted boxes [m s], higher is better
  };
  /// The score of flying `waypoints` (the first is the current pose) from the request's state,
  /// over the threat horizon, against the predictor's tracks. Both fields
  /// are infinite (penalty +, clearance -) if the flown profile leaves free space.
  [[nodiscard]] EscapeScore escapeScore(const std::vector<Pose>& waypoints,
                                        const PlanningRequest& request) const;

 private:
  // kFree: free with the context's (margin-inflated) box; kTight: free only with the bare robot
  // box (e.g. through a narrow door), used when nothing worth exploring is reachable otherwise.
  enum class EdgeState : std::uint8_t { kFree, kTight, kBlocked, kDirty };
  struct Candidate {
    NodeId goal = 0;
    std::vector<NodeId> nodes;
    std::vector<Pose> waypoints;
    double gain = 0.0;
    double time_s = 0.0;
    double score = 0.0;
  };

  int grow(const Vec3& robot_m, const TerminationCondition& stop, std::vector<NodeId>& added);
  NodeId addNode(const Vec3& p);
  [[nodiscard]] bool liveNodeWithin(const Vec3& p, double radius_m) const;
  // Not zeroed, and room above and below for a goal (goal_vertical_extra_m).
  [[nodiscard]] bool goalAllowed(NodeId id) const;
  void buryNodes();
  int bridge(const ShortestPathTree& tree);
  // Adds the edge a-b unless checkEdge finds it blocked, recording its state; true if added.
  bool addCheckedEdge(NodeId a, NodeId b);
  // Nodes no edge joins to the robot's part of the roadmap with a gain of at least `floor`:
  // chains of new nodes along free-space paths (bare box) from the robot to them. Returns the
  // edges added.
  int linkIslands(const ShortestPathTree& tree, const Vec3& robot_m, double now_s, double floor);
  static constexpr double kChainReuse_m = 0.3;  // a chain takes a live node this close
  // A short step to where the bare box fits, when no node can be reached (see docs/dep-planner.md).
  [[nodiscard]] std::optional<Vec3> unstick(const PlanningRequest& request) const;
  /// A trajectory to unstick()'s spot, counted against kMaxUnsticks; nothing if there is no such
  /// spot or the limit is reached.
  [[nodiscard]] std::optional<PlanningResult> stepOff(const PlanningRequest& request,
                                                      const char* why);
  int sampleStage(const Aabb& region, const TerminationCondition& stop, std::vector<NodeId>& added);
  int gapFill(const Aabb& local, std::vector<NodeId>& added);
  // Over-head nodes wherever the layer just over people's heads is free (see headFill).
  int headFill(const Aabb& local, std::vector<NodeId>& added);
  [[nodiscard]] bool liveOverHeadNodeWithin(const Vec3& p, double radius_m) const;
  int connect(const std::vector<NodeId>& added);
  [[nodiscard]] bool sensorCondition(const Vec3& a, const Vec3& b) const;
  [[nodiscard]] bool edgeUsable(NodeId from, NodeId to, bool tight);
  [[nodiscard]] EdgeState checkEdge(const Vec3& a, const Vec3& b) const;
  [[nodiscard]] Vec3 retract(const Vec3& p) const;
  [[nodiscard]] std::vector<SearchSource> sources(const Vec3& robot_m, double now_s, bool tight,
                                                  bool dynamic) const;
  [[nodiscard]] bool startSegmentFree(const Vec3& robot_m, const Vec3& node_m, bool tight) const;
  ShortestPathTree search(const PlanningRequest& request, bool tight, bool dynamic = true);
  void updateGains(const ShortestPathTree& tree, double now_s, const TerminationCondition& stop);
  void evaluate(NodeId id, double now_s);
  [[nodiscard]] double distanceToLastPath(const Vec3& p) const;
  [[nodiscard]] Candidate makeCandidate(const ShortestPathTree& tree, NodeId goal,
                                        const Pose& current) const;
  /// True if the profile the vehicle would fly from its current state is unsafe: a sample of it
  /// not free (bare box), or a conflict with a tracked obstacle's predicted motion.
  [[nodiscard]] bool threatened(const std::vector<Pose>& waypoints,
                                const PlanningRequest& request) const;
  PlanningResult explore(const PlanningRequest& request, const TerminationCondition& stop);
  // The census from `robot_m` into `census`, and the estimate of the known fraction the stop and
  // the smaller goals read: the open census, or the closed one where what it sealed is dark.
  struct CensusEstimate {
    double known_fraction = 0.0;
    bool closed = false;  // the closed census's figure
  };
  CensusEstimate takeCensus(const Vec3& robot_m, ReachableCensus& census);
  // kComplete with its message if `estimate` reaches complete_known_fraction, or else the
  // slow-growth stop (slow_known_fraction) or the reveal stop (reveal_known_fraction) fires at
  // `now_s`.
  [[nodiscard]] std::optional<PlanningResult> censusStop(const ReachableCensus& census,
                                                         const CensusEstimate& estimate,
                                                         double now_s) const;
  // How far back known_history_ must reach for the growth rules that are on (0: none is).
  [[nodiscard]] double historyWindow() const;
  // Voxels the map made known over the `window_s` before `now_s`, if the history reaches back
  // that far.
  [[nodiscard]] std::optional<std::int64_t> recentGrowth(double now_s, double window_s) const;
  PlanningResult replan(const PlanningRequest& request);
  PlanningResult evade(const PlanningRequest& request, const ShortestPathTree& tree);
  // A turn in place to face the nearest moving obstacle out of view within evade.look_range_m,
  // or nothing if there is none or the camera already faces it.
  std::optional<PlanningResult> lookAtUnseen(const PlanningRequest& request) const;
  PlanningResult finish(const PlanningRequest& request, Candidate best, bool goal = true);
  // People (PeopleParams): where confirmed tracks have been, as cells of kTraceCell_m in xy.
  void recordPeople();
  [[nodiscard]] double floorBelow(const Vec3& p) const;
  [[nodiscard]] bool nearTrace(const Vec3& p) const;
  [[nodiscard]] bool belowHeads(const Vec3& p) const;
  [[nodiscard]] double edgeCost(const Vec3& a, const Vec3& b, double length_m) const;
  // Exposure along `path` beyond its length (sum of edgeCost - length); 0 before people are seen.
  [[nodiscard]] double excessExposure(const std::vector<Pose>& path) const;
  void rank(std::vector<Candidate>& candidates) const;

  DepParams params_;
  PlanningContext context_;
  bool ready_ = false;
  Roadmap roadmap_;
  std::unique_ptr<GainEvaluator> gain_;
  std::unique_ptr<TrajectoryOptimizer> optimizer_;
  std::unique_ptr<CollisionChecker> goal_;          // goals: the margin plus goal_vertical_extra_m
  std::unique_ptr<CollisionChecker> tight_;         // no safety margin (the vertical extra is kept)
  std::vector<std::vector<EdgeState>> edge_state_;  // parallel to roadmap_.neighbours(id)
  std::vector<char> zeroed_;                        // per node
  std::vector<char> dead_;        // per node: no longer fits the bare robot box (see buryNodes)
  std::vector<NodeId> suspects_;  // nodes near occupancy flips since the last buryNodes(), once
  std::vector<char> suspect_;     // per node: listed in suspects_
  static constexpr std::uint8_t kUncovered = 0, kCovered = 1, kNoFit = 2;
  std::vector<std::uint8_t> coverage_;  // per map voxel: gap-fill state (see gapFill)
  std::vector<std::uint8_t> head_;      // per map voxel: head-fill state (see headFill)
  bool head_swept_ = false;             // headFill has visited the whole grid once
  std::vector<Vec3> last_path_m_;       // waypoints of the last trajectory
  CensusScratch census_scratch_;        // buffers of the per-iteration ReachableCensus
  // (simulated time, map known count) after every map update, back to historyWindow() and one
  // more.
  std::deque<std::pair<double, std::int64_t>> known_history_;
  double last_explore_s_ = -1e300;  // request time of the last exploration iteration
  std::vector<Pose> last_unrefined_;
  std::vector<NodeId> last_candidates_;
  bool people_seen_ = false;
  static constexpr double kTraceCell_m = 0.25;
  std::unordered_set<std::int64_t> trace_;  // xy cells where confirmed tracks' centres have been
  // Cells with a point within trace_radius_m of a trace cell's centre: a point whose cell is not
  // here is not near the trace (nearTrace's quick negative; the exact test follows otherwise).
  std::unordered_set<std::int64_t> trace_reach_;
  // Cells whose every point is within trace_radius_m of a trace cell's centre (the quick positive).
  std::unordered_set<std::int64_t> trace_sure_;
  int iterations_without_new_nodes_ = 0;
  // The low-yield rule: what the last trajectory was planned for, and how many fell short.
  struct Outing {
    bool active = false;
    Vec3 goal_m = Vec3::Zero();
    double gain = 0.0;       // the path gain it was chosen for
    std::int64_t known = 0;  // map voxels known when it was planned
  };
  Outing outing_;
  // Goals whose trajectories were cut short in flight, and goals on hold (hold_cuts).
  struct GoalMark {
    Vec3 goal_m;
    double time_s;  // when it was cut / until when it is held
  };
  std::vector<GoalMark> cuts_;
  std::vector<GoalMark> holds_;
  [[nodiscard]] bool reachedOutingGoal(const Vec3& robot_m) const;
  void recordCut(const PlanningRequest& request);
  // Per node id, 1 for the nodes on hold at now_s; empty when none is.
  [[nodiscard]] std::vector<char> heldNodes(double now_s) const;
  int low_yield_goals_ = 0;
  // Goals need at least this gain: min_goal_gain, or less when the census says much is unseen
  // (set by every exploration iteration, used by the replans that follow).
  double goal_floor_ = 0.0;
  bool flew_since_last_plan_ = true;  // a trajectory was returned since the last plan()
  DepIterationStats stats_;
  // Steps off unreachable spots since the last trajectory to a goal (see unstick); a few in a row
  // at most, so a robot that cannot get out is reported, not walked around blind.
  static constexpr int kMaxUnsticks = 3;
  int unsticks_ = 0;
};

}  // namespace dep
