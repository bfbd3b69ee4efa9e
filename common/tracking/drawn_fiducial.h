#pragma once
// Where the fiducial is in a camera frame, from where the projector drew it
// in that frame.
//
// The fiducial is light on the sheet's plane, so a camera->projector
// homography H_pc of that plane maps the corners drawn in a frame (the
// frame's projector_corners, projector px) to where the camera sees them:
// expected = H_pc^-1(drawn). The plane moving within itself leaves H_pc as
// it was; tilt and depth change it slowly. So when the fiducial is drawn
// somewhere new (a controller that was stalled re-places it onto the sheet
// in one step), its new camera pose is known before any tracking, and when
// the controller or the projector stalls while the sheet moves on, a
// fiducial tracked where it was drawn is explained by the command, not by a
// lost tracker.
//
// H_pc comes from the templates (the initialisation's, or the one a
// re-acquisition placed the fiducial with) and then from every frame whose
// fiducial was trusted (tracked, and agreeing with the surface: a wrong
// fiducial lock never teaches it). Corners in camera px unless stated.
// Pure code: no clock, no LCM.
#include <optional>

#include "geometry/homography.h"
#include "geometry/quad.h"

namespace stickies {

class DrawnFiducial {
 public:
  /// A start moves with the drawn corners only when they moved more than
  /// this (camera px, max over corners) since the last tracked frame: the
  /// controller's per-frame steps follow the sheet and ESM from the last
  /// pose handles them, so the loop's per-frame behaviour stays as it was.
  static constexpr double kJumpPx = 4.0;
  /// A fiducial tracked this close (camera px, corner RMS) to where it was
  /// drawn is where the projector put it (tracking noise is ~0.1 px; a
  /// fiducial lock elsewhere is tens of px off).
  static constexpr double kAsDrawnPx = 3.0;

  /// Forgets H_pc (new templates without a usable one).
  void reset() { h_pc_.reset(); }
  /// H_pc (camera -> projector) of new templates; ignored when unusable.
  void setHomography(const Mat3& h_pc);
  /// A trusted fiducial: tracked at `cam`, drawn at `drawn` (projector px) in that frame.
  void trusted(const Quad& cam, const Quad& drawn);

  bool known() const { return h_pc_.has_value(); }
  /// Where a fiducial drawn at `drawn` is seen; nullopt without H_pc or
  /// when the result is not a usable quad.
  std::optional<Quad> expected(const Quad& drawn) const;
  /// The pose to start tracking a frame drawn at `drawn` from, given the
  /// last tracked pose `last` of a frame drawn at `last_drawn`: when the
  /// drawn corners moved by more than kJumpPx as the camera sees them, `last`
  /// moved by that much (corner by corner: an error in H_pc cancels); else
  /// `last`. Without H_pc, `last_drawn` or corners that give a pose: `last`.
  Quad start(const Quad& drawn, const Quad& last, const std::optional<Quad>& last_drawn) const;
  /// True when `tracked` lies within `tolerance_px` (corner RMS) of where
  /// `drawn` is expected: the fiducial is where the projector put it.
  bool asDrawn(const Quad& tracked, const Quad& drawn, double tolerance_px) const;

 private:
  std::optional<Mat3> h_pc_;
};

}  // namespace stickies
