// RayScene: ray casts against analytic boxes and planes, depth rendering of walls, dynamic boxes,
// the exact triangle-box test and the closest-point queries, each against an independent oracle.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <thread>
#include <vector>

#include "dep/core/rng.h"
#include "dep/geometry/camera_model.h"
#include "dep/sim/ray_scene.h"
#include "runtime_test_util.h"

namespace dep {
namespace {

using test::addBox;
using test::addQuad;
using test::addTriangle;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Slab test: first surface hit of a ray with a box's boundary (the exit face from inside).
std::optional<double> rayBoxOracle(const Vec3& o, const Vec3& d, const Aabb& b) {
  double t0 = 0.0;
  double t1 = kInf;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (o[a] < b.min[a] || o[a] > b.max[a]) return std::nullopt;
      continue;
    }
    double ta = (b.min[a] - o[a]) / d[a];
    double tb = (b.max[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return std::nullopt;
  return b.contains(o) ? t1 : t0;
}

TEST(RayScene, RaycastMatchesAnalyticBoxes) {
  const Aabb box(Vec3(1.0, -0.5, 0.25), Vec3(2.5, 1.0, 1.75));
  TriangleMesh mesh;
  addBox(&mesh, box);
  RayScene scene(mesh);
  Rng rng(7);
  int hits = 0;
  int misses = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec3 o = test::randomPoint(rng, Aabb(Vec3(-2, -3, -2), Vec3(5, 4, 4)));
    // Aim at the box half the time so both outcomes are well represented.
    Vec3 d = (i % 2 == 0) ? Vec3(test::randomPoint(rng, box) - o).normalized()
                          : test::randomDirection(rng);
    const auto expected = rayBoxOracle(o, d, box);
    const auto got = scene.raycast(o, d, 100.0);
    ASSERT_EQ(expected.has_value(), got.has_value()) << "ray " << i;
    if (expected) {
      EXPECT_NEAR(*got, *expected, 1e-4) << "ray " << i;
      ++hits;
    } else {
      ++misses;
    }
    // t_max cuts the ray: a hit beyond t_max is not reported.
    if (expected && *expected > 0.05) {
      EXPECT_FALSE(scene.raycast(o, d, *expected - 1e-3).has_value());
    }
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 500);
}

TEST(RayScene, RaycastIsDoubleSidedAndScalesDirection) {
  TriangleMesh mesh;
  // A ground plane z = 0 (normal +z) and nothing else.
  addQuad(&mesh, Vec3(-50, -50, 0), Vec3(50, -50, 0), Vec3(50, 50, 0), Vec3(-50, 50, 0));
  RayScene scene(mesh);
  Rng rng(3);
  for (int i = 0; i < 500; ++i) {
    const double h = rng.uniform(0.1, 5.0);
    Vec3 d = test::randomDirection(rng);
    const bool above = i % 2 == 0;
    const Vec3 o(rng.uniform(-3, 3), rng.uniform(-3, 3), above ? h : -h);
    const bool towards = above ? d.z() < -0.2 : d.z() > 0.2;  // hits within the 100 m plane
    const auto got = scene.raycast(o, 3.0 * d, 1000.0);       // non-unit direction on purpose
    if (!towards) {
      if (std::abs(d.z()) > 0.2) {
        EXPECT_FALSE(got.has_value());
      }
      continue;
    }
    ASSERT_TRUE(got.has_value());
    EXPECT_NEAR(*got, h / std::abs(d.z()), 1e-4 * (1.0 + h / std::abs(d.z())));
  }
  EXPECT_FALSE(scene.raycast(Vec3(0, 0, 1), Vec3::Zero(), 10.0).has_value());
}

TEST(RayScene, EmptySceneHitsNothing) {
  RayScene scene{TriangleMesh{}};
  EXPECT_FALSE(scene.raycast(Vec3::Zero(), Vec3::UnitX(), 10.0).has_value());
  EXPECT_DOUBLE_EQ(scene.distanceToStatic(Vec3::Zero(), 3.0), 3.0);
  EXPECT_TRUE(scene.staticTrianglesNear(Aabb(Vec3::Constant(-1), Vec3::Constant(1))).empty());
  CameraModel cam{CameraParams{}};
  DepthImage img;
  scene.renderDepth(cam, Pose{}, &img);
  EXPECT_TRUE(std::all_of(img.depth_m.begin(), img.depth_m.end(),
                          [](float d) { return d == DepthImage::kNoReturn; }));
}

// A wall facing the camera along its optical axis at axial distance `dist`.
TriangleMesh wallAhead(const Pose& pose, double dist) {
  const Isometry3 T = pose.toIsometry();
  TriangleMesh mesh;
  const double s = 40.0;
  addQuad(&mesh, T * Vec3(dist, -s, -s), T * Vec3(dist, s, -s), T * Vec3(dist, s, s),
          T * Vec3(dist, -s, s));
  return mesh;
}

void expectWallDepth(const CameraParams& params, const Pose& pose, double dist) {
  const CameraModel cam(params);
  RayScene scene(wallAhead(pose, dist));
  DepthImage img;
  scene.renderDepth(cam, pose, &img);
  ASSERT_EQ(img.width, params.width_px);
  ASSERT_EQ(img.height, params.height_px);
  int hits = 0;
  int none = 0;
  for (int v = 0; v < img.height; ++v) {
    for (int u = 0; u < img.width; ++u) {
      const double euclid = dist * cam.pixelRay(u, v).norm();
      const float d = img.at(u, v);
      if (std::abs(euclid - params.range_m) < 1e-4) continue;  // on the range boundary
      if (euclid <= params.range_m) {
        ASSERT_NEAR(d, dist, 1e-5 * dist) << "pixel " << u << "," << v;
        ++hits;
      } else {
        ASSERT_EQ(d, DepthImage::kNoReturn) << "pixel " << u << "," << v;
        ++none;
      }
    }
  }
  EXPECT_GT(hits, 0);
  (void)none;
}

TEST(RayScene, RenderDepthOfWallIsAnalyticPerPixel) {
  CameraParams p;                   // 160x120, range 4
  expectWallDepth(p, Pose{}, 2.0);  // every pixel within range
  // At 3 m the image corners are beyond the 4 m Euclidean range: no return there.
  expectWallDepth(p, Pose{}, 3.0);
  Pose turned;
  turned.position_m = Vec3(1.0, 2.0, 0.5);
  turned.yaw_rad = 2.2;
  expectWallDepth(p, turned, 1.3);
  // Odd sizes exercise partial 4x4 tiles.
  CameraParams odd;
  odd.width_px = 37;
  odd.height_px = 23;
  expectWallDepth(odd, turned, 2.7);
  expectWallDepth(CameraParams::paper(), Pose{}, 3.2);
}

TEST(RayScene, RenderDepthHonoursMountOffset) {
  CameraParams p;
  p.mount_offset_m = Vec3(0.1, 0.0, 0.05);
  // The wall is 2 m ahead of the body, so 1.9 m ahead of the camera.
  const CameraModel cam(p);
  RayScene scene(wallAhead(Pose{}, 2.0));
  DepthImage img;
  scene.renderDepth(cam, Pose{}, &img);
  EXPECT_NEAR(img.at(80, 60), 1.9, 1e-5);
}

TEST(RayScene, DynamicBoxesAppearAndDisappearWithoutTouchingStatic) {
  TriangleMesh mesh = wallAhead(Pose{}, 3.5);
  RayScene scene(mesh);
  const CameraModel cam{CameraParams{}};
  DepthImage before;
  scene.renderDepth(cam, Pose{}, &before);

  // A walker-like box straddling the optical axis, front face at x = 1.5.
  const Aabb walker(Vec3(1.5, -0.25, -0.9), Vec3(2.0, 0.25, 0.9));
  scene.setDynamicBoxes({walker});
  ASSERT_EQ(scene.dynamicBoxes().size(), 1u);
  DepthImage with;
  scene.renderDepth(cam, Pose{}, &with);
  int covered = 0;
  for (int v = 0; v < with.height; ++v) {
    for (int u = 0; u < with.width; ++u) {
      const Vec3 r = cam.pixelRay(u, v);
      // The box's front face at x = 1.5 covers the pixel iff the ray meets it inside its extent.
      const Vec3 at_face = 1.5 * r;
      const bool inside = std::abs(at_face.y()) < 0.25 - 1e-3 && std::abs(at_face.z()) < 0.9 - 1e-3;
      const bool outside =
          std::abs(at_face.y()) > 0.25 + 1e-3 || std::abs(at_face.z()) > 0.9 + 1e-3;
      if (inside) {
        ASSERT_NEAR(with.at(u, v), 1.5, 1e-5);
        ++covered;
      } else if (outside) {  // the rays diverge, so they miss the side faces too
        ASSERT_EQ(with.at(u, v), before.at(u, v)) << u << "," << v;  // static unchanged
      }
    }
  }
  EXPECT_GT(covered, 100);
  // raycast sees the box; raycastStatic does not.
  EXPECT_NEAR(*scene.raycast(Vec3::Zero(), Vec3::UnitX(), 10.0), 1.5, 1e-5);
  EXPECT_NEAR(*scene.raycastStatic(Vec3::Zero(), Vec3::UnitX(), 10.0), 3.5, 1e-5);
  EXPECT_NEAR(scene.distanceToStatic(Vec3::Zero(), 10.0), 3.5, 1e-5);

  // Moving the box (same count: in-place refit) and removing it.
  scene.setDynamicBoxes({Aabb(Vec3(2.5, -0.25, -0.9), Vec3(3.0, 0.25, 0.9))});
  EXPECT_NEAR(*scene.raycast(Vec3::Zero(), Vec3::UnitX(), 10.0), 2.5, 1e-5);
  scene.setDynamicBoxes({});
  DepthImage after;
  scene.renderDepth(cam, Pose{}, &after);
  EXPECT_EQ(after.depth_m, before.depth_m);
  EXPECT_NEAR(*scene.raycast(Vec3::Zero(), Vec3::UnitX(), 10.0), 3.5, 1e-5);
}

TEST(RayScene, DynamicBoxesBehindOrBesideTheCameraDoNotLeak) {
  RayScene scene(wallAhead(Pose{}, 3.0));
  const CameraModel cam{CameraParams{}};
  DepthImage before;
  scene.renderDepth(cam, Pose{}, &before);
  // Behind the camera, and one straddling the camera plane (conservative full-image path).
  scene.setDynamicBoxes(
      {Aabb(Vec3(-2, -1, -1), Vec3(-1, 1, 1)), Aabb(Vec3(-0.5, 0.3, -0.2), Vec3(0.5, 0.7, 0.2))});
  DepthImage with;
  scene.renderDepth(cam, Pose{}, &with);
  int changed = 0;
  for (int v = 0; v < with.height; ++v) {
    for (int u = 0; u < with.width; ++u) {
      const Vec3 r = cam.pixelRay(u, v);
      const auto t =
          rayBoxOracle(Vec3::Zero(), r, Aabb(Vec3(-0.5, 0.3, -0.2), Vec3(0.5, 0.7, 0.2)));
      if (t && *t < before.at(u, v) - 1e-3) {
        EXPECT_NEAR(with.at(u, v), *t, 1e-4);
        ++changed;
      } else if (!t) {
        EXPECT_EQ(with.at(u, v), before.at(u, v));
      }
    }
  }
  EXPECT_GT(changed, 0);
}

// Exact oracle: clip the triangle polygon by the six closed half-spaces of the box.
bool clipOracle(const Vec3& a, const Vec3& b, const Vec3& c, const Aabb& box) {
  std::vector<Vec3> poly = {a, b, c};
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      std::vector<Vec3> next;
      auto inside = [&](const Vec3& p) {
        return side == 0 ? p[axis] >= box.min[axis] : p[axis] <= box.max[axis];
      };
      const double plane = side == 0 ? box.min[axis] : box.max[axis];
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec3& p = poly[i];
        const Vec3& q = poly[(i + 1) % poly.size()];
        const bool ip = inside(p);
        const bool iq = inside(q);
        if (ip) next.push_back(p);
        if (ip != iq) {
          const double t = (plane - p[axis]) / (q[axis] - p[axis]);
          Vec3 x = p + t * (q - p);
          x[axis] = plane;
          next.push_back(x);
        }
      }
      poly = next;
      if (poly.empty()) return false;
    }
  }
  return true;
}

