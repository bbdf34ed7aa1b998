#include "dep/sim/triangle_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>

namespace dep {
namespace {

std::uint32_t index(std::size_t i) { return static_cast<std::uint32_t>(i); }

Vec3f toFloat(const Vec3& v) { return v.cast<float>(); }

}  // namespace

Aabb TriangleMesh::bounds() const { return bounds(0, triangles.size()); }

Aabb TriangleMesh::bounds(std::size_t first, std::size_t count) const {
  Aabb box;
  const std::size_t end = std::min(triangles.size(), first + count);
  for (std::size_t t = first; t < end; ++t) {
    for (const std::uint32_t v : triangles[t]) box.extend(vertices[v].cast<double>());
  }
  return box;
}

void TriangleMesh::append(const TriangleMesh& other, const Isometry3& T_world_other,
                          const Vec3& scale) {
  const std::size_t base = vertices.size();
  vertices.reserve(base + other.vertices.size());
  for (const Vec3f& v : other.vertices) {
    vertices.push_back(toFloat(T_world_other * v.cast<double>().cwiseProduct(scale)));
  }
  // A mirroring scale reverses the orientation of every triangle; swap two corners to undo it.
  const bool mirrored = scale.x() * scale.y() * scale.z() < 0.0;
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) {
    if (mirrored) {
      triangles.push_back({index(base + t[0]), index(base + t[2]), index(base + t[1])});
    } else {
      triangles.push_back({index(base + t[0]), index(base + t[1]), index(base + t[2])});
    }
  }
}

std::array<Vec3, 3> TriangleMesh::triangle(std::size_t i) const {
  const auto& t = triangles[i];
  return {vertices[t[0]].cast<double>(), vertices[t[1]].cast<double>(),
          vertices[t[2]].cast<double>()};
}

TriangleMesh makeBoxMesh(const Vec3& size_m) {
  const Vec3 h = 0.5 * size_m;
  TriangleMesh m;
  // Vertex i has coordinate signs (bit0 -> x, bit1 -> y, bit2 -> z): 1 means +h.
  for (int i = 0; i < 8; ++i) {
    m.vertices.push_back(toFloat(
        Vec3((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z())));
  }
  // Two triangles per face, counter-clockwise seen from outside.
  m.triangles = {{0, 2, 3}, {0, 3, 1},   // -z
                 {4, 5, 7}, {4, 7, 6},   // +z
                 {0, 1, 5}, {0, 5, 4},   // -y
                 {2, 6, 7}, {2, 7, 3},   // +y
                 {0, 4, 6}, {0, 6, 2},   // -x
                 {1, 3, 7}, {1, 7, 5}};  // +x
  return m;
}

TriangleMesh makeCylinderMesh(double radius_m, double length_m, int segments) {
  const int n = std::max(segments, 3);
  const double hz = 0.5 * length_m;
  TriangleMesh m;
  m.vertices.push_back(toFloat(Vec3(0, 0, -hz)));  // 0: bottom centre
  m.vertices.push_back(toFloat(Vec3(0, 0, hz)));   // 1: top centre
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    const double x = radius_m * std::cos(a);
    const double y = radius_m * std::sin(a);
    m.vertices.push_back(toFloat(Vec3(x, y, -hz)));  // 2 + 2i: bottom ring
    m.vertices.push_back(toFloat(Vec3(x, y, hz)));   // 3 + 2i: top ring
  }
  for (int i = 0; i < n; ++i) {
    const std::uint32_t b0 = index(2 + 2 * i), t0 = b0 + 1;
    const std::uint32_t b1 = index(2 + 2 * ((i + 1) % n)), t1 = b1 + 1;
    m.triangles.push_back({0, b1, b0});  // bottom cap, seen from -z
    m.triangles.push_back({1, t0, t1});  // top cap, seen from +z
    m.triangles.push_back({b0, b1, t1});
    m.triangles.push_back({b0, t1, t0});
  }
  return m;
}

