// Primitive builders and mesh utilities of triangle_mesh.h, against analytic answers.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "dep/core/rng.h"
#include "dep/sim/ray_scene.h"
#include "dep/sim/triangle_mesh.h"

namespace dep {
namespace {

constexpr double kPi = std::numbers::pi;

/// Closed and consistently wound: every directed edge appears once and its reverse once.
bool isClosedAndOriented(const TriangleMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto it = directed.find({edge.second, edge.first});
    if (it == directed.end() || it->second != 1) return false;
  }
  return true;
}

/// Signed volume by the divergence theorem (positive for outward winding).
double signedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (std::size_t i = 0; i < m.triangleCount(); ++i) {
    const auto p = m.triangle(i);
    v += p[0].dot(p[1].cross(p[2])) / 6.0;
  }
  return v;
}

void expectNear(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
}

TEST(Primitives, BoxCountsBoundsVolume) {
  const TriangleMesh m = makeBoxMesh(Vec3(1.0, 2.0, 3.0));
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangleCount(), 12u);
  expectNear(m.bounds().min, Vec3(-0.5, -1.0, -1.5), 1e-6);
  expectNear(m.bounds().max, Vec3(0.5, 1.0, 1.5), 1e-6);
  EXPECT_TRUE(isClosedAndOriented(m));
  EXPECT_NEAR(signedVolume(m), 6.0, 1e-5);
}

TEST(Primitives, CylinderCountsBoundsVolume) {
  for (const int n : {3, 8, 24}) {
    const double r = 0.7, l = 2.5;
    const TriangleMesh m = makeCylinderMesh(r, l, n);
    EXPECT_EQ(m.vertices.size(), static_cast<std::size_t>(2 + 2 * n));
    EXPECT_EQ(m.triangleCount(), static_cast<std::size_t>(4 * n));
    EXPECT_TRUE(isClosedAndOriented(m)) << n;
    // Inscribed regular n-gon prism.
    const double area = 0.5 * n * r * r * std::sin(2.0 * kPi / n);
    EXPECT_NEAR(signedVolume(m), area * l, 1e-5) << n;
    EXPECT_NEAR(m.bounds().max.x(), r, 1e-6);
    EXPECT_NEAR(m.bounds().min.z(), -0.5 * l, 1e-6);
    EXPECT_NEAR(m.bounds().max.z(), 0.5 * l, 1e-6);
  }
  EXPECT_EQ(makeCylinderMesh(1.0, 1.0, 1).triangleCount(), 12u);  // clamped to 3 segments
}

TEST(Primitives, SphereCountsBoundsVolume) {
  const double r = 1.3;
  for (const int n : {4, 16, 32}) {
    const int bands = std::max(2, n / 2);
    const TriangleMesh m = makeSphereMesh(r, n);
    EXPECT_EQ(m.vertices.size(), static_cast<std::size_t>(2 + n * (bands - 1)));
    EXPECT_EQ(m.triangleCount(), static_cast<std::size_t>(2 * n * (bands - 1)));
    EXPECT_TRUE(isClosedAndOriented(m)) << n;
    for (const Vec3f& v : m.vertices) EXPECT_NEAR(v.cast<double>().norm(), r, 1e-5);
    const double exact = 4.0 / 3.0 * kPi * r * r * r;
    const double v = signedVolume(m);
    EXPECT_LT(v, exact);  // inscribed
    if (n >= 16) {
      EXPECT_GT(v, 0.9 * exact) << n;
    }
    EXPECT_NEAR(m.bounds().max.z(), r, 1e-6);
    EXPECT_NEAR(m.bounds().min.z(), -r, 1e-6);
  }
  // 32 segments: an equator ring exists, so the x extent is the full radius.
  EXPECT_NEAR(makeSphereMesh(r, 32).bounds().max.x(), r, 1e-6);
}

