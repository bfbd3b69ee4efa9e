#include "rig/shown_alignment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geometry/homography.h"

namespace stickies::rig {

SurfaceTruth trueSurfaceCorners(const FrameGeometry& g, const Quad* anchor_texel) {
  SurfaceTruth s{g.surface_cam, g.surface_valid};
  if (anchor_texel && g.homographies.plane_visible) {
    const Mat3 texel_to_cam = g.homographies.cam_to_texel.inverse();
    for (int i = 0; i < 4; ++i) s.corners[i] = applyH(texel_to_cam, (*anchor_texel)[i]);
    s.valid = allFinite(s.corners);
  }
  return s;
}

ExposureTruth exposureTruth(const FrameGeometry& g, const ShownState& st, const Quad* anchor_texel) {
  ExposureTruth e;
  e.surface = trueSurfaceCorners(g, anchor_texel);
  if (st.mode == ProjectorMode::kTrack) e.fiducial = projectorToCamera(g, st.fiducial);
  if (e.fiducial && !allFinite(*e.fiducial)) e.fiducial.reset();
  if (e.fiducial && e.surface.valid) e.alignment_rms_px = cornerRms(*e.fiducial, e.surface.corners);
  return e;
}

double trueAlignmentPx(const FrameGeometry& g, const ShownState& st, const Quad* anchor_texel) {
  if (st.mode != ProjectorMode::kTrack || st.content_hidden) return -1.0;  // no content shown
  return exposureTruth(g, st, anchor_texel).alignment_rms_px;
}

ShownAlignment::ShownAlignment(int binary_per_camera, double camera_fps, double hold_s)
    : per_camera_(binary_per_camera), fps_(camera_fps), hold_s_(hold_s), errors_(static_cast<size_t>(std::max(1, binary_per_camera)), -1.0) {
  if (binary_per_camera < 1) throw std::invalid_argument("binary_per_camera must be >= 1");
  if (!(camera_fps > 0.0) || !std::isfinite(camera_fps)) throw std::invalid_argument("camera_fps must be > 0");
}

void ShownAlignment::close(std::vector<ShownInterval>& ended) {
  if (!open_) return;
  ShownInterval iv;
  iv.cmd_seq = cur_seq_;
  iv.binary_frames = cur_frames_;
  if (cur_all_measured_ && cur_frames_ > 0) {
    iv.rms_px = std::sqrt(cur_sum_sq_ / cur_frames_);
    iv.max_px = cur_max_;
  }
  ended.push_back(iv);
  open_ = false;
}

void ShownAlignment::measure(int64_t frame, const Scene& scene, ProjectorTimeline& timeline, const Quad* anchor_texel,
                             std::vector<ShownInterval>& ended) {
  for (int k = 0; k < per_camera_; ++k) {
    // frame + k / B in camera frames: k = 0 is the exposure of `frame` itself.
    const double x = static_cast<double>(frame) + static_cast<double>(k) / per_camera_;
    const ShownState& st = timeline.atTime(x);
    const FrameGeometry g = scene.at(std::max(0.0, x / fps_ - hold_s_));
    const double e = trueAlignmentPx(g, st, anchor_texel);
    errors_[static_cast<size_t>(k)] = e;
    if (open_ && st.cmd_seq != cur_seq_) close(ended);
    if (!open_) {
      open_ = true;
      cur_seq_ = st.cmd_seq;
      cur_frames_ = 0;
      cur_all_measured_ = true;
      cur_sum_sq_ = cur_max_ = 0.0;
    }
    ++cur_frames_;
    if (e < 0) {
      cur_all_measured_ = false;
    } else {
      cur_sum_sq_ += e * e;
      cur_max_ = std::max(cur_max_, e);
    }
  }
}

}  // namespace stickies::rig
