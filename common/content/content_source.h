#pragma once
// What the projector maps onto the surface over time (the "sticky"): an
// image, a looped video file, a generated animation, an audio spectrum.
// Pure library code (no LCM, no window): the projector service's window
// backend and rig_sim's observer view take the same sources from the same
// config (content_config.h), so what the observer sees is what the
// projector would show.
//
// Every source renders BGR (CV_8UC3) frames of a fixed size chosen at
// construction. frameAt() is a pure function of the content time (same t,
// same picture: lock-step runs stay deterministic) and allocates nothing
// after the first call.
#include <string>

#include <opencv2/core.hpp>

namespace stickies::content {

class ContentSource {
 public:
  virtual ~ContentSource() = default;
  /// The frame size every frameAt() returns.
  virtual cv::Size size() const = 0;
  /// The content at content time `t_s` (seconds since the content started;
  /// sources loop where they have an end). CV_8UC3, size(); valid until the
  /// next call on this source.
  virtual const cv::Mat& frameAt(double t_s) = 0;
  /// One line for logs: kind and file.
  virtual std::string describe() const = 0;
};

}  // namespace stickies::content
