#include "dep/core/robot_params.h"

#include "dep/core/config_error.h"

namespace dep {

void RobotParams::validate(const std::string& prefix) const {
  for (int a = 0; a < 3; ++a) requirePositive(size_m[a], prefix + ".size_m");
  requirePositive(max_speed_mps, prefix + ".max_speed_mps");
  requirePositive(max_yaw_rate_radps, prefix + ".max_yaw_rate_radps");
  requirePositive(max_accel_mps2, prefix + ".max_accel_mps2");
  requirePositive(max_yaw_accel_radps2, prefix + ".max_yaw_accel_radps2");
}

}  // namespace dep
