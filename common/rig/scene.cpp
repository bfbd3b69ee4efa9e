#include "rig/scene.h"

#include <Eigen/LU>

namespace stickies::rig {
namespace {

// Maps pixels of device `from` to pixels of device `to` through the sheet's
// plane, checking both depths in double (the homographies alone cannot tell
// "both behind" from "both in front").
std::optional<Quad> throughPlane(const FrameGeometry& g, const PinholeModel& from, const PinholeModel& to,
                                 const Quad& px) {
  if (!g.homographies.plane_visible || !g.homographies.projector_lights_visible_face) return std::nullopt;
  const Mat3 plane_from_dev = planeToImage(g.plane_to_world, from).inverse();
  Quad out;
  for (int i = 0; i < 4; ++i) {
    const Vec3 ab = plane_from_dev * Vec3(px[i].x(), px[i].y(), 1.0);
    if (!(ab.z() > 0.0)) return std::nullopt;  // the ray meets the plane behind `from`
    const Vec3 world = TexturedPlane::toWorld(g.plane_to_world, Vec2(ab.x() / ab.z(), ab.y() / ab.z()));
    const auto p = to.project(world);
    if (!p) return std::nullopt;
    out[i] = *p;
  }
  return out;
}

}  // namespace

Scene::Scene(TexturedPlane plane, const RigidTransform& plane_rest_to_world, const PinholeModel& camera_rest,
             const PinholeModel& projector, Trajectory plane_motion, Trajectory camera_motion)
    : plane_(std::move(plane)),
      plane_rest_(plane_rest_to_world),
      camera_rest_(camera_rest),
      projector_(projector),
      plane_motion_(std::move(plane_motion)),
      camera_motion_(std::move(camera_motion)) {}

FrameGeometry Scene::at(double t_s) const {
  FrameGeometry g;
  g.t_s = t_s;
  g.projector = projector_;
  g.plane_to_world = plane_motion_.at(t_s).applyTo(plane_rest_);
  g.camera = camera_rest_;
  if (camera_motion_.kind() != Trajectory::Kind::kStatic) {
    const RigidTransform cam_to_world = camera_motion_.at(t_s).applyTo(camera_rest_.deviceToWorld());
    g.camera.setWorldToDevice(cam_to_world.inverse());
  }
  g.homographies = planeHomographies(plane_, g.plane_to_world, g.camera, projector_);
  const Quad mm = plane_.contentCornersMm();
  g.surface_valid = true;
  for (int i = 0; i < 4; ++i) {
    const auto p = g.camera.project(TexturedPlane::toWorld(g.plane_to_world, mm[i]));
    if (!p) {
      g.surface_valid = false;
      break;
    }
    g.surface_cam[i] = *p;
  }
  return g;
}

std::optional<Quad> projectorToCamera(const FrameGeometry& g, const Quad& projector_px) {
  return throughPlane(g, g.projector, g.camera, projector_px);
}

std::optional<Quad> cameraToProjector(const FrameGeometry& g, const Quad& camera_px) {
  return throughPlane(g, g.camera, g.projector, camera_px);
}

}  // namespace stickies::rig
