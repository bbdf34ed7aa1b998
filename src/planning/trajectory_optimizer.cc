#include "dep/planning/trajectory_optimizer.h"

#include <nlopt.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <numbers>
#include <utility>

#include "dep/core/config_error.h"
#include "dep/map/esdf.h"
#include "dep/planning/collision_checker.h"

namespace dep {

namespace {

struct AlgorithmName {
  OptimizerAlgorithm algorithm;
  std::string_view name;
};

constexpr std::array<AlgorithmName, 5> kAlgorithmNames{{
    {OptimizerAlgorithm::kPatternSearch, "pattern_search"},
    {OptimizerAlgorithm::kDirectL, "direct_l"},
    {OptimizerAlgorithm::kBobyqa, "bobyqa"},
    {OptimizerAlgorithm::kSubplex, "subplex"},
    {OptimizerAlgorithm::kCobyla, "cobyla"},
}};

}  // namespace

std::string_view toString(OptimizerAlgorithm algorithm) {
  for (const AlgorithmName& a : kAlgorithmNames) {
    if (a.algorithm == algorithm) return a.name;
  }
  return {};
}

std::optional<OptimizerAlgorithm> optimizerAlgorithmFromString(std::string_view name) {
  for (const AlgorithmName& a : kAlgorithmNames) {
    if (a.name == name) return a.algorithm;
  }
  return std::nullopt;
}

void TrajectoryOptimizerParams::validate(const std::string& prefix) const {
  requireNonNegative(weight_time, prefix + ".weight_time");
  requireNonNegative(weight_distance, prefix + ".weight_distance");
  if (!(weight_time + weight_distance > 0.0)) {
    throw ConfigError(prefix + ".weight_time",
                      "weight_time + weight_distance must be > 0 (both are 0)");
  }
  static constexpr std::array<const char*, 3> kAxis{"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const std::string field = prefix + ".box_half_m." + kAxis[static_cast<std::size_t>(k)];
    requirePositive(box_half_m[k], field);
    requireInRange(box_half_m[k], 0.0, 5.0, field);
  }
  if (max_evaluations < 1 || max_evaluations > 1000000) {
    throw ConfigError(prefix + ".max_evaluations", "expected an integer in [1, 1000000], got " +
                                                       std::to_string(max_evaluations));
  }
  requireNonNegative(min_segment_m, prefix + ".min_segment_m");
  requirePositive(distance_cap_m, prefix + ".distance_cap_m");
  requirePositive(min_step_m, prefix + ".min_step_m");
  if (toString(algorithm).empty()) {
    throw ConfigError(prefix + ".algorithm",
                      "expected one of pattern_search, direct_l, bobyqa, subplex, cobyla");
  }
}

namespace {

// D never drops below this [m], so D0 / D stays finite.
constexpr double kMinMeanDistance_m = 1e-3;
// A candidate must lower F by more than this to be accepted.
constexpr double kImproveEps = 1e-12;
// Horizontal lengths below this [m] have no direction of travel.
constexpr double kVerticalEps_m = 1e-9;
// The NLopt methods see an infeasible point as kPenalty * (F0 + violation): the reference's x100
// factor, graded by how far the constraints are broken so local methods have a slope to follow.
constexpr double kPenalty = 100.0;

// Per-segment limits: the paper's, loosened to the input segment's own value where it breaks them.
struct SegmentLimits {
  double min_length_m = 0.0;
  double max_length_m = 0.0;
  double max_elevation_rad = 0.0;
};

struct SegmentShape {
  double length_m;
  double elevation_rad;
};

SegmentShape shapeOf(const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  return {d.norm(), std::atan2(std::abs(d.z()), std::hypot(d.x(), d.y()))};
}

// How far a segment breaks its sensor / minimum-distance limits (0 when it keeps them).
double shapeViolation(const SegmentShape& s, const SegmentLimits& l) {
  return std::max(0.0, l.min_length_m - s.length_m) + std::max(0.0, s.length_m - l.max_length_m) +
         std::max(0.0, s.elevation_rad - l.max_elevation_rad);
}

bool shapeOk(const SegmentShape& s, const SegmentLimits& l) {
  return s.length_m >= l.min_length_m && s.length_m <= l.max_length_m &&
         s.elevation_rad <= l.max_elevation_rad;
}

struct DistanceSum {
  double sum_m = 0.0;
  int count = 0;
};

// One refinement call: the input, its limits and normalisers, and the evaluation of candidates.
// Positions of the intermediate waypoints are the variables; everything else is fixed.
class Problem {
 public:
  Problem(const CollisionChecker& collision, const Esdf& esdf, const RobotParams& robot,
          const MotionModelParams& motion, const CameraParams& sensor,
          const TrajectoryOptimizerParams& params, const std::vector<Pose>& input)
      : collision_(collision),
        esdf_(esdf),
        robot_(robot),
        motion_(motion),
        params_(params),
        res_m_(esdf.lattice().resolution()),
        input_(input) {
    const std::size_t n = input.size();
    const double max_elev = 0.5 * sensor.vfov_deg * std::numbers::pi / 180.0;
    limits_.resize(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const SegmentShape s = shapeOf(input[i].position_m, input[i + 1].position_m);
      limits_[i].min_length_m = std::min(params.min_segment_m, s.length_m);
      limits_[i].max_length_m = std::max(sensor.range_m, s.length_m);
      limits_[i].max_elevation_rad = std::max(max_elev, s.elevation_rad);
    }
    std::vector<Pose> reference = input;
    setYaws(reference);
    t0_s_ = pathTime(reference);
    d0_m_ = meanDistance(reference);
  }

