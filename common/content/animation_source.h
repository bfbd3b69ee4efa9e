#pragma once
// A generated animation (no file needed): a turning colour wheel, a ball
// on a Lissajous path, a frame clock and a border, so that motion, colour
// and the content's edges are all easy to judge in the observer view.
#include <vector>

#include "content/content_source.h"

namespace stickies::content {

class AnimationSource : public ContentSource {
 public:
  /// `period_s`: the wheel turns once and the ball closes its path in this time.
  explicit AnimationSource(cv::Size size, double period_s = 2.0);
  cv::Size size() const override { return frame_.size(); }
  const cv::Mat& frameAt(double t_s) override;
  std::string describe() const override { return "animation (colour wheel, ball, clock)"; }

 private:
  double period_s_;
  cv::Mat frame_;
  std::vector<cv::Point> fan_;  ///< one wheel sector's outline
};

}  // namespace stickies::content
