#include "tracking/fiducial_pattern.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "geometry/homography.h"

namespace stickies {

FiducialLayout::FiducialLayout() : lines_{0.0, 1.0 / 6.0, 0.5, 5.0 / 6.0, 1.0} {}

FiducialLayout::FiducialLayout(std::vector<double> lines) : lines_(std::move(lines)) {
  if (lines_.size() < 3) throw std::invalid_argument("fiducial layout needs at least 3 grid lines");
  for (size_t i = 0; i < lines_.size(); ++i) {
    if (!std::isfinite(lines_[i])) throw std::invalid_argument("fiducial layout: grid line is not finite");
    if (i > 0 && !(lines_[i] > lines_[i - 1]))
      throw std::invalid_argument("fiducial layout: grid lines must be strictly ascending");
  }
}

int FiducialLayout::cellIndex(double x) const {
  if (!(x >= lines_.front() && x < lines_.back())) return -1;
  const auto it = std::upper_bound(lines_.begin(), lines_.end(), x);
  return static_cast<int>(it - lines_.begin()) - 1;
}

bool FiducialLayout::lit(double s, double t, Polarity p) const {
  const int i = cellIndex(s), j = cellIndex(t);
  if (i < 0 || j < 0) return false;
  const bool even = ((i + j) % 2) == 0;
  return p == Polarity::kF ? even : !even;
}

bool FiducialLayout::litEroded(double s, double t, Polarity p, double es, double et) const {
  const int i = cellIndex(s), j = cellIndex(t);
  if (i < 0 || j < 0) return false;
  const bool even = ((i + j) % 2) == 0;
  if ((p == Polarity::kF) != even) return false;
  return s - lines_[i] >= es && lines_[i + 1] - s >= es && t - lines_[j] >= et && lines_[j + 1] - t >= et;
}

void FiducialLayout::renderInto(cv::Mat& out, const Quad& corners, Polarity p) const {
  CV_Assert(out.type() == CV_8UC1);
  const auto H = homographyFrom4(corners, unitSquare());  // projector px -> (s, t)
  if (!H) return;
  // Only the bounding box of the pattern's extent is visited.
  const auto Hinv = homographyFrom4(unitSquare(), corners);
  const Quad extent = applyH(*Hinv, rectQuad(lines_.front(), lines_.front(), lines_.back() - lines_.front(),
                                             lines_.back() - lines_.front()));
  const PixelBox box = pixelBox(extent, out.cols, out.rows);
  const int ix0 = box.x0, iy0 = box.y0, ix1 = box.x1, iy1 = box.y1;
  for (int y = iy0; y <= iy1; ++y) {
    uint8_t* row = out.ptr<uint8_t>(y);
    for (int x = ix0; x <= ix1; ++x) {
      const Vec2 st = applyH(*H, Vec2(x, y));
      const int i = cellIndex(st.x()), j = cellIndex(st.y());
      if (i < 0 || j < 0) continue;
      const bool even = ((i + j) % 2) == 0;
      row[x] = ((p == Polarity::kF) == even) ? 255 : 0;
    }
  }
}

cv::Mat FiducialLayout::makeTemplate(int n, Polarity p, float lit_value, float unlit_value, double blur_sigma) const {
  constexpr int kSuper = 4;
  cv::Mat out(n, n, CV_32FC1);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      int count = 0;
      for (int sy = 0; sy < kSuper; ++sy)
        for (int sx = 0; sx < kSuper; ++sx) {
          const double s = (x + (sx + 0.5) / kSuper) / n;
          const double t = (y + (sy + 0.5) / kSuper) / n;
          count += lit(s, t, p) ? 1 : 0;
        }
      const float a = static_cast<float>(count) / (kSuper * kSuper);
      out.at<float>(y, x) = a * lit_value + (1.0f - a) * unlit_value;
    }
  if (blur_sigma > 0.0) cv::GaussianBlur(out, out, cv::Size(0, 0), blur_sigma, blur_sigma, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace stickies
