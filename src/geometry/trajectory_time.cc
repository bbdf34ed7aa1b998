#include "dep/geometry/trajectory_time.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "dep/core/config_error.h"

namespace dep {
namespace {

using Vec4 = Eigen::Vector4d;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Nodes closer than this (4-D metres) are merged; speeds below this count as rest.
constexpr double kLengthEps = 1e-9;
constexpr double kSpeedEps = 1e-9;
// Deflections below this are straight; above pi minus this are reversals.
constexpr double kAngleEps = 1e-9;

struct Limits {
  double speed;  // bound on ds/dt
  double accel;  // bound on |d2s/dt2|
};

// Bounds on ds/dt and d2s/dt2 along a straight 4-D segment with unit direction d: the position
// moves at |P d| ds/dt and the yaw at |d_w| / rho ds/dt.
Limits lineLimits(const RobotParams& r, double rho, const Vec4& d) {
  const double p = d.head<3>().norm();
  const double w = std::abs(d[3]) / rho;
  Limits lim{kInf, kInf};
  if (p > 0.0) {
    lim.speed = std::min(lim.speed, r.max_speed_mps / p);
    lim.accel = std::min(lim.accel, r.max_accel_mps2 / p);
  }
  if (w > 0.0) {
    lim.speed = std::min(lim.speed, r.max_yaw_rate_radps / w);
    lim.accel = std::min(lim.accel, r.max_yaw_accel_radps2 / w);
  }
  return lim;
}

// max over phi in [0, theta] of |cos(phi) a + sin(phi) b|, given aa = a.a, bb = b.b, ab = a.b.
// The squared norm is a sinusoid in 2*phi, so its maximum is at an end or at a crest.
double maxNormOnArc(double aa, double bb, double ab, double theta) {
  auto f = [&](double phi) {
    const double c = std::cos(phi);
    const double s = std::sin(phi);
    return aa * c * c + 2.0 * ab * s * c + bb * s * s;
  };
  double best = std::max(f(0.0), f(theta));
  const double crest = 0.5 * std::atan2(2.0 * ab, aa - bb);
  for (int k = -1; k <= 2; ++k) {
    const double phi = crest + k * std::numbers::pi;
    if (phi > 0.0 && phi < theta) best = std::max(best, f(phi));
  }
  return std::sqrt(std::max(best, 0.0));
}

double safeRatio(double limit, double rate) { return rate > 0.0 ? limit / rate : kInf; }

}  // namespace

void MotionModelParams::validate(const std::string& prefix) const {
  requireNonNegative(corner_tolerance_m, prefix + ".corner_tolerance_m");
}

TrajectoryProfile TrajectoryProfile::build(const RobotParams& robot, const MotionModelParams& model,
                                           const std::vector<Vec4>& nodes, double start_speed,
                                           const std::vector<int>& waypoint_nodes, bool arc_start,
                                           bool* feasible, bool stop_at_first) {
  if (feasible != nullptr) *feasible = true;
  const auto infeasible = [&]() {
    if (feasible != nullptr) *feasible = false;
    return TrajectoryProfile();
  };
  TrajectoryProfile prof;
  prof.rho_ = robot.max_speed_mps / robot.max_yaw_rate_radps;
  prof.end_ = nodes.back();
  const int m = static_cast<int>(nodes.size()) - 1;
  std::vector<double> node_time(nodes.size(), 0.0);
  if (m <= 0) {
    prof.waypoint_times_s_.assign(waypoint_nodes.size(), 0.0);
    return prof;
  }
  const double rho = prof.rho_;

  std::vector<Vec4> dir(m);
  std::vector<double> len(m);
  std::vector<Limits> lim(m);
  for (int k = 0; k < m; ++k) {
    const Vec4 diff = nodes[k + 1] - nodes[k];
    len[k] = diff.norm();
    dir[k] = diff / len[k];
    lim[k] = lineLimits(robot, rho, dir[k]);
  }

  // Corners at the interior nodes: a tangent arc, a pass-through, or a stop.
  struct Corner {
    enum Kind { kStraight, kStop, kArc } kind = kStop;
    double tangent = 0.0;  // distance from the node to each arc end along the segments
    double radius = 0.0;
    double theta = 0.0;  // deflection angle
    Vec4 normal = Vec4::Zero();
    double max_speed = 0.0;  // bound on ds/dt at (through) the corner
  };
  std::vector<Corner> corner(m + 1);
  const double tol = model.corner_tolerance_m;
  for (int k = 1; k < m; ++k) {
    Corner& c = corner[k];
    const double cos_t = std::clamp(dir[k - 1].dot(dir[k]), -1.0, 1.0);
    const Vec4 n_raw = dir[k] - cos_t * dir[k - 1];
    const double sin_t = n_raw.norm();
    c.theta = std::atan2(sin_t, cos_t);
    if (c.theta < kAngleEps) {
      c.kind = Corner::kStraight;
      c.max_speed = std::min(lim[k - 1].speed, lim[k].speed);
      continue;
    }
    if (stop_at_first && k == 1) continue;  // a stop
    const bool start_arc = arc_start && k == 1;
    if (start_arc && (c.theta > std::numbers::pi - kAngleEps || len[0] > 0.5 * len[1])) {
      return infeasible();
    }
    if (!start_arc && (tol <= 0.0 || c.theta > std::numbers::pi - kAngleEps)) continue;  // stop
    const double half = 0.5 * c.theta;
    double r = 0.0;
    double t = 0.0;
    if (start_arc) {
      // The arc begins where the vehicle is: its tangent length is the whole first segment.
      t = len[0];
      r = t / std::tan(half);
    } else {
      // The arc's midpoint is r (1 / cos(half) - 1) from the node; make that the tolerance.
      const double s4 = std::sin(0.5 * half);
      r = tol * std::cos(half) / (2.0 * s4 * s4);
      t = r * std::tan(half);
      const double t_cap = 0.5 * std::min(len[k - 1], len[k]);
      if (t > t_cap) {
        t = t_cap;
        r = t / std::tan(half);
      }
    }
    if (r * c.theta < kLengthEps) continue;  // stop
    c.kind = Corner::kArc;
    c.tangent = t;
    c.radius = r;
    c.normal = n_raw / sin_t;
    // Along the arc X' = cos(phi) d + sin(phi) n and X'' = (cos(phi) n - sin(phi) d) / r.
    const Vec4& d = dir[k - 1];
    const Vec4& n = c.normal;
    const Eigen::Vector3d dp = d.head<3>();
    const Eigen::Vector3d np = n.head<3>();
    const double vel_p = maxNormOnArc(dp.squaredNorm(), np.squaredNorm(), dp.dot(np), c.theta);
    const double vel_w =
        maxNormOnArc(d[3] * d[3], n[3] * n[3], d[3] * n[3], c.theta) / rho;  // rad per metre
    const double acc_p = maxNormOnArc(np.squaredNorm(), dp.squaredNorm(), -np.dot(dp), c.theta) / r;
    const double acc_w = maxNormOnArc(n[3] * n[3], d[3] * d[3], -n[3] * d[3], c.theta) / (rho * r);
    c.max_speed =
        std::min({safeRatio(robot.max_speed_mps, vel_p), safeRatio(robot.max_yaw_rate_radps, vel_w),
                  std::sqrt(safeRatio(robot.max_accel_mps2, acc_p)),
                  std::sqrt(safeRatio(robot.max_yaw_accel_radps2, acc_w))});
  }

  // Straight part of every segment between its corners' arcs.
  std::vector<double> straight(m);
  for (int k = 0; k < m; ++k) {
    straight[k] = std::max(0.0, len[k] - corner[k].tangent - corner[k + 1].tangent);
  }

  // Speeds at the junctions (constant through each arc): backward then forward passes.
  std::vector<double> w(m + 1, 0.0);
  w[0] = std::min(start_speed, lim[0].speed);
  for (int k = 1; k < m; ++k) w[k] = corner[k].kind == Corner::kStop ? 0.0 : corner[k].max_speed;
  w[m] = 0.0;
  for (int k = m - 1; k >= 1; --k) {
    w[k] = std::min(w[k], std::sqrt(w[k + 1] * w[k + 1] + 2.0 * lim[k].accel * straight[k]));
  }
  for (int k = 1; k < m; ++k) {
    w[k] =
        std::min(w[k], std::sqrt(w[k - 1] * w[k - 1] + 2.0 * lim[k - 1].accel * straight[k - 1]));
  }
  // An arc start has no straight part to brake on: it must be flown at the start speed.
  if (arc_start && (m < 2 || corner[1].kind != Corner::kArc || w[1] < w[0] - 1e-9)) {
    return infeasible();
  }

  double t = 0.0;
  auto push_phase = [&](int piece, double dt, double s0, double v0, double accel) {
    if (!(dt > 0.0)) return;
    prof.phases_.push_back({t, dt, piece, s0, v0, accel});
    t += dt;
  };
  for (int k = 0; k < m; ++k) {
    // Straight part of segment k.
    const double l = straight[k];
    if (l > 0.0) {
      Piece line;
      line.start = nodes[k] + corner[k].tangent * dir[k];
      line.dir = dir[k];
      line.length = l;
      prof.pieces_.push_back(line);
      const int id = static_cast<int>(prof.pieces_.size()) - 1;
      const double a = w[k];
      const double b = w[k + 1];
      const double acc = lim[k].accel;
      if (a * a - b * b > 2.0 * acc * l) {
        // Only reachable through rounding (the lead-in makes every start stoppable): brake
        // uniformly over the segment.
        const double dec = (a * a - b * b) / (2.0 * l);
        push_phase(id, (a - b) / dec, 0.0, a, -dec);
      } else {
        const double peak =
            std::max({std::min(lim[k].speed, std::sqrt(acc * l + 0.5 * (a * a + b * b))), a, b});
        const double d_acc = (peak * peak - a * a) / (2.0 * acc);
        const double d_dec = (peak * peak - b * b) / (2.0 * acc);
        const double d_cruise = std::max(0.0, l - d_acc - d_dec);
        push_phase(id, (peak - a) / acc, 0.0, a, acc);
        if (peak > 0.0) push_phase(id, d_cruise / peak, d_acc, peak, 0.0);
        push_phase(id, (peak - b) / acc, d_acc + d_cruise, peak, -acc);
      }
    }
    if (k + 1 >= m) break;
    const Corner& c = corner[k + 1];
    if (c.kind == Corner::kArc && w[k + 1] > kSpeedEps) {
      Piece arc;
      arc.arc = true;
      arc.start = nodes[k + 1] - c.tangent * dir[k] + c.radius * c.normal;  // centre
      arc.dir = dir[k];
      arc.normal = c.normal;
      arc.radius = c.radius;
      arc.length = c.radius * c.theta;
      prof.pieces_.push_back(arc);
      const double dt = arc.length / w[k + 1];
      node_time[k + 1] = t + 0.5 * dt;
      push_phase(static_cast<int>(prof.pieces_.size()) - 1, dt, 0.0, w[k + 1], 0.0);
    } else {
      node_time[k + 1] = t;
    }
  }
  prof.duration_s_ = t;
  node_time[m] = t;
  prof.waypoint_times_s_.reserve(waypoint_nodes.size());
  for (const int n : waypoint_nodes) prof.waypoint_times_s_.push_back(node_time[n]);
  return prof;
}

namespace {

// A motion state as a 4-D point and a 4-D velocity (yaw scaled by rho).
Vec4 point4(double rho, const MotionState& s) {
  return {s.position_m.x(), s.position_m.y(), s.position_m.z(), rho * s.yaw_rad};
}
Vec4 velocity4(double rho, const MotionState& s) {
  return {s.velocity_mps.x(), s.velocity_mps.y(), s.velocity_mps.z(), rho * s.yaw_rate_radps};
}

// Appends `waypoints` to `nodes` as 4-D nodes (yaw unwrapped along the shortest turn from the
// previous node; a waypoint within kLengthEps of the previous node merges into it). Returns each
// waypoint's node index.
std::vector<int> appendWaypoints(double rho, const std::vector<Pose>& waypoints,
                                 std::vector<Vec4>& nodes) {
  std::vector<int> waypoint_nodes(waypoints.size());
  double yaw_prev = nodes.back()[3] / rho;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const double yaw = yaw_prev + wrapAngle(waypoints[i].yaw_rad - yaw_prev);
    const Vec3& p = waypoints[i].position_m;
    const Vec4 x(p.x(), p.y(), p.z(), rho * yaw);
    if ((x - nodes.back()).norm() > kLengthEps) nodes.push_back(x);
    waypoint_nodes[i] = static_cast<int>(nodes.size()) - 1;
    yaw_prev = yaw;
  }
  return waypoint_nodes;
}

// The first path nodes for a profile starting in `start`: its pose and, when moving, a lead-in of
// twice the braking distance along the current motion (so any corner can follow). Returns the
// entry speed along the path through `speed`.
std::vector<Vec4> startNodes(const RobotParams& robot, double rho, const MotionState& start,
                             double* speed) {
  std::vector<Vec4> nodes{point4(rho, start)};
  const Vec4 vel = velocity4(rho, start);
  *speed = vel.norm();
  if (*speed > kSpeedEps) {
    const Vec4 e = vel / *speed;
    const Limits lim = lineLimits(robot, rho, e);
    *speed = std::min(*speed, lim.speed);
    nodes.push_back(nodes.front() + (*speed * *speed / lim.accel) * e);
  } else {
    *speed = 0.0;
  }
  return nodes;
}

}  // namespace

