#pragma once
/// @file The vehicle's motion model as a pure computation: the time-optimal profile along a blended
/// waypoint path under RobotParams' limits. The simulator's Vehicle plays these profiles back and
/// the planners' time model calls the same code, so estimates and execution agree.
///
/// Model. The path lives in the 4-D space X = (x, y, z, rho * yaw) with rho = max_speed_mps /
/// max_yaw_rate_radps [m/rad], so translation and yaw are one motion and always progress together.
/// Consecutive waypoints are joined by straight 4-D segments (yaw unwrapped along the shortest
/// turn, at most pi per segment). Every intermediate waypoint's corner is replaced by a circular
/// arc tangent to both segments (G1 blend); its radius is the largest that keeps the arc within
/// corner_tolerance_m of the waypoint (4-D distance, so the position error is at most that and the
/// yaw error at most corner_tolerance_m / rho) and uses at most half of each adjacent segment. A
/// full reversal (or a zero tolerance) gives a zero radius: the vehicle stops there.
///
/// The path parameter s (4-D arc length) follows a time-optimal profile: on a segment with unit
/// direction d, |P d| ds/dt <= max_speed and |yaw'| ds/dt <= max_yaw_rate, and |d2s/dt2| is limited
/// so the translational and yaw accelerations stay within max_accel / max_yaw_accel
/// (bang-coast-bang). Arcs are flown at constant ds/dt, low enough that speed, yaw rate, the
/// centripetal acceleration and the yaw acceleration stay within the limits along the whole arc.
/// The profile ends at rest on the last waypoint. Speed and yaw rate are continuous; accelerations
/// are bounded (jerk is not modelled). A straight segment therefore takes about max(length /
/// max_speed, |dyaw| / max_yaw_rate) plus acceleration time.
///
/// A start state that is moving (re-planning in flight) turns onto the path at once where it can:
/// an arc tangent to the current 4-D direction, starting where the vehicle is, at the current
/// speed (radius about speed^2 / max_accel), then straight on to the first waypoint. Where that
/// does not fit (a turn of more than 150 degrees, a first waypoint too close, a limit the arc would
/// break), it first continues along its current direction for twice its braking distance (a
/// lead-in, at most 0.18 m at the default limits) and then blends onto the path. Velocity stays
/// continuous either way. (With the lead-in alone, a vehicle commanded again every frame would
/// never leave its current direction.)

#include <optional>
#include <string>
#include <vector>

#include "dep/core/robot_params.h"
#include "dep/core/types.h"

namespace dep {

/// Parameters of the motion model beyond the robot's limits.
struct MotionModelParams {
  /// Largest distance between the blended path and an intermediate waypoint [m] (4-D, see the file
  /// comment), default 0.05. 0 makes the vehicle stop at every waypoint.
  double corner_tolerance_m = 0.05;

  /// Throws ConfigError naming the field (prefixed by `prefix`).
  void validate(const std::string& prefix = "motion") const;
};

/// Kinematic state of the vehicle at one instant (world frame).
struct MotionState {
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
  double yaw_rad = 0.0;  ///< unwrapped (continuous) heading [rad]
  double yaw_rate_radps = 0.0;
};

/// A timed motion along a blended path, starting at t = 0 and ending at rest at duration_s().
/// Cheap to copy. Building is O(number of waypoints); sampling is O(log pieces).
class TrajectoryProfile {
 public:
  /// An empty profile (duration 0, nothing to do).
  TrajectoryProfile() = default;

  /// The motion from `start` through `waypoints` (positions and yaws; yaw unwrapped along the
  /// shortest turn from the previous waypoint) ending at rest on the last one. `robot` must be
  /// valid (RobotParams::validate). An empty list gives a braking profile (see brake()).
  [[nodiscard]] static TrajectoryProfile fromWaypoints(const RobotParams& robot,
                                                       const MotionModelParams& model,
                                                       const MotionState& start,
                                                       const std::vector<Pose>& waypoints);
  /// An in-place rotation by `angle_rad` (signed; may exceed 2*pi) relative to start.yaw_rad. A
  /// moving start first brakes along its lead-in (see the file comment), so the rotation happens
  /// where the vehicle comes to rest.
  [[nodiscard]] static TrajectoryProfile yawScan(const RobotParams& robot,
                                                 const MotionModelParams& model,
                                                 const MotionState& start, double angle_rad);
  /// The fastest stop: decelerates along the current 4-D direction of motion until at rest.
  [[nodiscard]] static TrajectoryProfile brake(const RobotParams& robot,
                                               const MotionModelParams& model,
                                               const MotionState& start);

