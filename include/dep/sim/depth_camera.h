#pragma once
/// @file The simulated depth camera: renders the ray scene with optional seeded Gaussian noise.

#include "dep/core/rng.h"
#include "dep/geometry/camera_model.h"
#include "dep/geometry/depth_image.h"
#include "dep/sim/ray_scene.h"

namespace dep {

/// Pinhole depth camera over a RayScene. Noise (CameraParams::noise_stddev_m) is drawn from the
/// Rng given at construction, so a seed reproduces the same frames.
///
/// Noise model: every pixel with a return gets depth + N(0, sigma^2), clamped at 0 (never
/// negative); a noisy value whose Euclidean distance along the pixel ray exceeds range_m becomes
/// DepthImage::kNoReturn. No-return pixels stay no-return (no spurious returns). The draws run
/// row-major over the hit pixels.
class DepthCamera {
 public:
  /// Validates `params` (ConfigError naming the "sensor" field).
  DepthCamera(const CameraParams& params, Rng rng);
  /// The camera model (shared with the map integrator and the gain).
  [[nodiscard]] const CameraModel& model() const { return model_; }
  /// Renders one frame from body pose `pose` at time `stamp_s`.
  [[nodiscard]] DepthImage capture(const RayScene& scene, const Pose& pose, double stamp_s);
  /// As capture(), into an existing image (reuses its buffer when the size matches).
  void capture(const RayScene& scene, const Pose& pose, double stamp_s, DepthImage* out);

 private:
  CameraModel model_;
  Rng rng_;
};

}  // namespace dep
