#include "tracking/frame_roi.h"

#include "tracking/sampler_kernels.h"

#include <algorithm>
#include <cmath>

namespace stickies {

FrameRoi::FrameRoi(int max_width, int max_height)
    : texels_(static_cast<size_t>(std::max(0, max_width)) * std::max(0, max_height), RoiTexel{0, 0, 0, 0}),
      max_width_(max_width),
      max_height_(max_height) {}

bool FrameRoi::buildFull(const cv::Mat& image) { return fill(image, 0, 0, image.cols, image.rows); }

bool FrameRoi::build(const cv::Mat& image, std::initializer_list<const Quad*> quads, int margin) {
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  for (const Quad* q : quads)
    for (const Vec2& p : *q) {
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
        width_ = 0;
        return false;
      }
      xmin = std::min(xmin, p.x());
      ymin = std::min(ymin, p.y());
      xmax = std::max(xmax, p.x());
      ymax = std::max(ymax, p.y());
    }
  if (xmin > xmax) {
    width_ = 0;
    return false;
  }
  const double lim = 1e6;  // keep the casts below defined for absurd corners
  const int x0 = static_cast<int>(std::floor(std::clamp(xmin, -lim, lim))) - margin;
  const int y0 = static_cast<int>(std::floor(std::clamp(ymin, -lim, lim))) - margin;
  const int x1 = static_cast<int>(std::ceil(std::clamp(xmax, -lim, lim))) + margin + 1;
  const int y1 = static_cast<int>(std::ceil(std::clamp(ymax, -lim, lim))) + margin + 1;
  return fill(image, x0, y0, x1, y1);
}

bool FrameRoi::fill(const cv::Mat& image, int x0, int y0, int x1, int y1) {
  width_ = 0;
  if (image.empty() || image.type() != CV_8UC1 || image.dims != 2) return false;
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image.cols);
  y1 = std::min(y1, image.rows);
  if (x1 - x0 < 3 || y1 - y0 < 3) return false;
  if (x1 - x0 > max_width_ || y1 - y0 > max_height_) return false;  // the region, not the image, must fit
  x0_ = x0;
  y0_ = y0;
  width_ = x1 - x0;
  height_ = y1 - y0;
  image_width_ = image.cols;
  image_height_ = image.rows;
  const int W = image.cols, H = image.rows;
  for (int y = 0; y < height_; ++y) {
    const int gy = y0 + y;
    const uint8_t* row = image.ptr<uint8_t>(gy);
    const uint8_t* up = image.ptr<uint8_t>(std::max(gy - 1, 0));
    const uint8_t* dn = image.ptr<uint8_t>(std::min(gy + 1, H - 1));
    const float yscale = (gy == 0 || gy == H - 1) ? 1.0f : 0.5f;
    RoiTexel* out = texels_.data() + static_cast<size_t>(y) * width_;
    // Image columns 0 and W-1 take one-sided differences; the rest is the
    // SIMD row kernel.
    const int xa = std::max(x0, 1), xb = std::min(x1, W - 1);
    for (int gx = x0; gx < xa; ++gx) {
      const int r = std::min(gx + 1, W - 1);
      out[gx - x0] = {float(row[gx]), float(row[r]) - float(row[gx]), yscale * (float(dn[gx]) - float(up[gx])), 0.0f};
    }
    if (xb > xa) fillTexelRow(row, up, dn, xa, xb, yscale, &out[xa - x0].value);
    for (int gx = std::max(xb, xa); gx < x1; ++gx) {
      const int l = std::max(gx - 1, 0);
      out[gx - x0] = {float(row[gx]), float(row[gx]) - float(row[l]), yscale * (float(dn[gx]) - float(up[gx])), 0.0f};
    }
  }
  return true;
}

void TexelImage::build(const cv::Mat& image32f) {
  CV_Assert(image32f.type() == CV_32FC1);
  width = image32f.cols;
  height = image32f.rows;
  texels.assign(static_cast<size_t>(width) * height, RoiTexel{0, 0, 0, 0});
  for (int y = 0; y < height; ++y) {
    const float* row = image32f.ptr<float>(y);
    const float* up = image32f.ptr<float>(std::max(y - 1, 0));
    const float* dn = image32f.ptr<float>(std::min(y + 1, height - 1));
    const float ys = (y == 0 || y == height - 1) ? 1.0f : 0.5f;
    for (int x = 0; x < width; ++x) {
      const int l = std::max(x - 1, 0), r = std::min(x + 1, width - 1);
      const float xs = (x == 0 || x == width - 1) ? 1.0f : 0.5f;
      RoiTexel& t = texels[static_cast<size_t>(y) * width + x];
      t.value = row[x];
      t.gx = xs * (row[r] - row[l]);
      t.gy = ys * (dn[x] - up[x]);
    }
  }
}

}  // namespace stickies
