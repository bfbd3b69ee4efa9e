#include "rig/camera_model.h"

namespace stickies::rig {

Mat3 Intrinsics::K() const {
  Mat3 k;
  k << fx_px, 0.0, cx_px, 0.0, fy_px, cy_px, 0.0, 0.0, 1.0;
  return k;
}

Intrinsics Intrinsics::fromSensor(int width_px, int height_px, double focal_mm, double pixel_um) {
  Intrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx_px = k.fy_px = focal_mm / (pixel_um * 1e-3);
  k.cx_px = 0.5 * (width_px - 1);
  k.cy_px = 0.5 * (height_px - 1);
  return k;
}

double PinholeModel::depth(const Vec3& p) const { return world_to_device_.apply(p).z(); }

std::optional<Vec2> PinholeModel::project(const Vec3& p) const {
  const Vec3 d = world_to_device_.apply(p);
  if (!(d.z() > 0.0)) return std::nullopt;
  return Vec2(k_.fx_px * d.x() / d.z() + k_.cx_px, k_.fy_px * d.y() / d.z() + k_.cy_px);
}

Ray PinholeModel::backProject(const Vec2& px) const {
  const Vec3 dir_device((px.x() - k_.cx_px) / k_.fx_px, (px.y() - k_.cy_px) / k_.fy_px, 1.0);
  const RigidTransform d2w = deviceToWorld();
  return Ray{d2w.t, (d2w.R * dir_device).normalized()};
}

bool PinholeModel::inImage(const Vec2& px) const {
  return px.x() >= -0.5 && px.y() >= -0.5 && px.x() < k_.width_px - 0.5 && px.y() < k_.height_px - 0.5;
}

PinholeModel defaultCamera() {
  const Vec3 centre(100.0, 0.0, 0.0);
  RigidTransform device_to_world{lookAtRotation(centre, Vec3(0.0, 0.0, 600.0)), centre};
  return PinholeModel(Intrinsics::fromSensor(640, 480, 3.5, 4.8), device_to_world.inverse());
}

PinholeModel defaultProjector() {
  Intrinsics k;
  k.width_px = 1024;
  k.height_px = 768;
  k.fx_px = k.fy_px = 1600.0;
  k.cx_px = 511.5;
  k.cy_px = 383.5;
  return PinholeModel(k, RigidTransform{});
}

}  // namespace stickies::rig
