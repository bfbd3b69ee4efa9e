#pragma once
// The virtual world at one instant: where the sheet and the camera are, the
// two homographies the renderer needs, and the ground truth the evaluation
// compares the trackers with.
#include <optional>

#include "geometry/quad.h"
#include "rig/camera_model.h"
#include "rig/plane.h"
#include "rig/pose.h"
#include "rig/trajectory.h"

namespace stickies::rig {

struct FrameGeometry {
  double t_s = 0.0;
  PinholeModel camera;              ///< camera pose at t_s
  PinholeModel projector;           ///< the projector does not move
  RigidTransform plane_to_world;    ///< sheet pose at t_s
  PlaneHomographies homographies;   ///< camera px -> texel / projector px
  /// True surface corners: the content rectangle's corners (TL, TR, BR, BL)
  /// projected into the camera, px. Valid when all four are in front of the
  /// camera (they may lie outside the image).
  Quad surface_cam{};
  bool surface_valid = false;
};

class Scene {
 public:
  /// `plane_rest_to_world`: the sheet's pose at rest; `camera_rest`: the
  /// camera's intrinsics and rest extrinsics. Motions are offsets from rest
  /// (trajectory.h), the camera's about its own centre.
  Scene(TexturedPlane plane, const RigidTransform& plane_rest_to_world, const PinholeModel& camera_rest,
        const PinholeModel& projector, Trajectory plane_motion = {}, Trajectory camera_motion = {});

  FrameGeometry at(double t_s) const;

  const TexturedPlane& plane() const { return plane_; }
  const PinholeModel& cameraRest() const { return camera_rest_; }
  const PinholeModel& projector() const { return projector_; }
  const RigidTransform& planeRest() const { return plane_rest_; }
  const Trajectory& planeMotion() const { return plane_motion_; }
  const Trajectory& cameraMotion() const { return camera_motion_; }

 private:
  TexturedPlane plane_;
  RigidTransform plane_rest_;
  PinholeModel camera_rest_, projector_;
  Trajectory plane_motion_, camera_motion_;
};

/// Where projector pixels land in the camera, through the sheet: the true
/// projected fiducial corners for fiducial corners given in projector pixels.
/// nullopt when a corner's ray misses the sheet's plane in front of the
/// projector, lands behind the camera, or the projector lights the other face.
/// (The corners may lie off the sheet or outside the image: the plane is
/// extended, as the controller's H_pc is.)
std::optional<Quad> projectorToCamera(const FrameGeometry& g, const Quad& projector_px);

/// The inverse: the projector pixels whose light lands at the given camera
/// pixels on the sheet's plane. nullopt under the same conditions.
std::optional<Quad> cameraToProjector(const FrameGeometry& g, const Quad& camera_px);

}  // namespace stickies::rig
