#pragma once
// Small scene builders for the runtime tests.

#include <cstdint>

#include "dep/core/aabb.h"
#include "dep/core/rng.h"
#include "dep/sim/triangle_mesh.h"

namespace dep::test {

/// Appends the 12 triangles of an axis-aligned box.
inline void addBox(TriangleMesh* m, const Aabb& b) {
  Isometry3 at = Isometry3::Identity();
  at.translate(b.center());
  m->append(makeBoxMesh(b.size()), at);
}

/// Appends one triangle.
inline void addTriangle(TriangleMesh* m, const Vec3& a, const Vec3& b, const Vec3& c) {
  const auto base = static_cast<std::uint32_t>(m->vertices.size());
  m->vertices.push_back(a.cast<float>());
  m->vertices.push_back(b.cast<float>());
  m->vertices.push_back(c.cast<float>());
  m->triangles.push_back({base, base + 1, base + 2});
}

/// Appends a quad (two triangles) with corners a, b, c, d in order.
inline void addQuad(TriangleMesh* m, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  addTriangle(m, a, b, c);
  addTriangle(m, a, c, d);
}

/// A uniformly random point in a box.
inline Vec3 randomPoint(Rng& rng, const Aabb& b) {
  return {rng.uniform(b.min.x(), b.max.x()), rng.uniform(b.min.y(), b.max.y()),
          rng.uniform(b.min.z(), b.max.z())};
}

/// A uniformly random unit vector.
inline Vec3 randomDirection(Rng& rng) {
  for (;;) {
    const Vec3 v(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double n = v.norm();
    if (n > 0.1 && n <= 1.0) return v / n;
  }
}

/// Triangle corners rounded to float, as the scene stores them.
inline Vec3 toFloatPrecision(const Vec3& v) { return v.cast<float>().cast<double>(); }

}  // namespace dep::test
