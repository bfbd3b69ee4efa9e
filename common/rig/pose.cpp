#include "rig/pose.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace stickies::rig {

Mat3 rotationFromRpyDeg(double roll_deg, double pitch_deg, double yaw_deg) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const Eigen::AngleAxisd rx(roll_deg * kDeg, Vec3::UnitX());
  const Eigen::AngleAxisd ry(pitch_deg * kDeg, Vec3::UnitY());
  const Eigen::AngleAxisd rz(yaw_deg * kDeg, Vec3::UnitZ());
  return (rz * ry * rx).toRotationMatrix();
}

Vec3 rpyDegFromRotation(const Mat3& R) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  return Vec3(std::atan2(R(2, 1), R(2, 2)) * kDeg, std::asin(std::clamp(-R(2, 0), -1.0, 1.0)) * kDeg,
              std::atan2(R(1, 0), R(0, 0)) * kDeg);
}

Mat3 lookAtRotation(const Vec3& eye_mm, const Vec3& target_mm, double roll_deg) {
  const Vec3 d = target_mm - eye_mm;
  if (!(d.norm() > 1e-9)) throw std::invalid_argument("look-at: eye and target coincide");
  const Vec3 z = d.normalized();
  const Vec3 x_raw = Vec3::UnitY().cross(z);  // world "down" x forward = right
  if (!(x_raw.norm() > 1e-9)) throw std::invalid_argument("look-at: optical axis is vertical");
  const Vec3 x = x_raw.normalized();
  const Vec3 y = z.cross(x);
  Mat3 device_to_world;
  device_to_world.col(0) = x;
  device_to_world.col(1) = y;
  device_to_world.col(2) = z;
  return device_to_world * rotationFromRpyDeg(0.0, 0.0, roll_deg);
}

}  // namespace stickies::rig
