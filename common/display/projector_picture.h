#pragma once
// The picture a projector shows for the state in effect (rig::ShownState):
// the content warped by the content homography, F / ~F at the fiducial
// corners, the init frames at the init rectangle, black when blank. Pure
// drawing (no windowing, no LCM), shared by the window projector and the
// tests that check its screenshots.
//
// All images are CV_8UC1 of the projector's size, 0..255 = how lit a pixel
// is. The patterns come from rig/patterns.h and rig/content.h; this only
// decides which one a state and a pattern kind mean.
#include <opencv2/core.hpp>

#include "rig/patterns.h"
#include "rig/projector_timeline.h"
#include "tracking/aruco_marker.h"
#include "tracking/fiducial_pattern.h"

namespace stickies::display {

/// How the patterns look: the same settings the trackers and rig_sim use.
struct PictureStyle {
  FiducialLayout layout;  ///< F / ~F grid (tracking.surface.fiducial_layout)
  ArucoSpec marker;       ///< init marker (tracking.init)
  /// Share of the binary frames that show content (1 - 1/binary_per_camera);
  /// used only by drawAverage.
  double content_share = 5.0 / 6.0;
};

/// What to draw for an exposure's pattern (rig::patternAt): BLANK (and the
/// observer view, never a projector image) draw black.
rig::PatternKind patternKindOf(FramePattern pattern);

class PictureRenderer {
 public:
  /// `content8u`: the sticky's content (CV_8UC1, any size). Throws
  /// std::invalid_argument for an empty content or a projector under 16 x 16.
  PictureRenderer(cv::Size projector_size, cv::Mat content8u, PictureStyle style = {});

  /// The projector image of pattern `k` in state `s`: kContent is the content
  /// warped by s.content_h in kTrack (black otherwise), kF / kNotF the fiducial
  /// at s.fiducial, kAruco / kArucoInv the marker at s.init_rect, kWhite the
  /// whole image lit, kBlack nothing. The result stays valid until the next call.
  const cv::Mat& draw(rig::PatternKind k, const rig::ShownState& s);

  /// What a person sees from a real DMD (the binary frames averaged): in
  /// kTrack rig::composeObserverPattern (content plus a half-lit fiducial
  /// quad in the fiducial share); in kInit the mean of the four init frames
  /// in the fiducial share; black when blank.
  const cv::Mat& drawAverage(const rig::ShownState& s);

  cv::Size projectorSize() const { return size_; }

  /// Replaces the content (a frame of a moving content source,
  /// common/content): CV_8UC1, any size; copied, no allocation when the
  /// size does not change.
  void setContent(const cv::Mat& content8u);

 private:
  cv::Size size_;
  cv::Mat content_;
  PictureStyle style_;
  cv::Mat out_, scratch_, acc_;
};

}  // namespace stickies::display
