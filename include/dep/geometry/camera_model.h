#pragma once
/// @file The pinhole depth camera model shared by the simulator's renderer, the map integrator and
/// the planners' gain evaluation, so all three agree on what the sensor sees.

#include <cmath>
#include <optional>
#include <string>

#include "dep/core/types.h"

namespace dep {

/// Intrinsics and limits of a depth camera. Camera frame = body frame: +x is the optical axis
/// (forward), +y left, +z up. Pixel (u, v): u grows to the right (towards -y), v grows downwards
/// (towards -z); (0, 0) is the top-left pixel.
struct CameraParams {
  int width_px = 160;           ///< image width [px], default 160
  int height_px = 120;          ///< image height [px], default 120
  double hfov_deg = 103.2;      ///< horizontal field of view [deg], default 103.2 (paper Table III)
  double vfov_deg = 77.4;       ///< vertical field of view [deg], default 77.4 (paper Table III)
  double range_m = 4.0;         ///< maximum sensing distance (Euclidean) [m], default 4
  double rate_hz = 10.0;        ///< frame rate [Hz], default 10
  double noise_stddev_m = 0.0;  ///< Gaussian depth noise sigma [m], default 0 (noise-free)
  Vec3 mount_offset_m = Vec3::Zero();  ///< camera origin in the body frame [m], default 0

  /// The paper's sensor: 640x480 at 30 Hz, same FoV and range.
  static CameraParams paper();
  /// Throws ConfigError naming the field (prefixed by `prefix`) for an impossible value.
  void validate(const std::string& prefix = "sensor") const;
};

/// Projection and back-projection for one CameraParams. Cheap to copy.
class CameraModel {
 public:
  explicit CameraModel(const CameraParams& params);

  [[nodiscard]] const CameraParams& params() const { return params_; }
  [[nodiscard]] int width() const { return params_.width_px; }
  [[nodiscard]] int height() const { return params_.height_px; }
  [[nodiscard]] double range_m() const { return params_.range_m; }

  /// Unnormalised ray direction through the centre of pixel (u, v) in the camera frame, with
  /// x component exactly 1 (so depth along the axis d gives the point d * direction).
  [[nodiscard]] Vec3 pixelRay(double u, double v) const {
    return {1.0, -(u + 0.5 - cx_) / fx_, -(v + 0.5 - cy_) / fy_};
  }
  /// Projects a camera-frame point to continuous pixel coordinates (top-left pixel's centre at
  /// (0.5, 0.5) minus 0.5, i.e. the same convention as pixelRay), or nothing if it is behind.
  [[nodiscard]] std::optional<Eigen::Vector2d> project(const Vec3& p_cam) const;
  /// True if a camera-frame point lies inside the angular field of view and within range_m.
  [[nodiscard]] bool inFrustum(const Vec3& p_cam) const;
  /// True if a world point is inside the frustum of a camera at body pose `pose`.
  [[nodiscard]] bool inFrustum(const Pose& pose, const Vec3& p_world) const;
  /// World <- camera transform for a body pose (applies the mount offset).
  [[nodiscard]] Isometry3 cameraToWorld(const Pose& pose) const;

  [[nodiscard]] double fx() const { return fx_; }
  [[nodiscard]] double fy() const { return fy_; }
  [[nodiscard]] double tanHalfHfov() const { return tan_half_h_; }
  [[nodiscard]] double tanHalfVfov() const { return tan_half_v_; }

 private:
  CameraParams params_;
  double fx_, fy_, cx_, cy_, tan_half_h_, tan_half_v_;
};

}  // namespace dep