std::optional<TrajectoryProfile> TrajectoryProfile::arcStart(const RobotParams& robot,
                                                             const MotionModelParams& model,
                                                             double rho, const MotionState& start,
                                                             const std::vector<Pose>& waypoints) {
  const Vec4 vel = velocity4(rho, start);
  const double v_raw = vel.norm();
  if (v_raw <= kSpeedEps) return std::nullopt;
  const Vec4 e = vel / v_raw;
  const Limits lim = lineLimits(robot, rho, e);
  const double v = std::min(v_raw, lim.speed);
  std::vector<Vec4> nodes{point4(rho, start)};
  std::vector<int> waypoint_nodes = appendWaypoints(rho, waypoints, nodes);
  if (nodes.size() < 2) return std::nullopt;
  const Vec4 x0 = nodes[0];
  const Vec4 first = nodes[1];
  // The lead node L = x0 + t e with t = radius * tan(theta / 2), theta the turn at L towards the
  // first waypoint (which moves with L: a few fixed-point steps); none for a turn over kMaxTurn.
  constexpr double kMaxTurn = 150.0 * std::numbers::pi / 180.0;
  const auto leadDistance = [&](double radius) -> std::optional<double> {
    double t = 0.0;
    for (int it = 0; it < 4; ++it) {
      const Vec4 to = first - (x0 + t * e);
      const double d = to.norm();
      if (d <= kLengthEps) return std::nullopt;
      const double theta = std::acos(std::clamp(e.dot(to) / d, -1.0, 1.0));
      if (theta > kMaxTurn) return std::nullopt;
      t = radius * std::tan(0.5 * theta);
    }
    return t;
  };
  for (int& i : waypoint_nodes) i += i > 0 ? 1 : 0;  // L goes in at index 1
  // Radii from speed^2 / accel up: the arc's own limits (yaw, its 4-D shape) may need more.
  for (const double factor : {1.05, 1.5, 2.5, 4.0}) {
    const std::optional<double> t = leadDistance(factor * v * v / lim.accel);
    // Straight ahead needs no arc (the lead-in copes), nor does a turn the arc cannot make.
    if (!t || *t <= kLengthEps) return std::nullopt;
    std::vector<Vec4> with_lead = nodes;
    with_lead.insert(with_lead.begin() + 1, x0 + *t * e);
    bool feasible = false;
    TrajectoryProfile prof = build(robot, model, with_lead, v, waypoint_nodes, true, &feasible);
    if (feasible) return prof;
  }
  return std::nullopt;
}

