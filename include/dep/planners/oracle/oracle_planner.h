#pragma once
/// @file The Oracle: a known-map reference bound, not a peer. It reads the ground-truth occupancy
/// and the observable set (and declares it in specs()), chooses viewpoints that cover the
/// observable set, orders them into a short tour and flies it with the same vehicle. Its time is
/// an achievable upper bound on the optimal exploration time; docs/baselines.md.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dep/geometry/trajectory_time.h"
#include "dep/map/occupancy_map.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/exploration_planner.h"
#include "dep/planning/param_set.h"

namespace dep {

/// Parameters of OraclePlanner ("oracle.*" in a params file).
struct OracleParams {
  /// Fraction of the observable set the chosen viewpoints must see (in the Oracle's visibility
  /// model), default 0.97: above the 0.95 the benchmark times, because the map's sampled rays
  /// and the camera's motion do not mark exactly the voxels the model predicts.
  double coverage_target = 0.97;
  /// The Oracle declares completion once this fraction of the observable set is known in the
  /// map the camera actually built, default 0.95 (the benchmark's T95 level).
  double finish_coverage = 0.95;
  /// Horizontal step of the candidate viewpoint lattice [m], default 0.8 (a fifth of the camera
  /// range), rounded to whole voxels; the lattice is anchored at the start.
  double viewpoint_spacing_m = 0.8;
  /// Vertical step of the candidate lattice [m], default 0.8 (three levels in a 3 m room).
  double viewpoint_height_spacing_m = 0.8;
  /// Headings per candidate position, default 8 (45 degrees apart, under half the 103 degree
  /// horizontal field of view, so neighbouring headings overlap).
  int yaw_bins = 8;
  /// One visibility ray per this many pixels along each image axis, default 4 (about 2.6 degrees
  /// at the default camera: 0.18 m apart at the 4 m range, less than a voxel).
  int pixel_stride = 4;
  /// A viewpoint is chosen (and later flown to) only if it sees at least this many observable
  /// voxels not yet covered [voxels], default 20.
  int min_new_voxels = 20;
  /// Cap on the passes of 2-opt and Or-opt over the tour, default 100.
  int max_improvement_passes = 100;
  /// Build a new cover and tour of what the map still lacks before every leg (from the robot's
  /// position), default true: the camera sees much on the way between viewpoints, and a tour
  /// fixed at the start keeps detouring to viewpoints whose view is already known.
  bool replan_every_leg = true;
  MotionModelParams motion;  ///< "motion.*": the vehicle model for timing and the flown profile

  /// Throws ConfigError naming `<prefix>.<field>`.
  void validate(const std::string& prefix = "oracle") const;
  /// Reads "oracle.*" keys (without the prefix) over the defaults; unknown keys are an error.
  [[nodiscard]] static OracleParams fromParams(const ParamSet& params);
  /// Every field as a dotted key.
  [[nodiscard]] ParamSet toParams() const;
};

/// Greedy set cover (the classic ln n approximation), asked again and again of fixed sets while
/// the covered elements only grow (the Oracle's map only learns). greedy() repeatedly takes the
/// set that covers the most still-uncovered elements, until `target` elements are covered or no
/// set adds at least `min_gain`; ties go to the lower set index. The index keeps the sets in one
/// array, the sets of each element, and each set's gain against the elements covered so far.
/// Covering an element lowers the gains of its sets once, so a cover starts from exact gains, and
/// each set it picks lowers the gains of the sets sharing its elements (lazy evaluation on a heap
/// of upper bounds).
class SetCoverIndex {
 public:
  /// Takes the sets (elements 0..universe-1; duplicates and larger values are dropped).
  SetCoverIndex(std::vector<std::vector<std::uint32_t>> sets, std::size_t universe);