TEST(Primitives, PlaneFacesItsNormal) {
  const TriangleMesh z = makePlaneMesh(Vec3::UnitZ(), 4.0, 2.0);
  ASSERT_EQ(z.triangleCount(), 2u);
  expectNear(z.bounds().min, Vec3(-2, -1, 0), 1e-6);
  expectNear(z.bounds().max, Vec3(2, 1, 0), 1e-6);
  for (const Vec3& n :
       {Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(1, 1, 1).normalized(), Vec3(0, 0, -1)}) {
    const TriangleMesh m = makePlaneMesh(2.0 * n, 3.0, 3.0);  // the normal need not be unit
    for (std::size_t i = 0; i < m.triangleCount(); ++i) {
      const auto p = m.triangle(i);
      const Vec3 face = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
      expectNear(face, n, 1e-6);
    }
    // Area is preserved by the rotation.
    double area = 0;
    for (std::size_t i = 0; i < m.triangleCount(); ++i) {
      const auto p = m.triangle(i);
      area += 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    }
    EXPECT_NEAR(area, 9.0, 1e-5);
  }
  // A zero normal falls back to +z.
  expectNear(makePlaneMesh(Vec3::Zero(), 1, 1).bounds().size(), Vec3(1, 1, 0), 1e-6);
}

TEST(TriangleMesh, AppendTransformsScalesAndKeepsWinding) {
  TriangleMesh world;
  const Isometry3 T = makeIsometry(Vec3(10, 0, 0), Vec3(0, 0, kPi / 2));
  world.append(makeBoxMesh(Vec3(1, 1, 1)), T, Vec3(2, 4, 6));
  // Scaled to 2x4x6 in the box frame, then turned 90 deg about z: 4x2x6 in the world.
  expectNear(world.bounds().min, Vec3(8, -1, -3), 1e-5);
  expectNear(world.bounds().max, Vec3(12, 1, 3), 1e-5);
  EXPECT_NEAR(signedVolume(world), 48.0, 1e-3);
  // A second append keeps the first and offsets the indices.
  world.append(makeBoxMesh(Vec3(1, 1, 1)), Isometry3::Identity());
  EXPECT_EQ(world.triangleCount(), 24u);
  EXPECT_EQ(world.vertices.size(), 16u);
  EXPECT_TRUE(isClosedAndOriented(world));
  EXPECT_NEAR(signedVolume(world), 49.0, 1e-3);
  expectNear(world.bounds(12, 12).max, Vec3(0.5, 0.5, 0.5), 1e-6);
  EXPECT_TRUE(world.bounds(24, 5).empty());
  // A mirroring scale flips the winding back to outward.
  TriangleMesh mirrored;
  mirrored.append(makeBoxMesh(Vec3(1, 1, 1)), Isometry3::Identity(), Vec3(-1, 1, 1));
  EXPECT_NEAR(signedVolume(mirrored), 1.0, 1e-6);
  EXPECT_TRUE(TriangleMesh().bounds().empty());
}

// ---- exact triangle-box test ----------------------------------------------------------------

/// Independent oracle: clip the triangle polygon against the box's six slabs; they intersect iff
/// something is left.
bool clipOracle(const Vec3& a, const Vec3& b, const Vec3& c, const Aabb& box) {
  std::vector<Vec3> poly = {a, b, c};
  for (int axis = 0; axis < 3; ++axis) {
    for (const int side : {-1, 1}) {
      const double limit = side < 0 ? box.min[axis] : box.max[axis];
      // Inside: side * (p[axis] - limit) <= 0.
      std::vector<Vec3> out;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec3& p = poly[i];
        const Vec3& q = poly[(i + 1) % poly.size()];
        const double dp = side * (p[axis] - limit), dq = side * (q[axis] - limit);
        if (dp <= 0) out.push_back(p);
        if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
      }
      poly = std::move(out);
      if (poly.empty()) return false;
    }
  }
  return true;
}

TEST(TriangleOverlapsBox, AgreesWithClippingOracleOnRandomCases) {
  Rng rng(20240611);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 lo(rng.uniform(-1, 0), rng.uniform(-1, 0), rng.uniform(-1, 0));
    const Aabb box(lo,
                   lo + Vec3(rng.uniform(0.1, 1.5), rng.uniform(0.1, 1.5), rng.uniform(0.1, 1.5)));
    auto point = [&] { return Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)); };
    const Vec3 a = point(), b = point(), c = point();
    const bool expected = clipOracle(a, b, c, box);
    hits += expected ? 1 : 0;
    ASSERT_EQ(triangleIntersectsBox(a, b, c, box), expected)
        << "case " << i << " a=" << a.transpose() << " b=" << b.transpose()
        << " c=" << c.transpose() << " box=" << box.min.transpose() << ".." << box.max.transpose();
  }
  // Both outcomes are well represented, so the comparison means something.
  EXPECT_GT(hits, 2000);
  EXPECT_LT(hits, 18000);
}