// Sampling oracle: is some sampled point of the triangle inside the box?
bool samplingOracle(const Vec3& a, const Vec3& b, const Vec3& c, const Aabb& box, int n) {
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; i + j <= n; ++j) {
      const double u = static_cast<double>(i) / n;
      const double v = static_cast<double>(j) / n;
      if (box.contains(a + u * (b - a) + v * (c - a))) return true;
    }
  }
  return false;
}

TEST(TriangleIntersectsBox, AgreesWithSamplingAndClippingOracles) {
  Rng rng(42);
  int yes = 0;
  int no = 0;
  int sampled_yes = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 lo = test::randomPoint(rng, Aabb(Vec3::Constant(-1), Vec3::Constant(1)));
    const Vec3 size(rng.uniform(0.05, 1.0), rng.uniform(0.05, 1.0), rng.uniform(0.05, 1.0));
    const Aabb box(lo, lo + size);
    const Aabb region(Vec3::Constant(-1.5), Vec3::Constant(2.5));
    Vec3 a = test::randomPoint(rng, region);
    Vec3 b = test::randomPoint(rng, region);
    Vec3 c = test::randomPoint(rng, region);
    if (i % 5 == 0) {  // small triangles near the box make near-misses common
      const Vec3 m = test::randomPoint(rng, box.inflated(0.3));
      a = m + 0.2 * test::randomDirection(rng);
      b = m + 0.2 * test::randomDirection(rng);
      c = m + 0.2 * test::randomDirection(rng);
    }
    const bool sat = triangleIntersectsBox(a, b, c, box);
    const bool clip = clipOracle(a, b, c, box);
    if (sat != clip) {
      // Only a numerically tangent case may disagree: then a hair's breadth decides.
      EXPECT_TRUE(clipOracle(a, b, c, box.inflated(1e-9)));
      EXPECT_FALSE(clipOracle(a, b, c, box.inflated(-1e-9)));
    }
    if (samplingOracle(a, b, c, box, 40)) {
      EXPECT_TRUE(sat) << "case " << i;
      ++sampled_yes;
    }
    (sat ? yes : no)++;
  }
  EXPECT_GT(yes, 3000);
  EXPECT_GT(no, 3000);
  EXPECT_GT(sampled_yes, 2000);
}