  /// True when the profile has no motion (duration 0).
  [[nodiscard]] bool empty() const { return phases_.empty(); }
  /// Total time to come to rest at the end [s].
  [[nodiscard]] double duration_s() const { return duration_s_; }
  /// The state at time t_s (clamped to [0, duration_s()]; at rest on the end state after it).
  [[nodiscard]] MotionState sample(double t_s) const;
  /// The state at the end (at rest).
  [[nodiscard]] MotionState endState() const;
  /// Per waypoint given to fromWaypoints(): the time the path passes closest to it (the middle of
  /// its corner arc, the stop, or the end for the last one) [s]; empty for yawScan()/brake().
  [[nodiscard]] const std::vector<double>& waypointTimes_s() const { return waypoint_times_s_; }

 private:
  using Vec4 = Eigen::Vector4d;
  struct Piece {
    bool arc = false;
    Vec4 start = Vec4::Zero();   // line: first point; arc: centre
    Vec4 dir = Vec4::Zero();     // line: unit direction; arc: unit tangent at the arc start
    Vec4 normal = Vec4::Zero();  // arc: unit normal at the arc start (towards the centre)
    double radius = 0.0;         // arc radius (4-D) [m]
    double length = 0.0;         // 4-D arc length [m]
  };
  struct Phase {
    double t0 = 0.0;     // start time [s]
    double dt = 0.0;     // duration [s]
    int piece = 0;       // index into pieces_
    double s0 = 0.0;     // path parameter on the piece at t0 [m]
    double v0 = 0.0;     // ds/dt at t0 [m/s]
    double accel = 0.0;  // d2s/dt2 during the phase [m/s^2]
  };

  // With arc_start, the corner at nodes[1] is an arc beginning at nodes[0] (the vehicle turns at
  // once, at start_speed); *feasible is false if that cannot be flown within the limits.
  static TrajectoryProfile build(const RobotParams& robot, const MotionModelParams& model,
                                 const std::vector<Vec4>& nodes, double start_speed,
                                 const std::vector<int>& waypoint_nodes, bool arc_start = false,
                                 bool* feasible = nullptr, bool stop_at_first = false);
  // The turn-at-once start for a moving `start` (see the file comment); none if it does not fit.
  static std::optional<TrajectoryProfile> arcStart(const RobotParams& robot,
                                                   const MotionModelParams& model, double rho,
                                                   const MotionState& start,
                                                   const std::vector<Pose>& waypoints);
  MotionState evaluate(const Phase& ph, double tau) const;

  double rho_ = 1.0;  // metres of 4-D length per radian of yaw
  std::vector<Piece> pieces_;
  std::vector<Phase> phases_;
  Vec4 end_ = Vec4::Zero();
  double duration_s_ = 0.0;
  std::vector<double> waypoint_times_s_;
};

/// The time [s] a vehicle at rest at `start` needs to fly through `waypoints` and come to rest at
/// the last one under the motion model above (exactly TrajectoryProfile::fromWaypoints(...)
/// .duration_s()). 0 for an empty list.
[[nodiscard]] double estimateTrajectoryTime_s(const Pose& start, const std::vector<Pose>& waypoints,
                                              const RobotParams& robot,
                                              const MotionModelParams& model = {});

/// Per waypoint, the time [s] at which a vehicle starting at rest at `start` passes it (see
/// TrajectoryProfile::waypointTimes_s()); the last entry equals estimateTrajectoryTime_s().
[[nodiscard]] std::vector<double> estimateWaypointTimes_s(const Pose& start,
                                                          const std::vector<Pose>& waypoints,
                                                          const RobotParams& robot,
                                                          const MotionModelParams& model = {});

}  // namespace dep
