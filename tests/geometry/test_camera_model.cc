// CameraModel: projection round trips, frustum membership, mount transform, validation.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dep/core/config_error.h"
#include "dep/core/rng.h"
#include "dep/geometry/camera_model.h"

namespace dep {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(CameraModel, PixelRayProjectRoundTrip) {
  for (const CameraParams& p : {CameraParams{}, CameraParams::paper()}) {
    const CameraModel cam(p);
    Rng rng(5);
    for (int n = 0; n < 500; ++n) {
      const double u = rng.uniform(-0.5, p.width_px - 0.5);
      const double v = rng.uniform(-0.5, p.height_px - 0.5);
      const Vec3 ray = cam.pixelRay(u, v);
      EXPECT_DOUBLE_EQ(ray.x(), 1.0);
      const auto uv = cam.project(rng.uniform(0.1, 10.0) * ray);
      ASSERT_TRUE(uv.has_value());
      EXPECT_NEAR(uv->x(), u, 1e-9);
      EXPECT_NEAR(uv->y(), v, 1e-9);
    }
    // And the other way: a point, projected, then back-projected at its depth.
    for (int n = 0; n < 500; ++n) {
      const Vec3 p_cam(rng.uniform(0.1, 5.0), rng.uniform(-3, 3), rng.uniform(-3, 3));
      const auto uv = cam.project(p_cam);
      ASSERT_TRUE(uv.has_value());
      EXPECT_LT((cam.pixelRay(uv->x(), uv->y()) * p_cam.x() - p_cam).norm(), 1e-9);
    }
  }
}

TEST(CameraModel, PixelConventions) {
  const CameraModel cam{CameraParams{}};
  // Top-left pixel looks left (+y) and up (+z); bottom-right right and down.
  const Vec3 tl = cam.pixelRay(0, 0);
  const Vec3 br = cam.pixelRay(cam.width() - 1, cam.height() - 1);
  EXPECT_GT(tl.y(), 0.0);
  EXPECT_GT(tl.z(), 0.0);
  EXPECT_LT(br.y(), 0.0);
  EXPECT_LT(br.z(), 0.0);
  EXPECT_NEAR(tl.y(), -br.y(), 1e-12);
  // The outer pixel edges are exactly the field of view.
  EXPECT_NEAR(cam.pixelRay(-0.5, 0).y(), std::tan(0.5 * 103.2 * kDeg), 1e-12);
  EXPECT_NEAR(cam.pixelRay(0, -0.5).z(), std::tan(0.5 * 77.4 * kDeg), 1e-12);
  EXPECT_FALSE(cam.project(Vec3(-1.0, 0.0, 0.0)).has_value());
  EXPECT_FALSE(cam.project(Vec3(0.0, 1.0, 0.0)).has_value());
}

TEST(CameraModel, InFrustum) {
  const CameraModel cam{CameraParams{}};
  const double th = std::tan(0.5 * 103.2 * kDeg);
  const double tv = std::tan(0.5 * 77.4 * kDeg);
  // Every pixel centre within range is inside; just beyond range is outside.
  for (int v = 0; v < cam.height(); v += 7) {
    for (int u = 0; u < cam.width(); u += 7) {
      const Vec3 dir = cam.pixelRay(u, v).normalized();
      EXPECT_TRUE(cam.inFrustum(3.99 * dir));
      EXPECT_FALSE(cam.inFrustum(4.01 * dir));
    }
  }
  EXPECT_TRUE(cam.inFrustum(Vec3(1.0, 0.999 * th, 0.0)));
  EXPECT_FALSE(cam.inFrustum(Vec3(1.0, 1.001 * th, 0.0)));
  EXPECT_TRUE(cam.inFrustum(Vec3(1.0, 0.0, -0.999 * tv)));
  EXPECT_FALSE(cam.inFrustum(Vec3(1.0, 0.0, -1.001 * tv)));
  EXPECT_FALSE(cam.inFrustum(Vec3(-1.0, 0.0, 0.0)));
  EXPECT_FALSE(cam.inFrustum(Vec3(0.0, 0.0, 0.0)));
}

TEST(CameraModel, WorldFrustumAndMountOffset) {
  CameraParams p;
  p.mount_offset_m = Vec3(0.1, 0.0, 0.05);
  const CameraModel cam(p);
  const Pose pose{Vec3(1.0, 2.0, 1.5), std::numbers::pi / 2};  // looking along +y
  const Isometry3 t = cam.cameraToWorld(pose);
  EXPECT_LT((t.translation() - Vec3(1.0, 2.1, 1.55)).norm(), 1e-12);
  EXPECT_LT((t.linear() * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);
  EXPECT_TRUE(cam.inFrustum(pose, Vec3(1.0, 4.0, 1.5)));
  EXPECT_FALSE(cam.inFrustum(pose, Vec3(1.0, 0.0, 1.5)));   // behind
  EXPECT_FALSE(cam.inFrustum(pose, Vec3(4.0, 2.2, 1.5)));   // to the side (+x is right)
  EXPECT_FALSE(cam.inFrustum(pose, Vec3(1.0, 6.2, 1.55)));  // beyond range
}

TEST(CameraModel, ValidateNamesTheField) {
  const auto message = [](const CameraParams& p) {
    try {
      p.validate("sensor");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CameraParams p;
  EXPECT_EQ(message(p), "");
  p.hfov_deg = 180.0;
  EXPECT_NE(message(p).find("sensor.hfov_deg"), std::string::npos);
  p = CameraParams{};
  p.width_px = 0;
  EXPECT_NE(message(p).find("sensor.width_px"), std::string::npos);
  p = CameraParams{};
  p.range_m = -1.0;
  EXPECT_NE(message(p).find("sensor.range_m"), std::string::npos);
}

}  // namespace
}  // namespace dep
