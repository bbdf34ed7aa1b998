// DepthCamera: presets, noise model (seeded, never negative, beyond range -> no return).

#include <gtest/gtest.h>

#include <cmath>

#include "dep/core/config_error.h"
#include "dep/sim/depth_camera.h"
#include "runtime_test_util.h"

namespace dep {
namespace {

TriangleMesh wallAt(double x) {
  TriangleMesh m;
  test::addQuad(&m, Vec3(x, -40, -40), Vec3(x, 40, -40), Vec3(x, 40, 40), Vec3(x, -40, 40));
  return m;
}

TEST(DepthCamera, Presets) {
  const CameraParams d;
  EXPECT_EQ(d.width_px, 160);
  EXPECT_EQ(d.height_px, 120);
  EXPECT_DOUBLE_EQ(d.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(d.hfov_deg, 103.2);
  EXPECT_DOUBLE_EQ(d.vfov_deg, 77.4);
  EXPECT_DOUBLE_EQ(d.range_m, 4.0);
  const CameraParams p = CameraParams::paper();
  EXPECT_EQ(p.width_px, 640);
  EXPECT_EQ(p.height_px, 480);
  EXPECT_DOUBLE_EQ(p.rate_hz, 30.0);
  RayScene scene(wallAt(2.0));
  DepthCamera cam(p, Rng(1));
  const DepthImage img = cam.capture(scene, Pose{}, 1.25);
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 480);
  EXPECT_DOUBLE_EQ(img.stamp_s, 1.25);
  EXPECT_NEAR(img.at(320, 240), 2.0, 1e-5);
}

TEST(DepthCamera, RejectsInvalidParams) {
  CameraParams p;
  p.range_m = -1.0;
  EXPECT_THROW(DepthCamera(p, Rng(1)), ConfigError);
}

TEST(DepthCamera, NoiseIsSeededGaussianAndNeverNegative) {
  CameraParams p;
  p.noise_stddev_m = 0.05;
  RayScene scene(wallAt(2.0));
  DepthCamera a(p, Rng(7));
  DepthCamera b(p, Rng(7));
  DepthCamera c(p, Rng(8));
  const DepthImage ia = a.capture(scene, Pose{}, 0.0);
  const DepthImage ib = b.capture(scene, Pose{}, 0.0);
  const DepthImage ic = c.capture(scene, Pose{}, 0.0);
  EXPECT_EQ(ia.depth_m, ib.depth_m);
  EXPECT_NE(ia.depth_m, ic.depth_m);
  // Successive frames draw new noise.
  EXPECT_NE(a.capture(scene, Pose{}, 0.1).depth_m, ia.depth_m);
  double sum = 0.0;
  double sum2 = 0.0;
  int n = 0;
  for (const float d : ia.depth_m) {
    ASSERT_TRUE(std::isfinite(d));
    sum += d - 2.0;
    sum2 += (d - 2.0) * (d - 2.0);
    ++n;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.002);  // 19200 draws: standard error 0.00036
  EXPECT_NEAR(sd, 0.05, 0.002);

  // Very close wall, large noise: clamped at zero, never negative.
  CameraParams loud;
  loud.noise_stddev_m = 0.5;
  RayScene near_scene(wallAt(0.05));
  DepthCamera l(loud, Rng(3));
  const DepthImage il = l.capture(near_scene, Pose{}, 0.0);
  int zeros = 0;
  for (const float d : il.depth_m) {
    ASSERT_GE(d, 0.0f);
    zeros += d == 0.0f;
  }
  EXPECT_GT(zeros, 1000);
}

TEST(DepthCamera, NoisyDepthBeyondRangeBecomesNoReturn) {
  CameraParams p;
  p.noise_stddev_m = 0.1;
  // On the axis the wall is at 3.95 m, right below the 4 m range: noise pushes about 30% out.
  RayScene scene(wallAt(3.95));
  DepthCamera cam(p, Rng(5));
  const DepthImage img = cam.capture(scene, Pose{}, 0.0);
  const CameraModel& model = cam.model();
  int none_near_axis = 0;
  for (int v = 0; v < img.height; ++v) {
    for (int u = 0; u < img.width; ++u) {
      const float d = img.at(u, v);
      if (std::isfinite(d)) {
        EXPECT_LE(d * model.pixelRay(u, v).norm(), p.range_m + 1e-5);
      } else if (std::abs(u - 80) < 5 && std::abs(v - 60) < 5) {
        ++none_near_axis;
      }
    }
  }
  EXPECT_GT(none_near_axis, 10);
  // No spurious returns where the noise-free image has none.
  RayScene empty{TriangleMesh{}};
  const DepthImage ie = cam.capture(empty, Pose{}, 0.0);
  for (const float d : ie.depth_m) EXPECT_EQ(d, DepthImage::kNoReturn);
}

}  // namespace
}  // namespace dep