  [[nodiscard]] std::size_t size() const { return input_.size(); }
  [[nodiscard]] const std::vector<Pose>& input() const { return input_; }
  [[nodiscard]] double t0_s() const { return t0_s_; }
  [[nodiscard]] double d0_m() const { return d0_m_; }
  [[nodiscard]] double initialObjective() const {
    return params_.weight_time + params_.weight_distance;
  }
  [[nodiscard]] const TrajectoryOptimizerParams& params() const { return params_; }
  [[nodiscard]] const Esdf& esdf() const { return esdf_; }
  [[nodiscard]] const SegmentLimits& limits(std::size_t segment) const { return limits_[segment]; }

  // Intermediate yaws follow the outgoing segment (the previous yaw when it is vertical); the
  // start's and the goal's yaws are kept.
  static void setYaws(std::vector<Pose>& poses) {
    for (std::size_t i = 1; i + 1 < poses.size(); ++i) {
      const Vec3 d = poses[i + 1].position_m - poses[i].position_m;
      poses[i].yaw_rad = std::hypot(d.x(), d.y()) > kVerticalEps_m ? std::atan2(d.y(), d.x())
                                                                   : poses[i - 1].yaw_rad;
    }
  }

  // Motion-model time of `poses` (yaws already set) from rest at the first one.
  [[nodiscard]] double pathTime(const std::vector<Pose>& poses) const {
    tail_.assign(poses.begin() + 1, poses.end());
    return estimateTrajectoryTime_s(poses.front(), tail_, robot_, motion_);
  }

  // Capped, clamped ESDF distances at points at most one resolution apart on [a, b), end excluded.
  [[nodiscard]] DistanceSum segmentDistance(const Vec3& a, const Vec3& b) const {
    const double len = (b - a).norm();
    const int k = std::max(1, static_cast<int>(std::ceil(len / res_m_ - 1e-9)));
    DistanceSum out;
    for (int j = 0; j < k; ++j) {
      out.sum_m += sampleDistance(a + (b - a) * (static_cast<double>(j) / k));
    }
    out.count = k;
    return out;
  }

  [[nodiscard]] double sampleDistance(const Vec3& p) const {
    return std::clamp(esdf_.distance(p), 0.0, params_.distance_cap_m);
  }

  // D of a whole path: every segment's samples plus the goal.
  [[nodiscard]] double meanDistance(const std::vector<Pose>& poses) const {
    DistanceSum total;
    for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
      const DistanceSum s = segmentDistance(poses[i].position_m, poses[i + 1].position_m);
      total.sum_m += s.sum_m;
      total.count += s.count;
    }
    total.sum_m += sampleDistance(poses.back().position_m);
    total.count += 1;
    return total.sum_m / total.count;
  }

  // F from its two terms (either may be skipped when its weight is zero).
  [[nodiscard]] double objective(double time_s, double mean_distance_m) const {
    double f = 0.0;
    if (params_.weight_time > 0.0) f += params_.weight_time * time_s / t0_s_;
    if (params_.weight_distance > 0.0) {
      f += params_.weight_distance * std::max(d0_m_, kMinMeanDistance_m) /
           std::max(mean_distance_m, kMinMeanDistance_m);
    }
    return f;
  }

  [[nodiscard]] bool segmentFree(const Vec3& a, const Vec3& b) const {
    return collision_.segmentFree(a, b);
  }

