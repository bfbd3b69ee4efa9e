#pragma once
// Rigid transforms between the rig's frames, all lengths in mm.
//
// A RigidTransform named a_to_b maps a point's coordinates in frame a to its
// coordinates in frame b: x_b = R x_a + t. Naming the direction in every
// variable is what keeps the camera (world -> device) and the plane
// (plane -> world) conventions from being mixed up.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace stickies::rig {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct RigidTransform {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();  ///< mm

  Vec3 apply(const Vec3& x) const { return R * x + t; }
  RigidTransform inverse() const { return {R.transpose(), -(R.transpose() * t)}; }
  /// (*this) after `first`: x -> this(first(x)).
  RigidTransform after(const RigidTransform& first) const { return {R * first.R, R * first.t + t}; }
};

/// Rz(yaw) * Ry(pitch) * Rx(roll), angles in degrees, right-handed rotations
/// about the axes of the frame the result is expressed in. With the rig's axes
/// (x right, y down, z forward) roll turns about x, pitch about the vertical y
/// and yaw about the viewing axis z.
Mat3 rotationFromRpyDeg(double roll_deg, double pitch_deg, double yaw_deg);
/// The inverse for a rotation matrix: (roll, pitch, yaw) in degrees, pitch
/// in [-90, 90] (at +-90 roll and yaw are not unique).
Vec3 rpyDegFromRotation(const Mat3& R);

/// Device-to-world rotation of a device at `eye_mm` whose optical axis (+z)
/// passes through `target_mm`, with its image x axis horizontal (perpendicular
/// to world y, which points down), then turned by `roll_deg` about its optical
/// axis. Throws std::invalid_argument when eye == target or the axis is
/// vertical (no horizontal x axis exists).
Mat3 lookAtRotation(const Vec3& eye_mm, const Vec3& target_mm, double roll_deg = 0.0);

}  // namespace stickies::rig