TriangleMesh makeSphereMesh(double radius_m, int segments) {
  const int n = std::max(segments, 3);
  const int bands = std::max(2, n / 2);
  TriangleMesh m;
  m.vertices.push_back(toFloat(Vec3(0, 0, radius_m)));   // 0: north pole
  m.vertices.push_back(toFloat(Vec3(0, 0, -radius_m)));  // 1: south pole
  // Ring r (1..bands-1) at polar angle pi*r/bands; vertex (r, i) at 2 + (r-1)*n + i.
  for (int r = 1; r < bands; ++r) {
    const double theta = std::numbers::pi * r / bands;
    for (int i = 0; i < n; ++i) {
      const double phi = 2.0 * std::numbers::pi * i / n;
      m.vertices.push_back(
          toFloat(radius_m * Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                  std::cos(theta))));
    }
  }
  auto ring = [n](int r, int i) { return index(2 + (r - 1) * n + (i % n)); };
  for (int i = 0; i < n; ++i) {
    m.triangles.push_back({0, ring(1, i), ring(1, i + 1)});
    m.triangles.push_back({1, ring(bands - 1, i + 1), ring(bands - 1, i)});
  }
  for (int r = 1; r + 1 < bands; ++r) {
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = ring(r, i), b = ring(r, i + 1);
      const std::uint32_t c = ring(r + 1, i), d = ring(r + 1, i + 1);
      m.triangles.push_back({a, c, d});
      m.triangles.push_back({a, d, b});
    }
  }
  return m;
}

TriangleMesh makePlaneMesh(const Vec3& normal, double size_x_m, double size_y_m) {
  const double hx = 0.5 * size_x_m, hy = 0.5 * size_y_m;
  const Vec3 n = normal.norm() > 0.0 ? Vec3(normal.normalized()) : Vec3::UnitZ();
  const Mat3 R = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), n).toRotationMatrix();
  TriangleMesh m;
  for (const Vec3& c : {Vec3(-hx, -hy, 0), Vec3(hx, -hy, 0), Vec3(hx, hy, 0), Vec3(-hx, hy, 0)}) {
    m.vertices.push_back(toFloat(R * c));
  }
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

std::optional<std::size_t> firstTriangleInBox(const TriangleMesh& mesh, const Aabb& box) {
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto p = mesh.triangle(t);
    if (triangleIntersectsBox(p[0], p[1], p[2], box)) return t;
  }
  return std::nullopt;
}

namespace {

// Distance along `dir` to triangle (a, b, c) and whether the ray meets its back (the side its
// outward normal points away from), or nothing (Moller-Trumbore).
std::optional<std::pair<double, bool>> rayTriangle(const Vec3& o, const Vec3& dir, const Vec3& a,
                                                   const Vec3& b, const Vec3& c) {
  const Vec3 e1 = b - a;
  const Vec3 e2 = c - a;
  const Vec3 pv = dir.cross(e2);
  const double det = e1.dot(pv);
  if (std::abs(det) < 1e-15) return std::nullopt;
  const double inv = 1.0 / det;
  const Vec3 tv = o - a;
  const double u = tv.dot(pv) * inv;
  if (u < 0.0 || u > 1.0) return std::nullopt;
  const Vec3 qv = tv.cross(e1);
  const double v = dir.dot(qv) * inv;
  if (v < 0.0 || u + v > 1.0) return std::nullopt;
  const double t = e2.dot(qv) * inv;
  if (t <= 1e-9) return std::nullopt;
  return std::make_pair(t, e1.cross(e2).dot(dir) > 0.0);
}

}  // namespace

bool pointInsideSolid(const TriangleMesh& mesh, const Vec3& p) {
  // Axis and diagonal directions, slightly tilted so no ray runs exactly along a primitive's face.
  static constexpr double kDirs[14][3] = {
      {1, 0.013, 0.007},  {-1, 0.011, -0.005}, {0.009, 1, 0.012}, {-0.006, -1, 0.01},
      {0.008, -0.012, 1}, {0.01, 0.007, -1},   {1, 1, 1},         {-1, 1, 1},
      {1, -1, 1},         {1, 1, -1},          {-1, -1, 1},       {-1, 1, -1},
      {1, -1, -1},        {-1, -1, -1}};
  int hits = 0;
  int back = 0;
  for (const auto& d : kDirs) {
    const Vec3 dir = Vec3(d[0], d[1], d[2]).normalized();
    double best = std::numeric_limits<double>::infinity();
    bool best_back = false;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto tri = mesh.triangle(t);
      if (const auto h = rayTriangle(p, dir, tri[0], tri[1], tri[2]); h && h->first < best) {
        best = h->first;
        best_back = h->second;
      }
    }
    if (std::isfinite(best)) {
      ++hits;
      back += best_back ? 1 : 0;
    }
  }
  return hits >= 12 && back >= 12;
}

}  // namespace dep
