#pragma once
// What a person sees of the projector in colour: the time average of one
// period of the binary frame sequence (bitplane_sequence.h) for a content
// frame, warped by the content homography, plus the fiducial slots' light
// (F and ~F averaged, white light) and the annotations. Three planes
// (B, G, R), CV_8UC1 of the projector's size, 255 = the light source on in
// every binary frame: the same unit rig::Renderer takes as a pattern, so
// rig_sim renders each plane as one colour channel of the observer view.
#include <array>

#include <opencv2/core.hpp>

#include "content/annotation_overlay.h"
#include "content/bitplane_sequence.h"
#include "geometry/homography.h"
#include "geometry/quad.h"
#include "tracking/fiducial_pattern.h"

namespace stickies::content {

/// Contrast settings (config projector.content.*_level): scale the light of
/// the content frames / the fiducial slots. Less fiducial light is more
/// content contrast (the fiducial quad's grey veil is dimmer) and less
/// signal for the camera (the paper's trade-off, section 4.3).
struct ContrastSettings {
  double content_level = 1.0;
  double fiducial_level = 1.0;
};

class ObserverPicture {
 public:
  /// Allocates every buffer for `projector` px.
  ObserverPicture(cv::Size projector, BitplaneSequence sequence, FiducialLayout layout, ContrastSettings contrast = {});

  /// Tracking: `content_bgr` (CV_8UC3, any size) through `content_h` (content
  /// unit square -> projector px), the fiducial averaged at `fiducial`
  /// (projector px), then `overlay` at `surface_texels` (skipped when empty
  /// or `surface_texels` is null). No allocation after the first call for a
  /// given content size. `content_visible` false: the fiducial alone (a
  /// TRACK with its content hidden), no content and no overlay.
  const std::array<cv::Mat, 3>& track(const cv::Mat& content_bgr, const Mat3& content_h, const Quad& fiducial,
                                      const AnnotationOverlay* overlay = nullptr, const Quad* surface_texels = nullptr,
                                      bool content_visible = true);
  /// Every plane at `light` (0..1 of the light on in every frame): init / blank.
  const std::array<cv::Mat, 3>& uniform(double light);

  const BitplaneSequence& sequence() const { return seq_; }
  const ContrastSettings& contrast() const { return contrast_; }

 private:
  cv::Size size_;
  BitplaneSequence seq_;
  FiducialLayout layout_;
  ContrastSettings contrast_;
  cv::Mat lut_;                    ///< 1 x 256 CV_8UC3: content value -> averaged light per channel
  cv::Mat content_avg_, warped_;   ///< content size / projector size, CV_8UC3
  cv::Mat f_, nf_, fid_;           ///< F, ~F, their weighted average
  std::array<cv::Mat, 3> planes_;
};

}  // namespace stickies::content