TEST(TriangleOverlapsBox, HandPickedCases) {
  const Aabb unit(Vec3(0, 0, 0), Vec3(1, 1, 1));
  // A big triangle slicing through the box with every vertex outside it.
  EXPECT_TRUE(triangleIntersectsBox(Vec3(-5, -5, 0.5), Vec3(10, -5, 0.5), Vec3(-5, 10, 0.5), unit));
  // The same plane just above the box.
  EXPECT_FALSE(
      triangleIntersectsBox(Vec3(-5, -5, 1.01), Vec3(10, -5, 1.01), Vec3(-5, 10, 1.01), unit));
  // Touching a face, an edge and a corner count (closed sets).
  EXPECT_TRUE(triangleIntersectsBox(Vec3(-1, -1, 1), Vec3(3, -1, 1), Vec3(-1, 3, 1), unit));
  EXPECT_TRUE(triangleIntersectsBox(Vec3(1, 1, 1), Vec3(2, 1, 1), Vec3(2, 2, 2), unit));
  // Diagonal plane that misses the corner only through the normal axis.
  EXPECT_FALSE(triangleIntersectsBox(Vec3(3.1, 0, 0), Vec3(0, 3.1, 0), Vec3(0, 0, 3.1), unit));
  EXPECT_TRUE(triangleIntersectsBox(Vec3(2.9, 0, 0), Vec3(0, 2.9, 0), Vec3(0, 0, 2.9), unit));
  // Triangle entirely inside.
  EXPECT_TRUE(
      triangleIntersectsBox(Vec3(0.2, 0.2, 0.2), Vec3(0.4, 0.2, 0.2), Vec3(0.2, 0.4, 0.3), unit));
  // Degenerate: a segment through the box, a segment beside it, a point inside and outside.
  EXPECT_TRUE(
      triangleIntersectsBox(Vec3(-1, 0.5, 0.5), Vec3(2, 0.5, 0.5), Vec3(2, 0.5, 0.5), unit));
  EXPECT_FALSE(triangleIntersectsBox(Vec3(-0.5, 2.7, 0.5), Vec3(2.7, -0.5, 0.5),
                                     Vec3(2.7, -0.5, 0.5),
                                     unit));  // x + y = 2.2 misses the corner
  EXPECT_TRUE(
      triangleIntersectsBox(Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5), unit));
  EXPECT_FALSE(
      triangleIntersectsBox(Vec3(1.5, 0.5, 0.5), Vec3(1.5, 0.5, 0.5), Vec3(1.5, 0.5, 0.5), unit));
  // An empty box intersects nothing.
  EXPECT_FALSE(triangleIntersectsBox(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Aabb()));
}

TEST(TriangleOverlapsBox, FirstTriangleInBox) {
  TriangleMesh m;
  m.append(makeBoxMesh(Vec3(1, 1, 1)), makeIsometry(Vec3(5, 0, 0), Vec3::Zero()));
  m.append(makeBoxMesh(Vec3(1, 1, 1)), Isometry3::Identity());
  // Inside the second (hollow) box: no triangle touches a small box at its centre.
  EXPECT_FALSE(firstTriangleInBox(m, Aabb::fromCenterSize(Vec3::Zero(), Vec3(0.5, 0.5, 0.5))));
  const auto hit =
      firstTriangleInBox(m, Aabb::fromCenterSize(Vec3(0.5, 0, 0), Vec3(0.2, 0.2, 0.2)));
  ASSERT_TRUE(hit);
  EXPECT_GE(*hit, 12u);  // a triangle of the second box
  const auto first = firstTriangleInBox(m, Aabb(Vec3(-1, -1, -1), Vec3(6, 1, 1)));
  ASSERT_TRUE(first);
  EXPECT_EQ(*first, 0u);
}

}  // namespace
}  // namespace dep
