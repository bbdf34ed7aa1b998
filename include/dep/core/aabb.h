#pragma once
/// @file Axis-aligned boxes.

#include <algorithm>
#include <limits>

#include "dep/core/types.h"

namespace dep {

/// An axis-aligned box [min, max] in metres. A default-constructed box is empty (min > max), so
/// extending it by points gives their bounding box.
struct Aabb {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());

  Aabb() = default;
  Aabb(const Vec3& lo, const Vec3& hi) : min(lo), max(hi) {}

  /// A box of the given full size centred on a point.
  static Aabb fromCenterSize(const Vec3& center, const Vec3& size) {
    return {center - 0.5 * size, center + 0.5 * size};
  }

  [[nodiscard]] bool empty() const { return (min.array() > max.array()).any(); }
  [[nodiscard]] Vec3 size() const { return empty() ? Vec3::Zero() : Vec3(max - min); }
  [[nodiscard]] Vec3 center() const { return 0.5 * (min + max); }
  [[nodiscard]] double volume() const {
    const Vec3 s = size();
    return s.x() * s.y() * s.z();
  }
  /// True if p lies inside or on the boundary.
  [[nodiscard]] bool contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  /// True if the closed boxes share at least one point.
  [[nodiscard]] bool intersects(const Aabb& o) const {
    return (min.array() <= o.max.array()).all() && (o.min.array() <= max.array()).all();
  }
  void extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Aabb& o) {
    if (o.empty()) return;
    min = min.cwiseMin(o.min);
    max = max.cwiseMax(o.max);
  }
  /// The box grown by `margin` metres on every side.
  [[nodiscard]] Aabb inflated(double margin) const {
    return {min.array() - margin, max.array() + margin};
  }
  /// The common part (possibly empty).
  [[nodiscard]] Aabb intersection(const Aabb& o) const {
    return {min.cwiseMax(o.min), max.cwiseMin(o.max)};
  }
  /// Euclidean distance from p to the box (0 inside).
  [[nodiscard]] double distance(const Vec3& p) const {
    const Vec3 d = (min - p).cwiseMax(p - max).cwiseMax(Vec3::Zero());
    return d.norm();
  }
  /// Euclidean distance between two boxes (0 if they touch or overlap).
  [[nodiscard]] double distance(const Aabb& o) const {
    const Vec3 d = (min - o.max).cwiseMax(o.min - max).cwiseMax(Vec3::Zero());
    return d.norm();
  }
};

}  // namespace dep
