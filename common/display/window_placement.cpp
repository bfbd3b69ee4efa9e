#include "display/window_placement.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace stickies::display {

Placement fitPlacement(cv::Size projector, cv::Size window, double max_scale) {
  Placement p;
  p.projector = projector;
  p.scale = std::min(static_cast<double>(window.width) / projector.width,
                     static_cast<double>(window.height) / projector.height);
  if (max_scale > 0) p.scale = std::min(p.scale, max_scale);
  const int w = std::clamp(static_cast<int>(std::lround(projector.width * p.scale)), 1, window.width);
  const int h = std::clamp(static_cast<int>(std::lround(projector.height * p.scale)), 1, window.height);
  p.rect = cv::Rect((window.width - w) / 2, (window.height - h) / 2, w, h);
  return p;
}

Vec2 toWindow(const Placement& p, const Vec2& q) {
  // Pixel edges map to pixel edges: the projector's [-0.5, W - 0.5] spans
  // the window's [x0 - 0.5, x0 + w - 0.5] (the rounded size, as resize does).
  const double sx = static_cast<double>(p.rect.width) / p.projector.width;
  const double sy = static_cast<double>(p.rect.height) / p.projector.height;
  return Vec2(p.rect.x + (q.x() + 0.5) * sx - 0.5, p.rect.y + (q.y() + 0.5) * sy - 0.5);
}

Quad toWindow(const Placement& p, const Quad& q) {
  Quad out;
  for (int i = 0; i < 4; ++i) out[i] = toWindow(p, q[i]);
  return out;
}

void placeInto(const cv::Mat& projector8u, const Placement& p, cv::Size window, cv::Mat& window8u) {
  CV_Assert(projector8u.type() == CV_8UC1);
  if (window8u.type() != CV_8UC1 || window8u.size() != window) window8u.create(window, CV_8UC1);
  window8u.setTo(0);
  cv::Mat roi = window8u(p.rect & cv::Rect(0, 0, window.width, window.height));
  if (roi.size() == projector8u.size()) {
    projector8u.copyTo(roi);
  } else {
    cv::resize(projector8u, roi, roi.size(), 0, 0, cv::INTER_NEAREST_EXACT);
  }
}

}  // namespace stickies::display
