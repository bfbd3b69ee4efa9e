#pragma once
// The sheet's motion across the four init captures, so that templates made
// while it moves describe the sheet points under the marker (docs/tracking.md,
// "Initialisation under motion").
//
// The captures are WHITE (t0), BLACK (t1), ARUCO (t2), ARUCO_INV (t3), one
// frame apart. The marker corners C come from ARUCO / ARUCO_INV, so the
// placement is the sheet points under C at t2; but I+ and I- are sampled from
// WHITE and BLACK, when a moving sheet had other points there. Tracked with
// those templates the loop locks, with a low residual, a few pixels off the
// placement: a wrong lock nothing later in the loop can see. So:
//   1. The sheet is seen in ARUCO where the marker is lit (ARUCO above
//      ARUCO_INV by min_contrast, eroded by erosion_px so that no cell edge
//      is in a gradient), and in ARUCO_INV where the inverse is lit.
//   2. Each of the two is found in WHITE: an integer search of +-search_px
//      (normalised correlation over the lit pixels, cv::matchTemplate), then
//      Gauss-Newton over those pixels in a rigid motion (shift and rotation
//      about the marker's centre) with a uniform gain. A homography is not
//      fitted: the lit cells are too small a region to fix its perspective
//      terms, which moved a still sheet's extrapolated corners by 0.45 px.
//      H2 maps ARUCO px to WHITE px, H3 ARUCO_INV px to WHITE px.
//   3. Trusted when both converged and their motions agree with a constant
//      velocity (WHITE -> ARUCO_INV moves 3/2 of WHITE -> ARUCO, corner RMS
//      within max_inconsistency_px). Then I+ is sampled from WHITE over
//      H2(C) and I- from BLACK halfway between C and H2(C) (t1 is halfway
//      between t0 and t2).
//   A sheet that did not move (H2(C) within still_px of C) keeps C for both.
//   Anything else is a result the caller rejects (a failed init attempt),
//   never templates with an unknown bias.
// Pure code: no LCM, no clock. Camera px throughout.
#include <string_view>

#include <opencv2/core.hpp>

#include "geometry/homography.h"
#include "geometry/quad.h"

namespace stickies {

struct InitMotionConfig {
  bool enabled = true;              ///< false: templates over C, as if the sheet were still
  double min_contrast = 8.0;        ///< lit minus unlit (8-bit DN) for a pixel to show the sheet
  int erosion_px = 2;               ///< of the lit mask, camera px
  int search_px = 24;               ///< integer search radius, camera px (4 Hz circle: ~6 px per frame)
  int iterations = 30;              ///< Gauss-Newton iterations of the refinement
  int min_pixels = 200;             ///< lit pixels needed in each of ARUCO and ARUCO_INV
  double min_correlation = 0.6;     ///< of the best integer shift (normalised, zero mean)
  double max_inconsistency_px = 1.5;///< corner RMS between H3(C) and the constant-velocity prediction
  double still_px = 0.15;           ///< corner RMS below which the sheet counts as still
};

enum class InitMotionFailure : uint8_t { kNone, kBadInput, kFewPixels, kNoMatch, kDiverged, kInconsistent };
std::string_view toString(InitMotionFailure f);

struct InitMotion {
  InitMotionFailure failure = InitMotionFailure::kBadInput;
  Quad white_corners{};       ///< where the sheet points under C at t2 were in WHITE (sample I+ here)
  Quad black_corners{};       ///< the same in BLACK (sample I- here)
  double motion_px = 0.0;     ///< corner RMS, C to white_corners (two frames of motion)
  double inconsistency_px = 0.0;
  double correlation = 0.0;   ///< the lower of the two integer searches' peaks
  bool still = false;         ///< motion_px below still_px: white_corners = black_corners = C
  Mat3 aruco_to_white = Mat3::Identity();      ///< H2: ARUCO px -> WHITE px (the sheet's points)
  Mat3 aruco_inv_to_white = Mat3::Identity();  ///< H3: ARUCO_INV px -> WHITE px
  /// ARUCO_INV px -> BLACK px (two of H3's three frames, for a rigid motion).
  Mat3 arucoInvToBlack() const { return Mat3::Identity() + (2.0 / 3.0) * (aruco_inv_to_white - Mat3::Identity()); }
  bool ok() const { return failure == InitMotionFailure::kNone; }
};

/// `white`, `black`, `aruco`, `aruco_inv`: CV_8UC1 of one size; `marker`:
/// the marker corners found in ARUCO / ARUCO_INV.
InitMotion measureInitMotion(const cv::Mat& white, const cv::Mat& black, const cv::Mat& aruco,
                             const cv::Mat& aruco_inv, const Quad& marker, const InitMotionConfig& cfg = {});

}  // namespace stickies