TrajectoryProfile TrajectoryProfile::fromWaypoints(const RobotParams& robot,
                                                   const MotionModelParams& model,
                                                   const MotionState& start,
                                                   const std::vector<Pose>& waypoints) {
  if (waypoints.empty()) return brake(robot, model, start);
  const double rho = robot.max_speed_mps / robot.max_yaw_rate_radps;
  if (std::optional<TrajectoryProfile> turned = arcStart(robot, model, rho, start, waypoints))
    return std::move(*turned);
  double speed = 0.0;
  std::vector<Vec4> nodes = startNodes(robot, rho, start, &speed);
  const std::vector<int> waypoint_nodes = appendWaypoints(rho, waypoints, nodes);
  // A path that turns back by more than a right angle: brake at once and stop at the braking
  // distance. With the full lead-in the profile first flies on at speed; a trajectory replaced
  // every frame (escapes from moving obstacles are) would then never slow down or turn, and fly
  // straight on into the person it was fleeing.
  bool stop_at_lead = false;
  if (speed > 0.0 && nodes.size() >= 3) {
    const Vec4 e = (nodes[1] - nodes[0]).normalized();
    const Vec4 after = nodes[2] - nodes[1];
    if (after.norm() > kLengthEps && e.dot(after) < 0.0) {
      const Limits lim = lineLimits(robot, rho, e);
      constexpr double kBrakingLeadIn = 0.51;  // of speed^2 / accel: the braking distance + 2 %
      nodes[1] = nodes[0] + (kBrakingLeadIn * speed * speed / lim.accel) * e;
      stop_at_lead = true;
    }
  }
  return build(robot, model, nodes, speed, waypoint_nodes, false, nullptr, stop_at_lead);
}