TEST(TriangleIntersectsBox, ClosedSetsAndDegenerateTriangles) {
  const Aabb box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  // A triangle lying in the face plane x = 1 touches the closed box.
  EXPECT_TRUE(triangleIntersectsBox(Vec3(1, 0.2, 0.2), Vec3(1, 0.8, 0.2), Vec3(1, 0.5, 0.8), box));
  EXPECT_FALSE(triangleIntersectsBox(Vec3(1 + 1e-9, 0.2, 0.2), Vec3(1 + 1e-9, 0.8, 0.2),
                                     Vec3(1 + 1e-9, 0.5, 0.8), box));
  // Touching only at a box corner / along an edge.
  EXPECT_TRUE(triangleIntersectsBox(Vec3(1, 1, 1), Vec3(2, 1, 1), Vec3(1, 2, 1), box));
  // A vertical triangle in the plane x + y = 2 touches the box edge x = y = 1.
  EXPECT_TRUE(triangleIntersectsBox(Vec3(2, 0, -1), Vec3(0, 2, -1), Vec3(1, 1, 3), box));
  EXPECT_FALSE(
      triangleIntersectsBox(Vec3(2.01, 0, -1), Vec3(0, 2.01, -1), Vec3(1.005, 1.005, 3), box));
  // A big triangle whose vertices are all outside but whose interior cuts the box.
  EXPECT_TRUE(triangleIntersectsBox(Vec3(-5, -5, 0.5), Vec3(5, -5, 0.5), Vec3(0, 10, 0.5), box));
  // Segment-shaped and point-shaped triangles.
  EXPECT_TRUE(
      triangleIntersectsBox(Vec3(-1, 0.5, 0.5), Vec3(2, 0.5, 0.5), Vec3(0.5, 0.5, 0.5), box));
  EXPECT_FALSE(
      triangleIntersectsBox(Vec3(-1, 1.5, 0.5), Vec3(2, 1.5, 0.5), Vec3(0, 1.5, 0.5), box));
  EXPECT_FALSE(triangleIntersectsBox(Vec3(-1, -0.1, 1.2), Vec3(1.2, 2, 1.2), Vec3(0, 0, 1.2), box));
  EXPECT_TRUE(
      triangleIntersectsBox(Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5), box));
  EXPECT_FALSE(
      triangleIntersectsBox(Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5), Aabb()));
  // A degenerate box (a point) on the triangle.
  EXPECT_TRUE(triangleIntersectsBox(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0),
                                    Aabb(Vec3(0.5, 0.5, 0), Vec3(0.5, 0.5, 0))));
}

