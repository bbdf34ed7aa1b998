#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "dep/core/config_error.h"
#include "dep/core/types.h"

namespace dep {
namespace {

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  constexpr double kPi = std::numbers::pi;
  EXPECT_NEAR(wrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(0.25), 0.25, 1e-15);
  EXPECT_NEAR(wrapAngle(-2 * kPi - 0.5), -0.5, 1e-12);
}

TEST(MakeIsometry, AppliesYawAfterRoll) {
  const Isometry3 t =
      makeIsometry(Vec3(1, 2, 3), Vec3(std::numbers::pi / 2, 0, std::numbers::pi / 2));
  // Roll +90 maps y to z; yaw +90 then maps x to y.
  const Vec3 p = t * Vec3(0, 1, 0);
  EXPECT_NEAR((p - Vec3(1, 2, 4)).norm(), 0.0, 1e-12);
  const Vec3 q = t * Vec3(1, 0, 0);
  EXPECT_NEAR((q - Vec3(1, 3, 3)).norm(), 0.0, 1e-12);
}

TEST(ConfigErrors, NameTheField) {
  try {
    requirePositive(std::nan(""), "robot.max_speed_mps");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.max_speed_mps"), std::string::npos);
  }
  EXPECT_THROW(requireInRange(5.0, 0.0, 1.0, "x"), ConfigError);
  EXPECT_NO_THROW(requireNonNegative(0.0, "x"));
}

}  // namespace
}  // namespace dep
