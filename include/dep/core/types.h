#pragma once
/// @file Basic geometric types shared by every DEP component (world frame: x forward/east,
/// y left/north, z up; metres and radians unless a name says otherwise).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace dep {

using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Vec3i = Eigen::Vector3i;
using Mat3 = Eigen::Matrix3d;
using Isometry3 = Eigen::Isometry3d;

/// A UAV pose: position in the world frame and heading (yaw about +z, radians, counter-clockwise
/// from +x). Roll and pitch are not modelled: the vehicle is a kinematic quadrotor.
struct Pose {
  Vec3 position_m = Vec3::Zero();
  double yaw_rad = 0.0;

  /// The rigid transform world <- body for this pose.
  [[nodiscard]] Isometry3 toIsometry() const {
    Isometry3 t = Isometry3::Identity();
    t.translate(position_m);
    t.rotate(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()));
    return t;
  }
};

/// Wraps an angle to (-pi, pi].
[[nodiscard]] double wrapAngle(double angle_rad);

/// Builds a rigid transform from a position and roll/pitch/yaw (radians, applied as Gazebo/SDF do:
/// R = Rz(yaw) * Ry(pitch) * Rx(roll)).
[[nodiscard]] Isometry3 makeIsometry(const Vec3& position_m, const Vec3& rpy_rad);

}  // namespace dep