TEST(ClosestPoint, PointTriangleMatchesDenseSampling) {
  Rng rng(5);
  for (int i = 0; i < 300; ++i) {
    const Aabb region(Vec3::Constant(-1), Vec3::Constant(1));
    const Vec3 a = test::randomPoint(rng, region);
    const Vec3 b = test::randomPoint(rng, region);
    const Vec3 c = (i % 10 == 0) ? Vec3(0.5 * (a + b)) : test::randomPoint(rng, region);
    const Vec3 p = test::randomPoint(rng, region.inflated(1.0));
    const Vec3 q = closestPointOnTriangle(p, a, b, c);
    const double exact = (q - p).norm();
    double sampled = kInf;
    const int n = 200;
    for (int s = 0; s <= n; ++s) {
      for (int t = 0; s + t <= n; ++t) {
        const Vec3 x =
            a + (static_cast<double>(s) / n) * (b - a) + (static_cast<double>(t) / n) * (c - a);
        sampled = std::min(sampled, (x - p).norm());
      }
    }
    EXPECT_LE(exact, sampled + 1e-12);
    EXPECT_GE(exact, sampled - 4.0 / n);  // sample spacing bounds the sampling error
  }
}

TEST(ClosestPoint, BoxTriangleDistanceMatchesDenseSampling) {
  Rng rng(11);
  for (int i = 0; i < 300; ++i) {
    const Vec3 lo = test::randomPoint(rng, Aabb(Vec3::Constant(-0.5), Vec3::Constant(0.5)));
    const Aabb box(lo,
                   lo + Vec3(rng.uniform(0.1, 0.6), rng.uniform(0.1, 0.6), rng.uniform(0.1, 0.6)));
    const Aabb region(Vec3::Constant(-2), Vec3::Constant(2));
    const Vec3 a = test::randomPoint(rng, region);
    const Vec3 b = test::randomPoint(rng, region);
    const Vec3 c = test::randomPoint(rng, region);
    const double exact = boxTriangleDistance(a, b, c, box);
    double sampled = kInf;
    const int n = 150;
    for (int s = 0; s <= n; ++s) {
      for (int t = 0; s + t <= n; ++t) {
        const Vec3 x =
            a + (static_cast<double>(s) / n) * (b - a) + (static_cast<double>(t) / n) * (c - a);
        sampled = std::min(sampled, box.distance(x));
      }
    }
    EXPECT_LE(exact, sampled + 1e-12) << "case " << i;
    EXPECT_GE(exact, sampled - 8.0 / n) << "case " << i;
    if (triangleIntersectsBox(a, b, c, box)) {
      EXPECT_EQ(exact, 0.0);
    }
  }
}

