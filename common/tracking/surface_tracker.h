#pragma once
// Surface (texture) tracking under projected fiducial light.
//
// ESM on the I+ template, with two changes from plain ESM that make it work
// while F or ~F is lit on the texture:
//  - pixel selection: only template pixels inside the *eroded lit cells* of
//    the fiducial take part, the fiducial placed where it was found in the
//    previous frame and drawn with the current frame's polarity. With small
//    inter-frame motion those pixels are lit now as they were in I+.
//  - uniform gain: each iteration scales the warped pixels so that their mean
//    equals the template's mean over the same pixels (I+ at those pixels).
// The baseline of the evaluation is the same ESM with all pixels and no gain
// (pixel_selection = false, gain = false).
#include "tracking/esm.h"
#include "tracking/fiducial_pattern.h"
#include "tracking/frame_roi.h"
#include "tracking/templates.h"

namespace stickies {

struct SurfaceTrackerConfig {
  int iterations = 8;           ///< ESM iterations per frame (paper: 8 at run time, 15 in the evaluation)
  bool pixel_selection = true;  ///< eroded lit cells only (false: all template pixels)
  bool gain = true;             ///< uniform gain (false: raw intensities)
  double erosion_px = 4.0;      ///< erosion of the lit cells, template px; must exceed the mask misplacement
                                ///< (inter-frame motion): 1 px converged 5/30 seeded cases, 2 px 20/30, 3-6 px 29-30/30
  double stop_step_px = 1e-3;   ///< stop when the corners move less than this (camera px)
  int min_pixels = 64;          ///< fewer usable pixels: the frame is not tracked
  FiducialLayout layout;
};

class SurfaceTracker {
 public:
  explicit SurfaceTracker(SurfaceTrackerConfig cfg = {});

  /// Precomputes the template points (all pixels of I+ with gradients).
  /// False for invalid templates.
  bool setTemplates(const TrackingTemplates& templates);
  bool ready() const { return all_.count > 0; }

  /// Tracks from `surface_prev`; the pixel mask is the fiducial of polarity
  /// `p` placed at `fiducial_prev`. Both quads in camera px. Never throws;
  /// bad input gives status kInvalid and the start corners.
  esm::Result track(const FrameRoi& roi, Polarity p, const Quad& surface_prev, const Quad& fiducial_prev);

  /// NCC of the last call's warped pixels with the template over the pixels
  /// it used (tracking/lock_check.h); NaN when it did not track.
  double lastNcc() const { return ncc_; }
  /// Pixels selected in the last call (for tests and pictures).
  int selectedPixels() const { return selected_.count; }
  const esm::TemplatePoints& selected() const { return selected_; }
  const SurfaceTrackerConfig& config() const { return cfg_; }

 private:
  void select(Polarity p, const Mat3& surface_pose, const Mat3& fiducial_pose);
  SurfaceTrackerConfig cfg_;
  int n_ = 0;
  esm::TemplatePoints all_, selected_;
  esm::Scratch scratch_;
  std::vector<float> mask_;   ///< per template pixel, 1 = selected (SIMD kernel output)
  std::vector<float> lines_;  ///< the layout's grid lines in float
  double ncc_ = 0.0;
};

}  // namespace stickies
