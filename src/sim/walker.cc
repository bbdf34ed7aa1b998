#include "dep/sim/walker.h"

#include <cmath>
#include <utility>

#include "dep/core/config_error.h"

namespace dep {
namespace {

constexpr double kMinSeparation_m = 1e-9;

std::string indexed(const std::string& prefix, const char* field, std::size_t i) {
  return prefix + "." + field + "[" + std::to_string(i) + "]";
}

}  // namespace

void WalkerSpec::validate(const std::string& prefix) const {
  if (waypoints_m.empty()) {
    throw ConfigError(prefix + ".waypoints",
                      "expected at least 1 waypoint (1 stands still, 2 or more walk), got 0");
  }
  for (std::size_t i = 0; i < waypoints_m.size(); ++i) {
    for (int a = 0; a < 3; ++a) requireFinite(waypoints_m[i][a], indexed(prefix, "waypoints", i));
  }
  const std::size_t n = waypoints_m.size();
  // A loop also walks from the last waypoint back to the first.
  const std::size_t pairs = n < 2 ? 0 : (mode == WalkerPathMode::kLoop ? n : n - 1);
  for (std::size_t i = 0; i < pairs; ++i) {
    const std::size_t j = (i + 1) % n;
    if ((waypoints_m[j] - waypoints_m[i]).norm() <= kMinSeparation_m) {
      throw ConfigError(
          indexed(prefix, "waypoints", j),
          "consecutive waypoints must be distinct (equals waypoints[" + std::to_string(i) + "])");
    }
  }
  requirePositive(speed_mps, prefix + ".speed_mps");
  requireNonNegative(turn_rate_radps, prefix + ".turn_rate_radps");
  for (int a = 0; a < 3; ++a) requirePositive(size_m[a], prefix + ".size");
  requireNonNegative(yield_radius_m, prefix + ".yield_radius_m");
  requireNonNegative(start_delay_s, prefix + ".start_delay_s");
}

Walker::Walker(WalkerSpec spec) : spec_(std::move(spec)) {
  spec_.validate("walker '" + spec_.name + "'");
  route_ = spec_.waypoints_m;
  if (spec_.mode == WalkerPathMode::kBackAndForth) {
    // wp0..wp(n-1) then wp(n-2)..wp1 back; the cycle closes on wp0.
    for (std::size_t i = route_.size() - 1; i-- > 1;) route_.push_back(spec_.waypoints_m[i]);
  }
  position_ = route_[0];
  if (route_.size() == 1) {  // a standing person
    target_ = 0;
    phase_ = Phase::kWaiting;
    return;
  }
  target_ = 1;
  const Vec3 d = route_[1] - route_[0];
  if (std::hypot(d.x(), d.y()) > 0.0) yaw_ = std::atan2(d.y(), d.x());
  turn_goal_rad_ = yaw_;
  phase_ = spec_.start_delay_s > 0.0 ? Phase::kWaiting : Phase::kWalking;
}

Aabb Walker::boxAt(const Vec3& p) const {
  const Vec3& s = spec_.size_m;
  return {Vec3(p.x() - 0.5 * s.x(), p.y() - 0.5 * s.y(), p.z()),
          Vec3(p.x() + 0.5 * s.x(), p.y() + 0.5 * s.y(), p.z() + s.z())};
}

Aabb Walker::box() const { return boxAt(position_); }

void Walker::beginTurn() {
  const Vec3 d = route_[target_] - position_;
  // A target straight above/below (or here) keeps the heading.
  if (std::hypot(d.x(), d.y()) > 0.0)
    turn_goal_rad_ = std::atan2(d.y(), d.x());
  else
    turn_goal_rad_ = yaw_;
  phase_ = Phase::kTurning;
}

void Walker::checkYield(const Vec3& drone) {
  if (spec_.behaviour != WalkerBehaviour::kYield || yielded_) return;
  const double dx = drone.x() - position_.x();
  const double dy = drone.y() - position_.y();
  const double dist = std::hypot(dx, dy);
  if (!(dist < spec_.yield_radius_m) || dist <= 0.0) return;
  // field_motion.py tests cos(yaw + pi/2) dx + sin(yaw + pi/2) dy > 0: the left half-plane.
  const double left = -std::sin(yaw_) * dx + std::cos(yaw_) * dy;
  if (!(left > 0.0)) return;
  target_ = (target_ + route_.size() - 1) % route_.size();
  yielded_ = true;
  ++yield_count_;
  beginTurn();
}

void Walker::step(double dt_s, const Vec3& drone_position_m) {
  velocity_.setZero();
  if (!(dt_s > 0.0)) return;
  double remaining = dt_s;
  if (route_.size() == 1) {
    time_s_ += dt_s;
    return;
  }
  if (phase_ == Phase::kWaiting) {
    const double wait = spec_.start_delay_s - time_s_;
    if (wait >= remaining) {
      time_s_ += remaining;
      return;
    }
    remaining -= std::max(wait, 0.0);
    phase_ = Phase::kWalking;
  }
  time_s_ += dt_s;
  checkYield(drone_position_m);
  // Bounded: each pass either finishes the step or completes a turn or a segment; a cap guards
  // against pathological rounding.
  for (int guard = 0; remaining > 0.0 && guard < 1000; ++guard) {
    if (phase_ == Phase::kTurning) {
      const double diff = wrapAngle(turn_goal_rad_ - yaw_);
      const double rate = spec_.turn_rate_radps;
      if (rate <= 0.0 || diff == 0.0) {
        yaw_ = turn_goal_rad_;
        phase_ = Phase::kWalking;
        continue;
      }
      const double need = std::abs(diff) / rate;
      if (need <= remaining) {
        yaw_ = turn_goal_rad_;
        remaining -= need;
        phase_ = Phase::kWalking;
      } else {
        yaw_ = wrapAngle(yaw_ + std::copysign(rate * remaining, diff));
        remaining = 0.0;
      }
      continue;
    }
    const Vec3 to_target = route_[target_] - position_;
    const double dist = to_target.norm();
    const double need = dist / spec_.speed_mps;
    if (need <= remaining) {
      position_ = route_[target_];
      remaining -= need;
      walked_since_arrival_m_ += dist;
      if (walked_since_arrival_m_ > 0.0) yielded_ = false;
      walked_since_arrival_m_ = 0.0;
      target_ = (target_ + 1) % route_.size();
      beginTurn();
    } else {
      const Vec3 dir = to_target / dist;
      const double d = spec_.speed_mps * remaining;
      position_ += d * dir;
      walked_since_arrival_m_ += d;
      velocity_ = spec_.speed_mps * dir;
      remaining = 0.0;
    }
  }
}

}  // namespace dep
