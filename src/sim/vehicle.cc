#include "dep/sim/vehicle.h"

#include <utility>

namespace dep {

Vehicle::Vehicle(const RobotParams& params, const Pose& start, const MotionModelParams& model)
    : params_(params), model_(model), pose_(start), yaw_unwrapped_rad_(start.yaw_rad) {
  params_.validate();
  model_.validate();
}

MotionState Vehicle::state() const {
  MotionState st;
  st.position_m = pose_.position_m;
  st.velocity_mps = velocity_;
  st.yaw_rad = yaw_unwrapped_rad_;
  st.yaw_rate_radps = yaw_rate_;
  return st;
}

void Vehicle::startProfile(TrajectoryProfile profile) {
  profile_ = std::move(profile);
  profile_time_s_ = 0.0;
}

void Vehicle::setTrajectory(std::vector<Pose> waypoints) {
  if (waypoints.empty()) {
    stop();
    return;
  }
  startProfile(TrajectoryProfile::fromWaypoints(params_, model_, state(), waypoints));
  waypoints_ = std::move(waypoints);
  next_ = 0;
  // Waypoints the vehicle is already on count as passed.
  const auto& times = profile_.waypointTimes_s();
  while (next_ < times.size() && times[next_] <= 0.0 && !profile_.empty()) ++next_;
  if (profile_.empty()) next_ = waypoints_.size();
}

void Vehicle::commandYawScan(double angle_rad) {
  startProfile(TrajectoryProfile::yawScan(params_, model_, state(), angle_rad));
  waypoints_.clear();
  next_ = 0;
}

void Vehicle::stop() {
  startProfile(TrajectoryProfile::brake(params_, model_, state()));
  waypoints_.clear();
  next_ = 0;
}

void Vehicle::applyState(const MotionState& st) {
  travelled_m_ += (st.position_m - pose_.position_m).norm();
  pose_.position_m = st.position_m;
  yaw_unwrapped_rad_ = st.yaw_rad;
  pose_.yaw_rad = wrapAngle(st.yaw_rad);
  velocity_ = st.velocity_mps;
  yaw_rate_ = st.yaw_rate_radps;
}

void Vehicle::step(double dt_s) {
  if (profile_.empty()) {
    velocity_.setZero();
    yaw_rate_ = 0.0;
    return;
  }
  profile_time_s_ += dt_s;
  if (profile_time_s_ >= profile_.duration_s()) {
    applyState(profile_.endState());
    profile_ = TrajectoryProfile();
    profile_time_s_ = 0.0;
    next_ = waypoints_.size();
    return;
  }
  applyState(profile_.sample(profile_time_s_));
  const auto& times = profile_.waypointTimes_s();
  while (next_ < times.size() && times[next_] <= profile_time_s_) ++next_;
}

bool Vehicle::idle() const { return profile_.empty(); }

}  // namespace dep
