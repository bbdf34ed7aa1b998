#include "dep/planning/obstacle_predictor.h"

#include <cmath>

#include "dep/core/config_error.h"

namespace dep {

namespace {

// Sample counts above this are a configuration mistake (and would make every check slow).
constexpr double kMaxSamples = 1e5;

// Number of whole steps that fit in `duration_s`, tolerating rounding (4.0 / 0.1 is 40, not 39).
long wholeSteps(double duration_s, double step_s) {
  return static_cast<long>(std::floor(duration_s / step_s + 1e-9));
}

// First obstacle (in the predictor's order) whose predicted box at `time_s` overlaps the robot
// box around `p`, or nullptr.
const TrackedObstacle* conflictAt(const ObstaclePredictor& predictor, const Vec3& p, double time_s,
                                  const Vec3& half_m) {
  const Aabb robot(p - half_m, p + half_m);
  for (const TrackedObstacle& o : predictor.obstacles()) {
    if (predictor.predictBox(o, time_s).intersects(robot)) return &o;
  }
  return nullptr;
}

}  // namespace

void ThreatParams::validate(const std::string& prefix) const {
  requirePositive(horizon_s, prefix + ".horizon_s");
  requirePositive(step_s, prefix + ".step_s");
  if (step_s > horizon_s) {
    throw ConfigError(prefix + ".step_s", "expected a step no longer than horizon_s (" +
                                              std::to_string(horizon_s) + " s), got " +
                                              std::to_string(step_s));
  }
  if (horizon_s / step_s > kMaxSamples) {
    throw ConfigError(prefix + ".step_s", "expected at most 1e5 samples per horizon, got " +
                                              std::to_string(horizon_s / step_s));
  }
  requireInRange(margin_m, 0.0, 10.0, prefix + ".margin_m");
  requireInRange(vertical_margin_m, 0.0, 10.0, prefix + ".vertical_margin_m");
}

Threat findThreat(const ObstaclePredictor& predictor,
                  const std::function<Vec3(double time_s)>& robot_at, double now_s,
                  const Vec3& robot_half_extent_m, const ThreatParams& params) {
  Threat threat;
  if (predictor.obstacles().empty()) return threat;
  const Vec3 half = robot_half_extent_m + params.marginVector();
  const long n = wholeSteps(params.horizon_s, params.step_s);
  // Samples k * step for k = 0..n, then the horizon's end if the steps fall short of it.
  const bool extra_end = static_cast<double>(n) * params.step_s < params.horizon_s - 1e-9;
  for (long k = 0; k <= n + (extra_end ? 1 : 0); ++k) {
    const double t = now_s + (k <= n ? static_cast<double>(k) * params.step_s : params.horizon_s);
    const Vec3 p = robot_at(t);
    if (const TrackedObstacle* o = conflictAt(predictor, p, t, half)) {
      threat.threatened = true;
      threat.time_s = t;
      threat.obstacle_id = o->id;
      threat.robot_position_m = p;
      return threat;
    }
  }
  return threat;
}

bool segmentThreatened(const ObstaclePredictor& predictor, const Vec3& a, const Vec3& b, double t_a,
                       double t_b, double now_s, const Vec3& robot_half_extent_m,
                       const ThreatParams& params) {
  if (predictor.obstacles().empty()) return false;
  const Vec3 half = robot_half_extent_m + params.marginVector();
  const double end_s = now_s + params.horizon_s;
  const double duration = t_b - t_a;
  if (!(duration > 0.0)) {
    // No time passes: both ends are where the robot is at t_a.
    if (t_a > end_s + 1e-9) return false;
    return conflictAt(predictor, a, t_a, half) != nullptr ||
           conflictAt(predictor, b, t_a, half) != nullptr;
  }
  auto at = [&](double t) -> Vec3 { return a + (b - a) * ((t - t_a) / duration); };
  const long n = wholeSteps(duration, params.step_s);
  for (long k = 0; k <= n; ++k) {
    const double t = t_a + static_cast<double>(k) * params.step_s;
    if (t > end_s + 1e-9) return false;  // samples only get later
    if (conflictAt(predictor, at(t), t, half) != nullptr) return true;
  }
  if (t_b > end_s + 1e-9) return false;
  return conflictAt(predictor, b, t_b, half) != nullptr;
}

}  // namespace dep