TriangleMesh randomSoup(Rng& rng, int n, const Aabb& region, double size) {
  TriangleMesh mesh;
  for (int i = 0; i < n; ++i) {
    const Vec3 m = test::randomPoint(rng, region);
    addTriangle(&mesh, m + size * test::randomDirection(rng), m + size * test::randomDirection(rng),
                m + size * test::randomDirection(rng));
  }
  return mesh;
}

TEST(RayScene, DistanceQueriesMatchBruteForce) {
  Rng rng(99);
  const Aabb region(Vec3(-3, -3, 0), Vec3(3, 3, 2));
  const TriangleMesh mesh = randomSoup(rng, 400, region, 0.3);
  RayScene scene(mesh);
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = test::randomPoint(rng, region.inflated(1.0));
    double brute = kInf;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
      const auto tri = mesh.triangle(t);
      brute = std::min(brute, (closestPointOnTriangle(p, tri[0], tri[1], tri[2]) - p).norm());
    }
    const double max_d = (i % 3 == 0) ? 0.2 : 10.0;
    EXPECT_NEAR(scene.distanceToStatic(p, max_d), std::min(brute, max_d), 1e-6) << "query " << i;

    const Aabb box = Aabb::fromCenterSize(p, Vec3(0.4, 0.4, 0.3));
    double brute_box = kInf;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
      const auto tri = mesh.triangle(t);
      brute_box = std::min(brute_box, boxTriangleDistance(tri[0], tri[1], tri[2], box));
    }
    EXPECT_NEAR(scene.distanceToStatic(box, max_d), std::min(brute_box, max_d), 1e-6)
        << "query " << i;
  }
}

