#include "dep/planning/obstacle_predictor.h"

#include <algorithm>
#include <cmath>
#include <utility>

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
    if (mayOverlap(predictor, o, robot, time_s)) return &o;
  }
  return nullptr;
}

// True if the 2D segment a-b meets the closed rectangle [lo, hi] (Liang-Barsky clipping).
bool segmentMeetsRect(const Vec3& a, const Vec3& b, const Vec3& lo, const Vec3& hi) {
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 2; ++k) {
    const double d = b[k] - a[k];
    if (std::abs(d) < 1e-12) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d, tb = (hi[k] - a[k]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// Distance in the plane from point p to the rectangle [lo, hi] (x and y only).
double pointRectDistance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
  const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
  return std::hypot(dx, dy);
}

}  // namespace

Vec3 xyNearestOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Eigen::Vector2d ab = (b - a).head<2>();
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).head<2>().dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + s * (b - a);
}

double xySegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  return (p - xyNearestOnSegment(p, a, b)).head<2>().norm();
}

std::pair<Vec3, Vec3> ghostSpanAt(const TrackedObstacle& o, double time_s) {
  if (!o.ghost) return {o.position_m, o.position_m};
  const GhostLane& g = *o.ghost;
  const double grow = g.spread_mps * std::max(0.0, time_s - o.stamp_s);
  const double lo = std::max(g.min_m, g.lo_m - grow);
  const double hi = std::min(g.max_m, g.hi_m + grow);
  return {o.position_m + std::min(lo, hi) * g.direction, o.position_m + hi * g.direction};
}

Eigen::Vector2d ghostSeparation(const TrackedObstacle& ghost, const Aabb& box, double time_s) {
  const auto [a, b] = ghostSpanAt(ghost, time_s);
  const Vec3 lo = box.min - ghost.half_extent_m;
  const Vec3 hi = box.max + ghost.half_extent_m;
  const double dz = std::max({lo.z() - a.z(), 0.0, a.z() - hi.z()});
  if (segmentMeetsRect(a, b, lo, hi)) return {0.0, dz};
  // Apart: the nearest points are an end of the segment or a corner of the rectangle.
  double d = std::min(pointRectDistance(a, lo, hi), pointRectDistance(b, lo, hi));
  for (const Vec3& c : {Vec3(lo.x(), lo.y(), 0.0), Vec3(lo.x(), hi.y(), 0.0),
                        Vec3(hi.x(), lo.y(), 0.0), Vec3(hi.x(), hi.y(), 0.0)}) {
    d = std::min(d, xySegmentDistance(c, a, b));
  }
  return {d, dz};
}

bool mayOverlap(const ObstaclePredictor& predictor, const TrackedObstacle& o, const Aabb& robot,
                double time_s) {
  if (!o.ghost) return predictor.predictBox(o, time_s).intersects(robot);
  // The body swept along the span meets the robot box iff the span meets the robot box grown
  // by the body's half extents.
  const auto [a, b] = ghostSpanAt(o, time_s);
  const Vec3 lo = robot.min - o.half_extent_m;
  const Vec3 hi = robot.max + o.half_extent_m;
  if (a.z() < lo.z() || a.z() > hi.z()) return false;
  return segmentMeetsRect(a, b, lo, hi);
}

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
