#pragma once
// What the controller's tests feed it: the projector image and init
// rectangle, the templates that start tracking, and tracked fiducial frames
// with exact geometry. The camera sees the projector shifted by
// (kShiftX, kShiftY), so H_pc is a translation and the goal is the surface
// shifted back.
#include <cstring>
#include <string>

#include "control/corner_controller.h"
#include "geometry/quad.h"
#include "stickies/fiducial_t.hpp"
#include "stickies/templates_t.hpp"

namespace stickies::controller::test {

inline constexpr double kRect[4][2] = {{312, 184}, {712, 184}, {712, 584}, {312, 584}};  ///< projector px
inline constexpr double kShiftX = -100, kShiftY = -50;                                  ///< projector -> camera px

/// The 1024 x 768 projector image a command must stay inside.
inline QuadLimits projectorLimits() {
  QuadLimits l;
  l.image_width = 1024;
  l.image_height = 768;
  l.min_area = 100;
  return l;
}

inline control::ControllerConfig configOf(const std::string& type) {
  control::ControllerConfig c;
  c.type = type;
  return c;
}

/// Templates 1 from frame 0 at kRect (the start-up init).
inline templates_t startTemplates() {
  templates_t t{};
  t.id = 1;
  t.seq = 0;
  t.request_id = -1;
  std::memcpy(t.projector_rect, kRect, sizeof kRect);
  return t;
}

/// Frame `seq`, tracked: the fiducial drawn at kRect moved by `drawn_dx`
/// (projector px, x), the sheet at kRect moved by `sheet_dx`; the goal is
/// then kRect moved by sheet_dx, and drawn_dx - sheet_dx the misalignment
/// measured at this exposure.
inline fiducial_t trackedFrame(int64_t seq, double drawn_dx = 0, double sheet_dx = 0) {
  fiducial_t f{};
  f.seq = seq;
  f.templates_id = 1;
  f.status = fiducial_t::STATUS_TRACKED;
  f.tracking_state = fiducial_t::TRACKING_OK;
  for (int i = 0; i < 4; ++i) {
    f.projector_corners[i][0] = kRect[i][0] + drawn_dx;
    f.projector_corners[i][1] = kRect[i][1];
    f.corners[i][0] = f.projector_corners[i][0] + kShiftX;
    f.corners[i][1] = f.projector_corners[i][1] + kShiftY;
    f.surface_corners[i][0] = kRect[i][0] + sheet_dx + kShiftX;
    f.surface_corners[i][1] = kRect[i][1] + kShiftY;
  }
  return f;
}

}  // namespace stickies::controller::test
