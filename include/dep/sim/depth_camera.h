#pragma once
/// @file The simulated depth camera: renders the ray scene with optional seeded Gaussian noise.

#include "dep/core/rng.h"
#include "dep/geometry/camera_model.h"
#include "dep/geometry/depth_image.h"
#include "dep/sim/ray_scene.h"

namespace dep {

/// Pinhole depth camera over a RayScene. Noise (CameraParams::noise_stddev_m) is drawn from the
/// Rng given at construction, so a seed reproduces the same frames.
class DepthCamera {
 public:
  DepthCamera(const CameraParams& params, Rng rng);
  [[nodiscard]] const CameraModel& model() const { return model_; }
  /// Renders one frame from body pose `pose` at time `stamp_s`.
  [[nodiscard]] DepthImage capture(const RayScene& scene, const Pose& pose, double stamp_s);

 private:
  CameraModel model_;
  Rng rng_;
};

}  // namespace dep
