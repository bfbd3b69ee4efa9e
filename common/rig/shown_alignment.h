#pragma once
// The true alignment as a person sees it. The camera samples the projector
// once per camera frame (the fiducial slot), but the projector shows each
// command at every binary frame (binary_per_camera per camera frame) until
// the next one takes effect, while the sheet keeps moving; a viewer sees the
// error over that whole display interval, not only at the exposure.
//
// Per binary frame b (time frame + k / binary_per_camera, in camera frames):
//   e(b) = cornerRms(projected fiducial corners of the command shown at b,
//                    true surface corners at b's sheet pose)
// the same quantity as truth_t.alignment_rms_px, which is e at the
// exposures (k = 0). Each binary frame is attributed to the command shown
// then; when another command takes over, the finished command's display
// interval is reported: RMS and max of e over its binary frames.
#include <cstdint>
#include <optional>
#include <vector>

#include "geometry/quad.h"
#include "rig/projector_timeline.h"
#include "rig/scene.h"

namespace stickies::rig {

struct SurfaceTruth {
  Quad corners{};
  bool valid = false;
};

/// True surface corners in the camera at `g`: the sheet points at
/// `anchor_texel` (texels of the initialisation in use) where the plane is
/// visible, else the content rectangle's corners. null: no anchor yet.
SurfaceTruth trueSurfaceCorners(const FrameGeometry& g, const Quad* anchor_texel);

/// The ground truth at an exposure of `st` at `g` (truth_t): the true
/// surface corners, the true projected fiducial corners and the RMS between
/// them, camera px.
struct ExposureTruth {
  SurfaceTruth surface;
  std::optional<Quad> fiducial;    ///< nullopt: not TRACK, or a corner misses the sheet's plane / is not finite
  double alignment_rms_px = -1.0;  ///< -1 unless the surface and the fiducial are both valid
};
/// Unlike trueAlignmentPx, a TRACK with its content hidden is measured too
/// (the fiducial is still shown).
ExposureTruth exposureTruth(const FrameGeometry& g, const ShownState& st, const Quad* anchor_texel);

/// The true alignment error of `st` at `g`, camera px (RMS over the four
/// corners); -1 when `st` is not TRACK with its content shown, or the fiducial or surface corners
/// are not valid.
double trueAlignmentPx(const FrameGeometry& g, const ShownState& st, const Quad* anchor_texel);

/// One command's display interval.
struct ShownInterval {
  int64_t cmd_seq = -1;   ///< ShownState::cmd_seq of the command shown
  int32_t binary_frames = 0;
  double rms_px = -1.0;   ///< RMS of e over the interval; -1 unless e was measurable at every binary frame
  double max_px = -1.0;   ///< max of e over the interval; -1 likewise
};

class ShownAlignment {
 public:
  /// The sheet pose at camera-frame time x is scene.at(max(0, x / camera_fps - hold_s)), as for the exposures.
  ShownAlignment(int binary_per_camera, double camera_fps, double hold_s);

  /// The display between the exposures of `frame` and `frame + 1`: binary
  /// frames frame + k / binary_per_camera, k = 0 .. binary_per_camera - 1.
  /// Call for consecutive frames, before timeline.at(frame + 1) (it advances
  /// the timeline to those times). Appends the display intervals that ended
  /// in it (at most binary_per_camera) to `ended`; no allocation once
  /// `ended` has that capacity.
  void measure(int64_t frame, const Scene& scene, ProjectorTimeline& timeline, const Quad* anchor_texel,
               std::vector<ShownInterval>& ended);

  /// e of each binary frame of the last measure() (-1: not measurable).
  const std::vector<double>& binaryErrors() const { return errors_; }
  int binaryPerCamera() const { return per_camera_; }

 private:
  void close(std::vector<ShownInterval>& ended);

  int per_camera_;
  double fps_, hold_s_;
  std::vector<double> errors_;
  bool open_ = false;         ///< an interval is being accumulated
  int64_t cur_seq_ = -1;
  int32_t cur_frames_ = 0;
  bool cur_all_measured_ = true;
  double cur_sum_sq_ = 0.0, cur_max_ = 0.0;
};

}  // namespace stickies::rig