  [[nodiscard]] std::size_t setCount() const { return removed_.size(); }
  /// Set i's elements, sorted; empty once removed.
  [[nodiscard]] std::span<const std::uint32_t> set(std::size_t i) const;
  /// Marks every element with covered[e] != 0 as covered (size universe, else
  /// std::invalid_argument). Covered elements stay covered: a 0 for one already covered is ignored.
  void cover(const std::vector<std::uint8_t>& covered);
  /// Set i is never chosen again and reads back empty.
  void remove(std::size_t i) { removed_[i] = 1; }
  /// The greedy picks over the elements covered so far, in the order chosen; changes nothing.
  [[nodiscard]] std::vector<std::size_t> greedy(std::int64_t target, std::int64_t min_gain) const;
  [[nodiscard]] std::int64_t coveredCount() const { return covered_count_; }

 private:
  std::size_t universe_;
  std::vector<std::size_t> set_begin_;  // set i: elems_[set_begin_[i], set_begin_[i + 1])
  std::vector<std::uint32_t> elems_;
  std::vector<std::size_t> element_begin_;  // element e: element_sets_[element_begin_[e], ...)
  std::vector<std::uint32_t> element_sets_;
  std::vector<std::int32_t> gain_;  // per set: elements not covered yet
  std::vector<std::uint8_t> covered_;
  std::vector<std::uint8_t> removed_;
  std::int64_t covered_count_ = 0;
};

/// One greedy cover (SetCoverIndex::greedy on a fresh index): `sets[i]` lists set i's elements
/// (duplicates ignored); `covered` (size universe, or empty for none) marks elements already
/// covered.
[[nodiscard]] std::vector<std::size_t> greedySetCover(
    const std::vector<std::vector<std::uint32_t>>& sets, std::size_t universe, std::int64_t target,
    std::int64_t min_gain, const std::vector<std::uint8_t>& covered = {});

/// An open tour through nodes 0..n-1 that starts at node 0 (the robot) and visits every node once,
/// on the symmetric cost matrix `cost` (n x n, row-major): nearest neighbour from node 0, then
/// 2-opt (segment reversal) and Or-opt (moving a run of 1-3 nodes, either way round) until a pass
/// improves nothing or `max_passes` passes have run. Deterministic (first improving move in index
/// order).
[[nodiscard]] std::vector<std::size_t> shortOpenTour(const std::vector<double>& cost, std::size_t n,
                                                     int max_passes);

/// Cost of an open tour on `cost` (n x n, row-major).
[[nodiscard]] double openTourCost(const std::vector<double>& cost, std::size_t n,
                                  const std::vector<std::size_t>& tour);

/// The Oracle.
///
/// setup() (not charged to planning time: it is the bound's preparation, reported in the first
/// plan()'s stats as "precompute_cpu_s"): the ground-truth grid becomes a fully known map, and a
/// checker on it with the session checker's box and margin decides where the robot fits. Candidate
/// viewpoints are the lattice positions the robot reaches from the start (voxel Dijkstra over
/// the positions where the box fits; a diagonal step needs every voxel of its cube free, so the
/// swept box is free), times yaw_bins headings. Each one's view is the observable voxels that the
/// camera's pixel rays (every pixel_stride-th pixel), cast with a DDA through the true grid up to
/// the range, pass or end in (a ray stops at the first occupied voxel). Greedy set cover picks
/// viewpoints until coverage_target of the observable set is seen; a Dijkstra from each chosen
/// viewpoint gives the path lengths, and the cost between two is the time to fly the path at top
/// speed plus the time to turn between their headings; shortOpenTour orders them from the start.
///
/// plan(): completion once finish_coverage of the observable set is known in the session's map
/// (or no viewpoint would add min_new_voxels). Otherwise the next tour viewpoint that still
/// sees min_new_voxels unknown observable voxels is flown to: the shortest free-space path on
/// the true map, shortened, flown facing the direction of travel, ending at the viewpoint's
/// heading. When the tour runs out below finish_coverage, a new cover and tour over what is
/// still unknown is built from the robot's position.
///
/// It ignores the people (it is a bound on exploration time, not a safe planner); its dynamic
/// collisions are reported like anyone's.
class OraclePlanner : public ExplorationPlanner {
 public:
  explicit OraclePlanner(const OracleParams& params = {});

