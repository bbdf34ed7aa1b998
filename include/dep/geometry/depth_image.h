#pragma once
/// @file A depth image as the camera delivers it.

#include <limits>
#include <vector>

#include "dep/core/types.h"

namespace dep {

/// Depth along the camera's optical axis (+x of the camera frame, see CameraModel) per pixel, in
/// metres, row-major with (0,0) top-left. A pixel whose ray hits nothing within the camera range
/// holds +infinity ("no return": the ray was free up to range_m).
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;  ///< width*height values
  Pose body_pose;              ///< the body pose the frame was taken from (odometry)
  double stamp_s = 0.0;        ///< simulated time of capture [s]

  static constexpr float kNoReturn = std::numeric_limits<float>::infinity();

  DepthImage() = default;
  DepthImage(int w, int h)
      : width(w), height(h), depth_m(static_cast<std::size_t>(w) * h, kNoReturn) {}
  [[nodiscard]] float at(int u, int v) const {
    return depth_m[static_cast<std::size_t>(v) * width + u];
  }
  float& at(int u, int v) { return depth_m[static_cast<std::size_t>(v) * width + u]; }
};

}  // namespace dep