TrajectoryProfile TrajectoryProfile::yawScan(const RobotParams& robot,
                                             const MotionModelParams& model,
                                             const MotionState& start, double angle_rad) {
  const double rho = robot.max_speed_mps / robot.max_yaw_rate_radps;
  double speed = 0.0;
  std::vector<Vec4> nodes = startNodes(robot, rho, start, &speed);
  Vec4 target = nodes.back();
  target[3] = rho * (start.yaw_rad + angle_rad);
  if ((target - nodes.back()).norm() > kLengthEps) nodes.push_back(target);
  return build(robot, model, nodes, speed, {});
}

TrajectoryProfile TrajectoryProfile::brake(const RobotParams& robot, const MotionModelParams& model,
                                           const MotionState& start) {
  const double rho = robot.max_speed_mps / robot.max_yaw_rate_radps;
  std::vector<Vec4> nodes{point4(rho, start)};
  const Vec4 vel = velocity4(rho, start);
  double speed = vel.norm();
  if (speed > kSpeedEps) {
    const Vec4 e = vel / speed;
    const Limits lim = lineLimits(robot, rho, e);
    speed = std::min(speed, lim.speed);
    const double dist = speed * speed / (2.0 * lim.accel);
    if (dist > kLengthEps) nodes.push_back(nodes.front() + dist * e);
  }
  return build(robot, model, nodes, nodes.size() > 1 ? speed : 0.0, {});
}

