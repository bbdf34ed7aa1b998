#pragma once
/// @file Analytic test scenes (planes, boxes, spheres) and an exact depth renderer for them, so map
/// tests and benchmarks do not depend on the simulator. Header-only; used by tests/map and
/// bench/bench_map.cc.

#include <cmath>
#include <limits>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/core/rng.h"
#include "dep/core/types.h"
#include "dep/geometry/camera_model.h"
#include "dep/geometry/depth_image.h"

namespace dep::test {

/// An infinite plane {x : normal . x = offset} (both sides are surfaces).
struct Plane {
  Vec3 normal;
  double offset;
};

/// A set of analytic primitives that rays can hit.
struct AnalyticScene {
  std::vector<Plane> planes;
  std::vector<Aabb> boxes;  ///< solid boxes, hit from outside
  std::vector<Aabb> rooms;  ///< hollow boxes, hit from inside (their walls)
  struct Sphere {
    Vec3 center;
    double radius;
  };
  std::vector<Sphere> spheres;

  /// Smallest t > 0 with origin + t * dir on a surface, or +inf.
  [[nodiscard]] double cast(const Vec3& origin, const Vec3& dir) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Plane& p : planes) {
      const double den = p.normal.dot(dir);
      if (den == 0.0) continue;
      const double t = (p.offset - p.normal.dot(origin)) / den;
      if (t > 0.0 && t < best) best = t;
    }
    for (const Aabb& b : boxes) {
      double t0 = 0.0;
      double t1 = std::numeric_limits<double>::infinity();
      bool hit = true;
      for (int a = 0; a < 3 && hit; ++a) {
        if (dir[a] == 0.0) {
          hit = origin[a] >= b.min[a] && origin[a] <= b.max[a];
          continue;
        }
        double ta = (b.min[a] - origin[a]) / dir[a];
        double tb = (b.max[a] - origin[a]) / dir[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        hit = t0 <= t1;
      }
      if (hit && t0 > 0.0 && t0 < best) best = t0;
    }
    for (const Aabb& r : rooms) {
      double t_exit = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        if (dir[a] > 0.0) t_exit = std::min(t_exit, (r.max[a] - origin[a]) / dir[a]);
        if (dir[a] < 0.0) t_exit = std::min(t_exit, (r.min[a] - origin[a]) / dir[a]);
      }
      if (t_exit > 0.0 && t_exit < best) best = t_exit;
    }
    for (const Sphere& s : spheres) {
      const Vec3 oc = origin - s.center;
      const double a = dir.squaredNorm();
      const double b = oc.dot(dir);
      const double c = oc.squaredNorm() - s.radius * s.radius;
      const double disc = b * b - a * c;
      if (disc < 0.0) continue;
      const double t = (-b - std::sqrt(disc)) / a;
      if (t > 0.0 && t < best) best = t;
    }
    return best;
  }

  /// Renders a depth image (depth along the optical axis, +inf beyond range) from `pose`.
  [[nodiscard]] DepthImage render(const CameraModel& camera, const Pose& pose) const {
    DepthImage image(camera.width(), camera.height());
    image.body_pose = pose;
    const Isometry3 t = camera.cameraToWorld(pose);
    const Vec3 origin = t.translation();
    for (int v = 0; v < camera.height(); ++v) {
      for (int u = 0; u < camera.width(); ++u) {
        const Vec3 ray_cam = camera.pixelRay(u, v);
        // pixelRay has x = 1, so the ray parameter is the depth along the optical axis.
        const double depth = cast(origin, t.linear() * ray_cam);
        if (depth * ray_cam.norm() <= camera.range_m()) {
          image.at(u, v) = static_cast<float>(depth);
        }
      }
    }
    return image;
  }
};

/// A 6 x 5 x 2.84 m room whose walls are off voxel boundaries, with a box and a slanted wall.
inline AnalyticScene officeRoom() {
  AnalyticScene s;
  s.rooms.push_back(Aabb(Vec3(-2.93, -2.51, 0.03), Vec3(3.07, 2.49, 2.87)));
  s.boxes.push_back(Aabb(Vec3(1.13, -0.57, 0.03), Vec3(1.71, 0.33, 1.29)));
  // A slanted wall across the room's +x/+y corner.
  s.planes.push_back({Vec3(1.0, 0.8, 0.1).normalized(),
                      Vec3(1.0, 0.8, 0.1).normalized().dot(Vec3(2.0, 1.6, 1.0))});
  s.spheres.push_back({Vec3(-1.37, 1.21, 1.05), 0.43});
  return s;
}

/// A cluttered hall of `size` (min corner at `min`) with `boxes` random boxes and a few pillars.
inline AnalyticScene clutteredHall(const Vec3& min, const Vec3& size, int boxes,
                                   std::uint64_t seed) {
  AnalyticScene s;
  s.rooms.push_back(Aabb(min, min + size));
  Rng rng(seed);
  for (int i = 0; i < boxes; ++i) {
    const Vec3 c(rng.uniform(min.x(), min.x() + size.x()), rng.uniform(min.y(), min.y() + size.y()),
                 min.z());
    const Vec3 half(rng.uniform(0.1, 0.6), rng.uniform(0.1, 0.6), rng.uniform(0.2, size.z()));
    s.boxes.push_back(Aabb(Vec3(c.x() - half.x(), c.y() - half.y(), min.z()),
                           Vec3(c.x() + half.x(), c.y() + half.y(), min.z() + half.z())));
  }
  for (int i = 0; i < boxes / 4; ++i) {
    s.spheres.push_back(
        {Vec3(rng.uniform(min.x(), min.x() + size.x()), rng.uniform(min.y(), min.y() + size.y()),
              rng.uniform(min.z(), min.z() + size.z())),
         rng.uniform(0.1, 0.4)});
  }
  return s;
}

}  // namespace dep::test