  // True if every segment of `poses` keeps its limits and is collision-free.
  [[nodiscard]] bool feasible(const std::vector<Pose>& poses) const {
    for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
      const Vec3& a = poses[i].position_m;
      const Vec3& b = poses[i + 1].position_m;
      if (!shapeOk(shapeOf(a, b), limits_[i]) || !segmentFree(a, b)) return false;
    }
    return true;
  }

  // The waypoint box of waypoint i (intermediate only).
  [[nodiscard]] Vec3 boxMin(std::size_t i) const {
    return input_[i].position_m - params_.box_half_m;
  }
  [[nodiscard]] Vec3 boxMax(std::size_t i) const {
    return input_[i].position_m + params_.box_half_m;
  }

 private:
  const CollisionChecker& collision_;
  const Esdf& esdf_;
  const RobotParams& robot_;
  const MotionModelParams& motion_;
  const TrajectoryOptimizerParams& params_;
  double res_m_;
  const std::vector<Pose>& input_;
  std::vector<SegmentLimits> limits_;
  double t0_s_ = 0.0;
  double d0_m_ = 0.0;
  mutable std::vector<Pose> tail_;  // scratch for pathTime
};

// The outcome of one search: the best feasible positions found and their objective.
struct SearchOutcome {
  std::vector<Pose> poses;
  double objective = 0.0;
  int evaluations = 0;
};

// Compass search over one waypoint at a time with an extreme barrier. A move of waypoint i
// changes only segments i - 1 and i, so the cheap checks and the distance sums are updated
// locally and collision sweeps are run only for a candidate that lowers F (an infeasible
// candidate is rejected whatever its F, so checking it later changes nothing).
SearchOutcome patternSearch(const Problem& pb) {
  const TrajectoryOptimizerParams& prm = pb.params();
  const std::size_t n = pb.size();
  const bool use_time = prm.weight_time > 0.0;
  const bool use_distance = prm.weight_distance > 0.0;

  std::vector<Pose> poses = pb.input();
  Problem::setYaws(poses);
  std::vector<DistanceSum> seg(n - 1);
  DistanceSum total;
  if (use_distance) {
    for (std::size_t i = 0; i + 1 < n; ++i) {
      seg[i] = pb.segmentDistance(poses[i].position_m, poses[i + 1].position_m);
      total.sum_m += seg[i].sum_m;
      total.count += seg[i].count;
    }
    total.sum_m += pb.sampleDistance(poses.back().position_m);
    total.count += 1;
  }
  double f_cur = pb.initialObjective();
  int evals = 0;

  std::vector<Pose> trial = poses;
  // Tries waypoint i at c; keeps it if feasible and better.
  auto tryMove = [&](std::size_t i, const Vec3& c) {
    ++evals;
    const Vec3& a = poses[i - 1].position_m;
    const Vec3& b = poses[i + 1].position_m;
    if (!shapeOk(shapeOf(a, c), pb.limits(i - 1)) || !shapeOk(shapeOf(c, b), pb.limits(i))) {
      return false;
    }
    DistanceSum s_in, s_out;
    double mean = 0.0;
    if (use_distance) {
      s_in = pb.segmentDistance(a, c);
      s_out = pb.segmentDistance(c, b);
      const double sum = total.sum_m - seg[i - 1].sum_m - seg[i].sum_m + s_in.sum_m + s_out.sum_m;
      const int count = total.count - seg[i - 1].count - seg[i].count + s_in.count + s_out.count;
      mean = sum / count;
    }
    trial[i].position_m = c;
    Problem::setYaws(trial);
    const double time = use_time ? pb.pathTime(trial) : 0.0;
    const double f = pb.objective(time, mean);
    if (!(f < f_cur - kImproveEps) || !pb.segmentFree(a, c) || !pb.segmentFree(c, b)) {
      trial = poses;
      return false;
    }
    poses = trial;
    f_cur = f;
    if (use_distance) {
      total.sum_m += s_in.sum_m + s_out.sum_m - seg[i - 1].sum_m - seg[i].sum_m;
      total.count += s_in.count + s_out.count - seg[i - 1].count - seg[i].count;
      seg[i - 1] = s_in;
      seg[i] = s_out;
    }
    return true;
  };

  const Vec3& h = prm.box_half_m;
  double scale = 1.0;  // step = scale * box half, per axis
  std::array<Vec3, 7> moves;
  while (evals < prm.max_evaluations && scale * h.maxCoeff() >= prm.min_step_m) {
    const Vec3 step = scale * h;
    bool moved = false;
    for (std::size_t i = 1; i + 1 < n && evals < prm.max_evaluations; ++i) {
      const Vec3 p = poses[i].position_m;
      int count = 0;
      // A search move first, up the ESDF (away from the nearest obstacle, which the axis moves
      // find only in pieces), then the six axis moves of the poll. A move towards the
      // neighbours' midpoint was tried too and lost in bench_optimizer (docs/optimization.md).
      if (use_distance && pb.sampleDistance(p) < prm.distance_cap_m) {
        const Vec3 g = pb.esdf().gradient(p);
        if (g.norm() > 0.0) moves[count++] = g.normalized().cwiseProduct(step);
      }
      for (int k = 0; k < 3; ++k) {
        Vec3 e = Vec3::Zero();
        e[k] = step[k];
        moves[count++] = e;
        moves[count++] = -e;
      }
      const Vec3 lo = pb.boxMin(i);
      const Vec3 hi = pb.boxMax(i);
      for (int m = 0; m < count && evals < prm.max_evaluations; ++m) {
        const Vec3 c = (p + moves[m]).cwiseMax(lo).cwiseMin(hi);
        if ((c - p).squaredNorm() < 1e-24) continue;
        if (tryMove(i, c)) {
          moved = true;
          break;
        }
      }
    }
    if (!moved) scale *= 0.5;
  }
  return {std::move(poses), f_cur, evals};
}

