#pragma once
// The projector image of the exposed binary frame, redrawn every camera
// frame for rig_sim's camera path. Same pixels as patterns.h (makeBlack,
// makeWhite, makeFiducial, makeAruco: tested equal byte for byte), but
// cheaper, because it runs at the camera rate (400-1000 Hz):
// - only the area the previous pattern lit is cleared (a fiducial covers
//   ~10 % of the 1024x768 image; a full clear is 768 KiB of stores);
// - the fiducial is drawn in spans: along a projector row the pattern's
//   (s, t) coordinates are monotone (a homography without a pole between the
//   row's ends), so the cells change only where s or t crosses a grid line,
//   and those columns are solved for directly. Only the pixels next to a
//   crossing are classified one by one, with the same arithmetic as
//   FiducialLayout::renderInto, so the result does not depend on rounding.
//   Rows where the denominator changes sign fall back to per-pixel
//   classification.
#include <opencv2/core.hpp>

#include "geometry/homography.h"
#include "geometry/quad.h"
#include "tracking/aruco_marker.h"
#include "tracking/fiducial_pattern.h"

namespace stickies::rig {

class PatternCanvas {
 public:
  /// Allocates and clears the projector image (CV_8UC1, `projector_size`).
  explicit PatternCanvas(cv::Size projector_size);

  void black();
  void white();
  /// F or ~F over `corners_px` (TL, TR, BR, BL), black elsewhere.
  void fiducial(const Quad& corners_px, Polarity polarity, const FiducialLayout& layout);
  /// The ArUco marker (or its inverse), black elsewhere; false as makeAruco.
  bool aruco(const Quad& corners_px, const ArucoSpec& spec, bool inverted);

  const cv::Mat& image() const { return image_; }

 private:
  void clear();  ///< zero what the last pattern may have written

  cv::Mat image_;
  PixelBox dirty_;  ///< pixels that may be non-zero; empty = all zero
};

/// The fiducial's pixels in one projector row, [x0, x1] (in the image), as
/// FiducialLayout::renderInto classifies them: 255 lit, 0 elsewhere.
/// `to_pattern`: projector px -> (s, t). Exposed for the tests.
void fiducialRow(const Mat3& to_pattern, const FiducialLayout& layout, Polarity polarity, int y, int x0, int x1,
                 uint8_t* row);

}  // namespace stickies::rig
