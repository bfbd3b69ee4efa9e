#pragma once
// A camera frame's region of interest as float (value, d/dx, d/dy) per pixel,
// built once per frame and shared by the surface and fiducial trackers. The
// trackers sample it bilinearly at warped positions: value and gradient come
// from one 16-byte load per neighbour, which is what makes the ESM pass cheap.
//
// Storage is allocated once for the largest ROI (the whole image by default);
// build() never allocates.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/quad.h"

namespace stickies {

struct RoiTexel {
  float value, gx, gy, pad;
};

class FrameRoi {
 public:
  FrameRoi() = default;
  /// Preallocates for regions up to max_width x max_height and touches the memory.
  explicit FrameRoi(int max_width, int max_height);

  /// Converts the part of `image` (CV_8UC1) inside the bounding box of
  /// `quads` grown by `margin` px into texels. Returns false (and leaves the
  /// ROI empty) for an empty image, a wrong type, a region (the box clipped
  /// to the image) larger than the preallocation, or a box that does not
  /// meet the image. So a small preallocation serves a region of a large image.
  bool build(const cv::Mat& image, std::initializer_list<const Quad*> quads, int margin);
  /// The whole image.
  bool buildFull(const cv::Mat& image);

  bool empty() const { return width_ <= 0; }
  int x0() const { return x0_; }
  int y0() const { return y0_; }
  int width() const { return width_; }
  int height() const { return height_; }
  int imageWidth() const { return image_width_; }
  int imageHeight() const { return image_height_; }
  const RoiTexel* texels() const { return texels_.data(); }

 private:
  bool fill(const cv::Mat& image, int x0, int y0, int x1, int y1);
  std::vector<RoiTexel> texels_;
  int max_width_ = 0, max_height_ = 0;
  int x0_ = 0, y0_ = 0, width_ = 0, height_ = 0;
  int image_width_ = 0, image_height_ = 0;
};

/// Same layout for a float image (the stored I- template): value and central
/// difference gradients, whole image.
struct TexelImage {
  std::vector<RoiTexel> texels;
  int width = 0, height = 0;
  void build(const cv::Mat& image32f);
};

/// Bilinear lookup of (value, gx, gy) at (x, y) in texel coordinates; false
/// when a neighbour lies outside.
inline bool sampleTexel(const RoiTexel* t, int w, int h, float x, float y, float& v, float& gx, float& gy) {
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const int ix = static_cast<int>(fx0), iy = static_cast<int>(fy0);
  if (!(ix >= 0 && iy >= 0 && ix + 1 < w && iy + 1 < h)) return false;
  const float ax = x - fx0, ay = y - fy0;
  const float w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay), w10 = (1 - ax) * ay, w11 = ax * ay;
  const RoiTexel* p = t + static_cast<ptrdiff_t>(iy) * w + ix;
  const RoiTexel &a = p[0], &b = p[1], &c = p[w], &d = p[w + 1];
  v = w00 * a.value + w01 * b.value + w10 * c.value + w11 * d.value;
  gx = w00 * a.gx + w01 * b.gx + w10 * c.gx + w11 * d.gx;
  gy = w00 * a.gy + w01 * b.gy + w10 * c.gy + w11 * d.gy;
  return true;
}

}  // namespace stickies