// The NLopt methods: variables are the intermediate waypoints' offsets from the input in units of
// the box half extents, so every variable lives in [-1, 1] and x = 0 is the input.
class NloptSearch {
 public:
  explicit NloptSearch(const Problem& pb) : pb_(pb), best_poses_(pb.input()), trial_(pb.input()) {
    Problem::setYaws(best_poses_);
    best_f_ = pb.initialObjective();
  }

  SearchOutcome run(nlopt_algorithm algorithm) {
    const TrajectoryOptimizerParams& prm = pb_.params();
    const unsigned dim = static_cast<unsigned>(3 * (pb_.size() - 2));
    nlopt_opt opt = nlopt_create(algorithm, dim);
    if (opt == nullptr) return outcome();
    opt_ = opt;
    std::vector<double> x(dim, 0.0);
    nlopt_set_lower_bounds1(opt, -1.0);
    nlopt_set_upper_bounds1(opt, 1.0);
    nlopt_set_min_objective(opt, &NloptSearch::callback, this);
    nlopt_set_maxeval(opt, prm.max_evaluations);
    if (algorithm != NLOPT_GN_DIRECT_L) {
      nlopt_set_initial_step1(opt, 0.5);
      nlopt_set_xtol_abs1(opt, prm.min_step_m / prm.box_half_m.maxCoeff());
    }
    double minf = 0.0;
    // Any result code (including NLOPT_ROUNDOFF_LIMITED and NLOPT_FORCED_STOP) leaves the best
    // feasible point seen in best_poses_; the code itself adds nothing.
    static_cast<void>(nlopt_optimize(opt, x.data(), &minf));
    nlopt_destroy(opt);
    opt_ = nullptr;
    if (error_) std::rethrow_exception(error_);
    return outcome();
  }

 private:
  static double callback(unsigned dim, const double* x, double* grad, void* data) {
    static_cast<void>(grad);  // derivative-free methods only
    auto* self = static_cast<NloptSearch*>(data);
    try {
      return self->evaluate(dim, x);
    } catch (...) {
      // Exceptions must not cross NLopt's C frames: stop it and rethrow after cleanup.
      self->error_ = std::current_exception();
      nlopt_force_stop(self->opt_);
      return HUGE_VAL;
    }
  }

  // Every evaluation is complete (all constraints checked), as in the reference: infeasible
  // points get the graded penalty.
  double evaluate(unsigned dim, const double* x) {
    ++evaluations_;
    const Vec3& h = pb_.params().box_half_m;
    for (unsigned v = 0; v < dim; v += 3) {
      const std::size_t i = 1 + v / 3;
      Vec3 off(x[v], x[v + 1], x[v + 2]);
      off = off.cwiseMax(-1.0).cwiseMin(1.0);
      trial_[i].position_m = pb_.input()[i].position_m + off.cwiseProduct(h);
    }
    double violation = 0.0;
    for (std::size_t s = 0; s + 1 < trial_.size(); ++s) {
      const Vec3& a = trial_[s].position_m;
      const Vec3& b = trial_[s + 1].position_m;
      violation += shapeViolation(shapeOf(a, b), pb_.limits(s));
      if (!pb_.segmentFree(a, b)) violation += 1.0;
    }
    if (violation > 0.0) return kPenalty * (pb_.initialObjective() + violation);
    Problem::setYaws(trial_);
    const TrajectoryOptimizerParams& prm = pb_.params();
    const double time = prm.weight_time > 0.0 ? pb_.pathTime(trial_) : 0.0;
    const double mean = prm.weight_distance > 0.0 ? pb_.meanDistance(trial_) : 0.0;
    const double f = pb_.objective(time, mean);
    if (f < best_f_ - kImproveEps) {
      best_f_ = f;
      best_poses_ = trial_;
    }
    return f;
  }