TEST(RayScene, StaticTrianglesNearMatchesBruteForce) {
  Rng rng(123);
  const Aabb region(Vec3(-3, -3, 0), Vec3(3, 3, 2));
  const TriangleMesh mesh = randomSoup(rng, 500, region, 0.4);
  RayScene scene(mesh);
  for (int i = 0; i < 200; ++i) {
    const Vec3 c = test::randomPoint(rng, region);
    const Aabb box = Aabb::fromCenterSize(
        c, Vec3(rng.uniform(0.01, 1.5), rng.uniform(0.01, 1.5), rng.uniform(0.01, 1.5)));
    std::vector<std::uint32_t> brute;
    bool any_exact = false;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
      const auto tri = mesh.triangle(t);
      Aabb tb;
      for (const Vec3& v : tri) tb.extend(v);
      if (tb.intersects(box)) brute.push_back(static_cast<std::uint32_t>(t));
      any_exact = any_exact || triangleIntersectsBox(tri[0], tri[1], tri[2], box);
    }
    EXPECT_EQ(scene.staticTrianglesNear(box), brute) << "query " << i;
    EXPECT_EQ(scene.staticIntersects(box), any_exact) << "query " << i;
  }
}

TEST(RayScene, ConstQueriesAreThreadSafe) {
  Rng rng(8);
  const Aabb region(Vec3(-3, -3, 0), Vec3(3, 3, 2));
  RayScene scene(randomSoup(rng, 2000, region, 0.3));
  scene.setDynamicBoxes({Aabb(Vec3(0, 0, 0), Vec3(0.5, 0.5, 1.8))});
  const CameraModel cam{CameraParams{}};
  std::vector<Pose> poses(8);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    poses[i].position_m = Vec3(-4.0, -1.0 + 0.25 * static_cast<double>(i), 1.0);
    poses[i].yaw_rad = 0.1 * static_cast<double>(i);
  }
  auto work = [&](std::vector<std::vector<float>>* frames, std::vector<double>* dists) {
    for (int rep = 0; rep < 5; ++rep) {
      for (const Pose& p : poses) {
        DepthImage img;
        scene.renderDepth(cam, p, &img);
        frames->push_back(img.depth_m);
        dists->push_back(scene.distanceToStatic(p.position_m, 5.0));
        dists->push_back(
            scene.distanceToStatic(Aabb::fromCenterSize(p.position_m, Vec3::Ones()), 5.0));
        dists->push_back(scene.raycast(p.position_m, Vec3::UnitX(), 10.0).value_or(-1.0));
      }
    }
  };
  std::vector<std::vector<float>> serial_f, f1, f2;
  std::vector<double> serial_d, d1, d2;
  work(&serial_f, &serial_d);
  std::thread t1(work, &f1, &d1);
  std::thread t2(work, &f2, &d2);
  t1.join();
  t2.join();
  EXPECT_EQ(f1, serial_f);
  EXPECT_EQ(f2, serial_f);
  EXPECT_EQ(d1, serial_d);
  EXPECT_EQ(d2, serial_d);
}

}  // namespace
}  // namespace dep
