#include "dep/geometry/camera_model.h"

#include <numbers>

#include "dep/core/config_error.h"

namespace dep {

CameraParams CameraParams::paper() {
  CameraParams p;
  p.width_px = 640;
  p.height_px = 480;
  p.rate_hz = 30.0;
  return p;
}

void CameraParams::validate(const std::string& prefix) const {
  if (width_px < 1 || width_px > 8192) {
    throw ConfigError(prefix + ".width_px",
                      "expected an integer in [1, 8192], got " + std::to_string(width_px));
  }
  if (height_px < 1 || height_px > 8192) {
    throw ConfigError(prefix + ".height_px",
                      "expected an integer in [1, 8192], got " + std::to_string(height_px));
  }
  // Strictly below 180 degrees: a pinhole camera cannot see sideways.
  requireInRange(hfov_deg, 1.0, 179.0, prefix + ".hfov_deg");
  requireInRange(vfov_deg, 1.0, 179.0, prefix + ".vfov_deg");
  requirePositive(range_m, prefix + ".range_m");
  requirePositive(rate_hz, prefix + ".rate_hz");
  requireNonNegative(noise_stddev_m, prefix + ".noise_stddev_m");
  for (int a = 0; a < 3; ++a) requireFinite(mount_offset_m[a], prefix + ".mount_offset_m");
}

CameraModel::CameraModel(const CameraParams& params) : params_(params) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  tan_half_h_ = std::tan(0.5 * params.hfov_deg * kDeg);
  tan_half_v_ = std::tan(0.5 * params.vfov_deg * kDeg);
  cx_ = 0.5 * params.width_px;
  cy_ = 0.5 * params.height_px;
  fx_ = cx_ / tan_half_h_;
  fy_ = cy_ / tan_half_v_;
}

std::optional<Eigen::Vector2d> CameraModel::project(const Vec3& p_cam) const {
  if (p_cam.x() <= 0.0) return std::nullopt;
  const double u = cx_ - fx_ * p_cam.y() / p_cam.x() - 0.5;
  const double v = cy_ - fy_ * p_cam.z() / p_cam.x() - 0.5;
  return Eigen::Vector2d(u, v);
}

bool CameraModel::inFrustum(const Vec3& p_cam) const {
  if (p_cam.x() <= 0.0) return false;
  if (p_cam.squaredNorm() > params_.range_m * params_.range_m) return false;
  return std::abs(p_cam.y()) <= tan_half_h_ * p_cam.x() &&
         std::abs(p_cam.z()) <= tan_half_v_ * p_cam.x();
}

Isometry3 CameraModel::cameraToWorld(const Pose& pose) const {
  Isometry3 t = pose.toIsometry();
  t.translate(params_.mount_offset_m);
  return t;
}

bool CameraModel::inFrustum(const Pose& pose, const Vec3& p_world) const {
  return inFrustum(cameraToWorld(pose).inverse() * p_world);
}

}  // namespace dep
