#include "dep/core/types.h"

#include <cmath>
#include <numbers>

namespace dep {

double wrapAngle(double angle_rad) {
  double a = std::fmod(angle_rad + std::numbers::pi, 2.0 * std::numbers::pi);
  if (a <= 0.0) a += 2.0 * std::numbers::pi;
  return a - std::numbers::pi;
}

Isometry3 makeIsometry(const Vec3& position_m, const Vec3& rpy_rad) {
  Isometry3 t = Isometry3::Identity();
  t.translate(position_m);
  t.rotate(Eigen::AngleAxisd(rpy_rad.z(), Vec3::UnitZ()) *
           Eigen::AngleAxisd(rpy_rad.y(), Vec3::UnitY()) *
           Eigen::AngleAxisd(rpy_rad.x(), Vec3::UnitX()));
  return t;
}

}  // namespace dep