  [[nodiscard]] std::string name() const override { return "oracle"; }
  /// Throws std::invalid_argument if the context has no ground truth (truth_grid,
  /// truth_observable), no map or no checker, or the truth is not on the map's lattice.
  void setup(const PlanningContext& context) override;
  PlanningResult plan(const PlanningRequest& request, const TerminationCondition& stop) override;
  void clear() override;
  void plannerData(PlannerData& data) const override;
  [[nodiscard]] PlannerSpecs specs() const override;
  [[nodiscard]] ParamSet effectiveParams() const override { return params_.toParams(); }

  /// Number of candidate viewpoints (positions x headings) that see at least min_new_voxels.
  [[nodiscard]] std::size_t candidateCount() const { return views_.size(); }
  /// Fraction of the observable set the candidate viewpoints see together (the model's ceiling).
  [[nodiscard]] double candidateCoverage() const { return candidate_coverage_; }
  /// The current tour (viewpoint poses, in flight order) and the model coverage of its
  /// viewpoints when it was built.
  [[nodiscard]] std::vector<Pose> tour() const;
  [[nodiscard]] double tourModelCoverage() const { return tour_model_coverage_; }
  /// The tour's estimated cost [s] (path time plus turn time, from where it was built).
  [[nodiscard]] double tourCost_s() const { return tour_cost_s_; }

 private:
  struct View {
    Pose pose;
    std::int64_t voxel = 0;  // linear index of its position's voxel
  };

  // A cover of what `covered` leaves (empty: nothing covered) up to the coverage target (or, with
  // `everything`, of all that a viewpoint still sees min_new_voxels of) and a tour through it.
  void buildTour(const Pose& from, const std::vector<std::uint8_t>& covered, bool everything);
  // Observable voxels of view i not known in `known` (per observable position).
  [[nodiscard]] std::int64_t unseenBy(std::size_t i, const std::vector<std::uint8_t>& known) const;
  // Dijkstra over the traversable voxels from `sources` (linear index, initial distance).
  [[nodiscard]] std::vector<float> distances(
      const std::vector<std::pair<std::int64_t, float>>& sources) const;
  [[nodiscard]] std::vector<std::pair<std::int64_t, float>> sourcesAt(const Vec3& p) const;
  [[nodiscard]] std::vector<std::uint8_t> knownObservable() const;
  void buildSteps();
  // Path lengths from view i to every view (one Dijkstra, cached).
  const std::vector<float>& viewRow(std::size_t i);

  OracleParams params_;
  PlanningContext context_;
  bool ready_ = false;
  std::unique_ptr<OccupancyMap> truth_map_;
  std::unique_ptr<CollisionChecker> truth_checker_;  // the session's box and margin
  std::unique_ptr<CollisionChecker> truth_bare_;     // the bare box, for the flown motion
  std::vector<std::uint8_t> traversable_;            // per truth-map voxel
  struct Step {
    std::int64_t offset;   // linear index offset
    std::uint32_t length;  // 1000 per voxel
  };
  std::vector<Step> steps_;               // the 26 neighbour steps, shortest first
  std::vector<std::uint32_t> step_mask_;  // per voxel: the steps allowed from it (bit per step)
  std::vector<View> views_;
  std::optional<SetCoverIndex> seen_;     // per view: the observable positions it sees
  std::vector<std::vector<float>> rows_;  // per view: viewRow() cache (empty: not yet)
  double candidate_coverage_ = 0.0;
  double precompute_cpu_s_ = 0.0;
  bool reported_precompute_ = false;
  std::vector<std::size_t> tour_;  // indices into views_
  std::size_t next_ = 0;           // next tour position to fly to
  double tour_model_coverage_ = 0.0;
  double tour_cost_s_ = 0.0;
  int tours_built_ = 0;
  std::vector<Pose> last_path_;
};

}  // namespace dep
