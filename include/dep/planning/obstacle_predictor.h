#pragma once
/// @file Moving obstacles as the planners know them: tracks estimated from depth frames and the
/// map (never from the simulator's truth), their predicted motion, and the check of a trajectory
/// against that prediction.

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/core/types.h"

namespace dep {

/// Where a person lost from view may be: somewhere on a straight lane through TrackedObstacle::
/// position_m, in an interval along it that grows at both ends at spread_mps and is cut back
/// wherever the camera has since seen the lane clear (docs/dynamic-obstacles.md, "Ghosts").
struct GhostLane {
  Vec3 direction = Vec3::UnitX();  ///< unit, horizontal
  double lo_m = 0.0;               ///< the possible interval at stamp_s, along direction from
  double hi_m = 0.0;               ///< position_m [m] (lo_m <= hi_m)
  double min_m = 0.0;              ///< the lane's ends (walls, the map's bounds, how far people
  double max_m = 0.0;              ///< were seen to walk, extended) [m]
  double spread_mps = 0.0;         ///< growth of the interval at each end [m/s]
};

/// One tracked moving obstacle (e.g. a walking person), as estimated from the sensor.
struct TrackedObstacle {
  int id = 0;                         ///< stable over the track's life, unique within a run
  Vec3 position_m = Vec3::Zero();     ///< centre of the estimated box at stamp_s, world frame
  Vec3 velocity_mps = Vec3::Zero();   ///< estimated velocity, world frame
  Vec3 half_extent_m = Vec3::Zero();  ///< half extents of the estimated box [m]
  double stamp_s = 0.0;               ///< time of the last observation [s]
  double first_seen_s = 0.0;          ///< time of the first observation [s]
  int observations = 0;               ///< frames in which it was observed
  bool confirmed = false;             ///< seen often enough to be trusted as moving
  /// Set for a ghost: a confirmed track lost from view, which may be anywhere on its lane's
  /// interval (its box, half_extent_m, centred on each point of it); velocity_mps is zero.
  std::optional<GhostLane> ghost;
};

/// The ghost's interval at `time_s` (>= o.stamp_s), as its two ends in the world frame: lo_m and
/// hi_m moved out by spread_mps * dt within [min_m, max_m]. For a non-ghost, position_m twice.
[[nodiscard]] std::pair<Vec3, Vec3> ghostSpanAt(const TrackedObstacle& o, double time_s);

/// What planners and the session may ask about moving obstacles. Implemented by
/// DynamicObstacleTracker; tests may provide scripted implementations.
class ObstaclePredictor {
 public:
  virtual ~ObstaclePredictor() = default;
  /// The current tracks that must be avoided (confirmed ones), in id order.
  [[nodiscard]] virtual const std::vector<TrackedObstacle>& obstacles() const = 0;
  /// The region obstacle `o` may occupy at time `time_s` (>= o.stamp_s; earlier times give the
  /// box at stamp_s): its box moved by the velocity and grown by the prediction uncertainty. For
  /// a ghost, a box around its whole interval at that time.
  [[nodiscard]] virtual Aabb predictBox(const TrackedObstacle& o, double time_s) const = 0;
};

/// The point of segment [a, b] nearest to point p in the horizontal plane (z ignored in the
/// choice; the point's z is the segment's there).
[[nodiscard]] Vec3 xyNearestOnSegment(const Vec3& p, const Vec3& a, const Vec3& b);

/// Distance in the horizontal plane from point p to the segment [a, b] (z ignored) [m].
[[nodiscard]] double xySegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b);

/// How far a ghost's box swept along its interval at `time_s` is from `box`: x = the distance in
/// the horizontal plane, y = the vertical gap (0 where they overlap that way) [m].
[[nodiscard]] Eigen::Vector2d ghostSeparation(const TrackedObstacle& ghost, const Aabb& box,
                                              double time_s);

/// True if obstacle `o` may overlap box `robot` at `time_s`: predictBox(o, time_s) intersects it,
/// or for a ghost, its box swept along the interval at that time (exact for any lane direction;
/// predictBox is the bounding box of that sweep).
[[nodiscard]] bool mayOverlap(const ObstaclePredictor& predictor, const TrackedObstacle& o,
                              const Aabb& robot, double time_s);

/// Parameters of the trajectory threat check.
struct ThreatParams {
  double horizon_s = 4.0;  ///< how far ahead the trajectory is checked [s], default 4
  double step_s = 0.1;     ///< sampling period along the trajectory [s], default 0.1
  /// Extra clearance between the robot box and a predicted obstacle box, sideways [m],
  /// default 0.3 (a walker's heading and speed are uncertain).
  double margin_m = 0.3;
  /// ... and above or below it [m], default 0.1: people do not jump, and the tracker already
  /// pads a seen head by its top margin, so a robot may fly over heads where the space allows.
  double vertical_margin_m = 0.1;
  /// The margins as half-extent growth (margin_m, margin_m, vertical_margin_m).
  [[nodiscard]] Vec3 marginVector() const { return {margin_m, margin_m, vertical_margin_m}; }
  /// Throws ConfigError naming the field (prefixed by `prefix`).
  void validate(const std::string& prefix = "threat") const;
};

/// The first predicted conflict between a trajectory and the tracked obstacles.
struct Threat {
  bool threatened = false;
  double time_s = 0.0;                   ///< when the conflict is predicted [s]
  int obstacle_id = -1;                  ///< TrackedObstacle::id of the obstacle
  Vec3 robot_position_m = Vec3::Zero();  ///< where the robot would be then
};

/// Checks the robot's future positions `robot_at(t)` for t in [now_s, now_s + horizon_s] (every
/// step_s, both ends included) against every obstacle's predicted region (mayOverlap): a
/// conflict is a robot box (half extents `robot_half_extent_m` + marginVector()) that overlaps it.
/// Returns the earliest conflict. O(samples x obstacles).
[[nodiscard]] Threat findThreat(const ObstaclePredictor& predictor,
                                const std::function<Vec3(double time_s)>& robot_at, double now_s,
                                const Vec3& robot_half_extent_m, const ThreatParams& params);

/// True if the robot box (half extents `robot_half_extent_m` + marginVector()) moving along the
/// segment [a, b] from time t_a to t_b (straight line, constant speed) overlaps any predicted
/// obstacle box at the matching time; sampled every params.step_s and at both ends. For
/// graph-search edge filters. Times beyond now_s + horizon_s are not checked (the prediction is not
/// trusted there).
[[nodiscard]] bool segmentThreatened(const ObstaclePredictor& predictor, const Vec3& a,
                                     const Vec3& b, double t_a, double t_b, double now_s,
                                     const Vec3& robot_half_extent_m, const ThreatParams& params);

}  // namespace dep
