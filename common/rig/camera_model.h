#pragma once
// Pinhole models of the camera and the projector (a projector is a camera
// with the light going the other way). No lens distortion: the method needs
// no calibration, the simulator needs a model only to render, and distortion
// would break the plane-induced homographies that make rendering cheap.
//
// Pixel convention (both devices): pixel (i, j) has its centre at (i, j), so
// the image spans [-0.5, width-0.5] x [-0.5, height-0.5]. This is the
// convention of FiducialLayout::renderInto and of the trackers.
//
// World frame: the projector's rest frame, origin at its centre of projection,
// x right, y down, z along its optical axis towards the scene, mm. The default
// projector sits at the origin with the identity pose; the camera sits beside
// it (see defaultCamera()).
#include <optional>

#include <Eigen/Core>

#include "geometry/quad.h"
#include "rig/pose.h"

namespace stickies::rig {

struct Intrinsics {
  double fx_px = 0, fy_px = 0;  ///< focal lengths in pixels
  double cx_px = 0, cy_px = 0;  ///< principal point, pixel-centre convention
  int width_px = 0, height_px = 0;

  Mat3 K() const;
  /// Square pixels of `pixel_um`, lens of `focal_mm`, principal point at the
  /// image centre ((w-1)/2, (h-1)/2).
  static Intrinsics fromSensor(int width_px, int height_px, double focal_mm, double pixel_um);
};

/// A ray in world coordinates: origin at the device centre (mm), unit direction.
struct Ray {
  Vec3 origin_mm = Vec3::Zero();
  Vec3 direction = Vec3::UnitZ();
  Vec3 at(double distance_mm) const { return origin_mm + distance_mm * direction; }
};

class PinholeModel {
 public:
  PinholeModel() = default;
  PinholeModel(const Intrinsics& intrinsics, const RigidTransform& world_to_device)
      : k_(intrinsics), world_to_device_(world_to_device) {}

  const Intrinsics& intrinsics() const { return k_; }
  const RigidTransform& worldToDevice() const { return world_to_device_; }
  RigidTransform deviceToWorld() const { return world_to_device_.inverse(); }
  Vec3 centreWorld() const { return deviceToWorld().t; }
  void setWorldToDevice(const RigidTransform& t) { world_to_device_ = t; }

  /// Pixel of a world point (mm); nullopt when the point is not in front of
  /// the device (depth <= 0). Points outside the image are returned as well:
  /// use inImage() to test.
  std::optional<Vec2> project(const Vec3& point_world_mm) const;
  /// Depth of a world point along the optical axis, mm (negative: behind).
  double depth(const Vec3& point_world_mm) const;
  /// The ray through a pixel (any real coordinates, not only inside the image).
  Ray backProject(const Vec2& pixel) const;
  bool inImage(const Vec2& pixel) const;

 private:
  Intrinsics k_;
  RigidTransform world_to_device_;
};

/// 640x480, 4.8 um pixels, 3.5 mm lens (f = 729.2 px): the paper's Basler
/// acA640-750um with the HF3.5M-2. Centre at (+100, 0, 0) mm, i.e. 100 mm to
/// the right of the projector, toed in so that its optical axis meets the
/// projector's axis 600 mm away, where the plane rests.
PinholeModel defaultCamera();

/// XGA DMD, 1024x768, f = 1600 px (throw ratio 1.56): a 120 mm content quad
/// at 600 mm spans 320 px, about a third of the width, which leaves room for
/// the 20 mm motions of the evaluation on every side. At the world origin,
/// identity pose.
PinholeModel defaultProjector();

}  // namespace stickies::rig
