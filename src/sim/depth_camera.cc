#include "dep/sim/depth_camera.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace dep {
namespace {

const CameraParams& validated(const CameraParams& params) {
  params.validate();
  return params;
}

}  // namespace

DepthCamera::DepthCamera(const CameraParams& params, Rng rng)
    : model_(validated(params)), rng_(std::move(rng)) {}

DepthImage DepthCamera::capture(const RayScene& scene, const Pose& pose, double stamp_s) {
  DepthImage img;
  capture(scene, pose, stamp_s, &img);
  return img;
}

void DepthCamera::capture(const RayScene& scene, const Pose& pose, double stamp_s,
                          DepthImage* out) {
  scene.renderDepth(model_, pose, out);
  out->stamp_s = stamp_s;
  const double sigma = model_.params().noise_stddev_m;
  if (!(sigma > 0.0)) return;
  const double range = model_.range_m();
  const int w = out->width;
  const int h = out->height;
  // Row-major draws over the hit pixels only, so a seed fixes every frame.
  for (int v = 0; v < h; ++v) {
    const double rz = model_.pixelRay(0, v).z();
    for (int u = 0; u < w; ++u) {
      float& d = out->at(u, v);
      if (!std::isfinite(d)) continue;
      const double ry = model_.pixelRay(u, 0).y();
      const double noisy = std::max(0.0, d + rng_.normal(0.0, sigma));
      // The range is Euclidean along the ray: depth * |(1, ry, rz)|.
      const double euclid = noisy * std::sqrt(1.0 + ry * ry + rz * rz);
      d = euclid > range ? DepthImage::kNoReturn : static_cast<float>(noisy);
    }
  }
}

}  // namespace dep