MotionState TrajectoryProfile::evaluate(const Phase& ph, double tau) const {
  const Piece& piece = pieces_[static_cast<std::size_t>(ph.piece)];
  tau = std::clamp(tau, 0.0, ph.dt);
  const double s = std::clamp(ph.s0 + ph.v0 * tau + 0.5 * ph.accel * tau * tau, 0.0, piece.length);
  const double sdot = std::max(0.0, ph.v0 + ph.accel * tau);
  Vec4 x;
  Vec4 dx;
  if (piece.arc) {
    const double phi = s / piece.radius;
    const double c = std::cos(phi);
    const double sn = std::sin(phi);
    x = piece.start + piece.radius * (sn * piece.dir - c * piece.normal);
    dx = c * piece.dir + sn * piece.normal;
  } else {
    x = piece.start + s * piece.dir;
    dx = piece.dir;
  }
  MotionState st;
  st.position_m = x.head<3>();
  st.velocity_mps = sdot * dx.head<3>();
  st.yaw_rad = x[3] / rho_;
  st.yaw_rate_radps = sdot * dx[3] / rho_;
  return st;
}

MotionState TrajectoryProfile::endState() const {
  MotionState st;
  st.position_m = end_.head<3>();
  st.yaw_rad = end_[3] / rho_;
  return st;
}

MotionState TrajectoryProfile::sample(double t_s) const {
  if (phases_.empty() || t_s >= duration_s_) return endState();
  t_s = std::max(t_s, 0.0);
  auto it = std::upper_bound(phases_.begin(), phases_.end(), t_s,
                             [](double t, const Phase& ph) { return t < ph.t0; });
  const Phase& ph = *(it == phases_.begin() ? it : std::prev(it));
  return evaluate(ph, t_s - ph.t0);
}

double estimateTrajectoryTime_s(const Pose& start, const std::vector<Pose>& waypoints,
                                const RobotParams& robot, const MotionModelParams& model) {
  if (waypoints.empty()) return 0.0;
  MotionState st;
  st.position_m = start.position_m;
  st.yaw_rad = start.yaw_rad;
  return TrajectoryProfile::fromWaypoints(robot, model, st, waypoints).duration_s();
}

std::vector<double> estimateWaypointTimes_s(const Pose& start, const std::vector<Pose>& waypoints,
                                            const RobotParams& robot,
                                            const MotionModelParams& model) {
  if (waypoints.empty()) return {};
  MotionState st;
  st.position_m = start.position_m;
  st.yaw_rad = start.yaw_rad;
  return TrajectoryProfile::fromWaypoints(robot, model, st, waypoints).waypointTimes_s();
}

}  // namespace dep