  SearchOutcome outcome() const { return {best_poses_, best_f_, evaluations_}; }

  const Problem& pb_;
  std::vector<Pose> best_poses_;
  double best_f_ = 0.0;
  std::vector<Pose> trial_;
  int evaluations_ = 0;
  nlopt_opt opt_ = nullptr;
  std::exception_ptr error_;
};

nlopt_algorithm toNlopt(OptimizerAlgorithm a) {
  switch (a) {
    case OptimizerAlgorithm::kDirectL:
      return NLOPT_GN_DIRECT_L;
    case OptimizerAlgorithm::kBobyqa:
      return NLOPT_LN_BOBYQA;
    case OptimizerAlgorithm::kSubplex:
      return NLOPT_LN_SBPLX;
    case OptimizerAlgorithm::kCobyla:
      return NLOPT_LN_COBYLA;
    case OptimizerAlgorithm::kPatternSearch:
      break;
  }
  return NLOPT_GN_DIRECT_L;
}

double pathLength(const std::vector<Pose>& poses) {
  double len = 0.0;
  for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
    len += (poses[i + 1].position_m - poses[i].position_m).norm();
  }
  return len;
}

bool allFinite(const std::vector<Pose>& poses) {
  return std::all_of(poses.begin(), poses.end(), [](const Pose& p) {
    return p.position_m.allFinite() && std::isfinite(p.yaw_rad);
  });
}

}  // namespace

TrajectoryOptimizer::TrajectoryOptimizer(const CollisionChecker& collision, const Esdf& esdf,
                                         const RobotParams& robot, const MotionModelParams& motion,
                                         const CameraParams& sensor,
                                         const TrajectoryOptimizerParams& params)
    : collision_(collision),
      esdf_(esdf),
      robot_(robot),
      motion_(motion),
      sensor_(sensor),
      params_(params) {
  robot_.validate();
  motion_.validate();
  sensor_.validate();
  params_.validate();
}

OptimizationResult TrajectoryOptimizer::optimize(const std::vector<Pose>& waypoints) const {
  OptimizationResult result;
  result.waypoints = waypoints;
  result.initial_objective = params_.weight_time + params_.weight_distance;
  result.objective = result.initial_objective;
  if (!allFinite(waypoints)) {
    result.input_feasible = false;
    return result;
  }
  if (waypoints.size() < 3) return result;

  const Problem pb(collision_, esdf_, robot_, motion_, sensor_, params_, waypoints);
  // The input's own yaw-normalised version is the feasibility and ratio reference.
  std::vector<Pose> reference = waypoints;
  Problem::setYaws(reference);
  if (!pb.feasible(reference)) {
    result.input_feasible = false;
    return result;
  }
  // Nothing to trade against when the input takes no time (all waypoints at one pose).
  if (!(pb.t0_s() > 0.0)) return result;

  const SearchOutcome found = params_.algorithm == OptimizerAlgorithm::kPatternSearch
                                  ? patternSearch(pb)
                                  : NloptSearch(pb).run(toNlopt(params_.algorithm));
  result.evaluations = found.evaluations;
  if (!(found.objective < result.initial_objective - kImproveEps)) return result;
  // Defensive: the searches accept feasible points only; re-check the whole path before handing
  // it out, since returning an infeasible path is the one thing this must never do.
  if (!pb.feasible(found.poses)) return result;

  const double t_opt = pb.pathTime(found.poses);
  const double d_opt = pb.meanDistance(found.poses);
  const double f_opt = pb.objective(t_opt, d_opt);
  // The searches sum distances incrementally; the from-scratch value decides.
  if (!(f_opt < result.initial_objective)) return result;
  result.waypoints = found.poses;
  result.improved = true;
  result.objective = f_opt;
  result.time_ratio = t_opt / pb.t0_s();
  const double l0 = pathLength(reference);
  result.length_ratio = l0 > 0.0 ? pathLength(found.poses) / l0 : 1.0;
  result.distance_ratio = pb.d0_m() > 0.0 ? d_opt / pb.d0_m() : 1.0;
  return result;
}

}  // namespace dep
