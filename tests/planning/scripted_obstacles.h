#pragma once
// Scripted moving obstacles shared by the planning and planner tests and bench_planners.

#include <algorithm>
#include <utility>
#include <vector>

#include "dep/planning/obstacle_predictor.h"

namespace dep::test {

// Obstacles that move exactly as scripted (constant velocity, fixed box). With growth_mps > 0 the
// predicted boxes grow in xy like the tracker's (uncertainty, capped at max_growth_m); with the
// default 0 answers are analytic.
class ScriptedObstacles final : public ObstaclePredictor {
 public:
  ScriptedObstacles() = default;
  explicit ScriptedObstacles(std::vector<TrackedObstacle> obstacles, double growth = 0.0)
      : list(std::move(obstacles)), growth_mps(growth) {}

  std::vector<TrackedObstacle> list;
  double growth_mps = 0.0;
  double max_growth_m = 1.0;

  [[nodiscard]] const std::vector<TrackedObstacle>& obstacles() const override { return list; }
  [[nodiscard]] Aabb predictBox(const TrackedObstacle& o, double time_s) const override {
    if (o.ghost) {
      const auto [a, b] = ghostSpanAt(o, time_s);
      return {a.cwiseMin(b) - o.half_extent_m, a.cwiseMax(b) + o.half_extent_m};
    }
    const double dt = std::max(0.0, time_s - o.stamp_s);
    const Vec3 c = o.position_m + o.velocity_mps * dt;
    const double g = std::min(growth_mps * dt, max_growth_m);
    const Vec3 half = o.half_extent_m + Vec3(g, g, 0.0);
    return {c - half, c + half};
  }
};

// A confirmed person-sized track (0.5 x 0.5 x 1.8 m box centred at `p`) moving at `v`.
inline TrackedObstacle walkerTrack(int id, const Vec3& p, const Vec3& v, double stamp_s = 0.0) {
  TrackedObstacle o;
  o.id = id;
  o.position_m = p;
  o.velocity_mps = v;
  o.half_extent_m = Vec3(0.25, 0.25, 0.9);
  o.stamp_s = stamp_s;
  o.confirmed = true;
  return o;
}

}  // namespace dep::test
