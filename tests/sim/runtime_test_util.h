#pragma once
// Small scene builders for the runtime tests (kept local so these tests do not depend on the
// primitive builders of triangle_mesh.cc).

#include <array>
#include <cstdint>

#include "dep/core/aabb.h"
#include "dep/core/rng.h"
#include "dep/sim/triangle_mesh.h"

namespace dep::test {

/// Appends the 12 triangles of an axis-aligned box.
inline void addBox(TriangleMesh* m, const Aabb& b) {
  const auto base = static_cast<std::uint32_t>(m->vertices.size());
  for (int i = 0; i < 8; ++i) {
    m->vertices.emplace_back(static_cast<float>((i & 1) ? b.max.x() : b.min.x()),
                             static_cast<float>((i & 2) ? b.max.y() : b.min.y()),
                             static_cast<float>((i & 4) ? b.max.z() : b.min.z()));
  }
  static constexpr std::array<std::array<std::uint32_t, 3>, 12> kTris = {{{0, 2, 3},
                                                                          {0, 3, 1},
                                                                          {4, 5, 7},
                                                                          {4, 7, 6},
                                                                          {0, 1, 5},
                                                                          {0, 5, 4},
                                                                          {2, 6, 7},
                                                                          {2, 7, 3},
                                                                          {0, 4, 6},
                                                                          {0, 6, 2},
                                                                          {1, 3, 7},
                                                                          {1, 7, 5}}};
  for (const auto& t : kTris) m->triangles.push_back({base + t[0], base + t[1], base + t[2]});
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
