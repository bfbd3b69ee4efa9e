#include "content/animation_source.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace stickies::content {
namespace {

cv::Scalar hueBgr(double hue01) {
  // HSV (h, 1, 1) -> BGR, h in [0, 1).
  const double h = 6.0 * (hue01 - std::floor(hue01));
  const int i = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double q = 255.0 * (1 - f), t = 255.0 * f;
  switch (i) {
    case 0: return {0, t, 255};
    case 1: return {0, 255, q};
    case 2: return {t, 255, 0};
    case 3: return {255, q, 0};
    case 4: return {255, 0, t};
    default: return {q, 0, 255};
  }
}

}  // namespace

AnimationSource::AnimationSource(cv::Size size, double period_s) : period_s_(period_s) {
  if (size.width < 16 || size.height < 16) throw std::invalid_argument("AnimationSource: size under 16 x 16");
  if (!(period_s > 0)) throw std::invalid_argument("AnimationSource: period_s must be > 0");
  frame_.create(size, CV_8UC3);
  fan_.reserve(16);  // frameAt allocates nothing
}

const cv::Mat& AnimationSource::frameAt(double t_s) {
  const int w = frame_.cols, h = frame_.rows, m = std::min(w, h);
  const double phase = std::max(0.0, t_s) / period_s_;
  const double a = 2.0 * M_PI * phase;
  frame_.setTo(cv::Scalar(40, 10, 10));
  const cv::Point c(w / 2, h / 2);
  const int r = m * 3 / 8;
  constexpr int kSectors = 12;
  for (int k = 0; k < kSectors; ++k) {
    const double a0 = a + 2.0 * M_PI * k / kSectors;
    fan_.clear();
    fan_.push_back(c);
    for (int s = 0; s <= 8; ++s) {
      const double ak = a0 + 2.0 * M_PI / kSectors * s / 8.0;
      fan_.emplace_back(c.x + cvRound(r * std::cos(ak)), c.y + cvRound(r * std::sin(ak)));
    }
    cv::fillConvexPoly(frame_, fan_, hueBgr(static_cast<double>(k) / kSectors), cv::LINE_AA);
  }
  cv::circle(frame_, c, r / 4, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA);
  // The ball: a 1:2 Lissajous path over the whole frame.
  const cv::Point ball(c.x + cvRound(0.40 * w * std::sin(a)), c.y + cvRound(0.40 * h * std::sin(2.0 * a)));
  cv::circle(frame_, ball, m / 14, cv::Scalar(0, 255, 255), cv::FILLED, cv::LINE_AA);
  const int t = std::max(2, m / 40);
  cv::rectangle(frame_, {0, 0}, {w - 1, h - 1}, cv::Scalar(255, 255, 255), t);
  char label[32];
  std::snprintf(label, sizeof label, "%.2f s", t_s);
  cv::putText(frame_, label, {2 * t, h - 3 * t}, cv::FONT_HERSHEY_SIMPLEX, m / 320.0, cv::Scalar(255, 255, 255),
              std::max(1, t / 2), cv::LINE_AA);
  return frame_;
}

}  // namespace stickies::content
