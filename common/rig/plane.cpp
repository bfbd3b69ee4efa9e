#include "rig/plane.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rig/content.h"

namespace stickies::rig {
namespace {

float srgbToLinear(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// Normalise by a positive factor only: the sign of the third component is
// information (in front / behind), so H(2,2) = 1 normalisation is not allowed.
Mat3 positiveNormalised(const Mat3& h) {
  const double m = h.cwiseAbs().maxCoeff();
  return (m > 0.0 && std::isfinite(m)) ? Mat3(h / m) : h;
}

cv::Mat makeQuads(const cv::Mat& padded) {
  cv::Mat q(padded.size(), CV_16UC4);
  auto at = [&](int x, int y) {
    const float v = padded.at<float>(std::min(y, padded.rows - 1), std::min(x, padded.cols - 1));
    return static_cast<uint16_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 65535.0f));
  };
  for (int y = 0; y < padded.rows; ++y)
    for (int x = 0; x < padded.cols; ++x) q.at<cv::Vec4w>(y, x) = cv::Vec4w(at(x, y), at(x + 1, y), at(x, y + 1), at(x + 1, y + 1));
  return q;
}

}  // namespace

cv::Mat loadReflectance(const std::string& path, TextureEncoding encoding) {
  if (isDicomFile(path)) throw std::runtime_error(path + ": cannot read the image: DICOM is not supported");
  cv::Mat raw;
  try {
    raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    // A header promising more than CV_IO_MAX_IMAGE_PIXELS throws (tests/fuzz, fuzz.content_image).
    throw std::runtime_error(path + ": cannot read the image: " + e.err);
  }
  if (raw.empty()) throw std::runtime_error(path + ": cannot read the image (missing, or not a format OpenCV reads)");
  double scale = 1.0;
  switch (raw.depth()) {
    case CV_8U: scale = 1.0 / 255.0; break;
    case CV_16U: scale = 1.0 / 65535.0; break;
    case CV_32F:
    case CV_64F: scale = 1.0; break;
    default: throw std::runtime_error(path + ": unsupported pixel depth");
  }
  cv::Mat f;
  raw.convertTo(f, CV_32F, scale);
  // OpenCV decodes colour as BGR(A); grey+alpha arrives as 2 channels.
  std::vector<cv::Mat> ch;
  cv::split(f, ch);
  const bool colour = ch.size() >= 3;
  const int used = colour ? 3 : 1;
  for (int c = 0; c < used; ++c) {
    cv::Mat& m = ch[static_cast<size_t>(c)];
    for (int y = 0; y < m.rows; ++y) {
      float* row = m.ptr<float>(y);
      for (int x = 0; x < m.cols; ++x) {
        const float v = std::isfinite(row[x]) ? row[x] : 0.0f;
        row[x] = encoding == TextureEncoding::kSrgb ? srgbToLinear(v) : std::clamp(v, 0.0f, 1.0f);
      }
    }
  }
  cv::Mat out;
  if (colour) {
    out = 0.0722f * ch[0] + 0.7152f * ch[1] + 0.2126f * ch[2];  // B, G, R
  } else {
    out = ch[0];
  }
  return out;
}

TexturedPlane::TexturedPlane(const cv::Mat& reflectance, double width_mm, const RectMm& content)
    : width_mm_(width_mm), content_(content) {
  if (reflectance.empty() || reflectance.type() != CV_32FC1)
    throw std::invalid_argument("plane texture must be a non-empty CV_32FC1 image");
  if (!(std::isfinite(width_mm) && width_mm > 0.0)) throw std::invalid_argument("plane width must be > 0 mm");
  cv::Mat level = reflectance.clone();
  while (static_cast<int64_t>(level.cols + 2 * TextureLevel::kPad) * (level.rows + 2 * TextureLevel::kPad) > kMaxTexels) {
    cv::Mat half;
    cv::pyrDown(level, half);
    level = half;
  }
  texel_mm_ = width_mm / level.cols;
  height_mm_ = texel_mm_ * level.rows;
  const double eps = 1e-9;
  if (!(content.width_mm > 0.0 && content.height_mm > 0.0))
    throw std::invalid_argument("content rectangle must have a positive size");
  if (content.x_mm < -width_mm_ / 2 - eps || content.y_mm < -height_mm_ / 2 - eps ||
      content.x_mm + content.width_mm > width_mm_ / 2 + eps || content.y_mm + content.height_mm > height_mm_ / 2 + eps)
    throw std::invalid_argument("content rectangle must lie on the sheet");

  double scale = 1.0;
  // Stop when a level would be smaller than a few texels: below that the
  // sheet covers only a handful of camera pixels anyway.
  for (int l = 0; l < 12; ++l) {
    TextureLevel tl;
    cv::copyMakeBorder(level, tl.padded, TextureLevel::kPad, TextureLevel::kPad, TextureLevel::kPad,
                       TextureLevel::kPad, cv::BORDER_REPLICATE);
    tl.scale = scale;
    tl.quads = makeQuads(tl.padded);
    levels_.push_back(std::move(tl));
    if (std::min(level.cols, level.rows) < 8) break;
    cv::Mat next;
    cv::pyrDown(level, next);
    level = next;
    scale *= 0.5;
  }
}

Quad TexturedPlane::contentCornersMm() const {
  return rectQuad(content_.x_mm, content_.y_mm, content_.width_mm, content_.height_mm);
}

Mat3 TexturedPlane::texelFromPlaneMm() const {
  Mat3 a;
  a << 1.0 / texel_mm_, 0.0, width_mm_ / (2.0 * texel_mm_) - 0.5,  //
      0.0, 1.0 / texel_mm_, height_mm_ / (2.0 * texel_mm_) - 0.5,  //
      0.0, 0.0, 1.0;
  return a;
}

float TexturedPlane::reflectanceAt(const Vec2& texel) const {
  const cv::Mat& m = levels_.front().padded;
  const cv::Size sz = textureSize();
  const double u = std::clamp(texel.x(), 0.0, sz.width - 1.0) + TextureLevel::kPad;
  const double v = std::clamp(texel.y(), 0.0, sz.height - 1.0) + TextureLevel::kPad;
  const int iu = static_cast<int>(u), iv = static_cast<int>(v);
  const float au = static_cast<float>(u - iu), av = static_cast<float>(v - iv);
  const float* r0 = m.ptr<float>(iv);
  const float* r1 = m.ptr<float>(iv + 1);
  return (1 - av) * ((1 - au) * r0[iu] + au * r0[iu + 1]) + av * ((1 - au) * r1[iu] + au * r1[iu + 1]);
}

Mat3 planeToImage(const RigidTransform& plane_to_world, const PinholeModel& device) {
  const RigidTransform plane_to_device = device.worldToDevice().after(plane_to_world);
  Mat3 m;
  m.col(0) = plane_to_device.R.col(0);
  m.col(1) = plane_to_device.R.col(1);
  m.col(2) = plane_to_device.t;
  return device.intrinsics().K() * m;
}

PlaneHomographies planeHomographies(const TexturedPlane& plane, const RigidTransform& plane_to_world,
                                    const PinholeModel& camera, const PinholeModel& projector) {
  PlaneHomographies out;
  const Mat3 cam_from_plane = planeToImage(plane_to_world, camera);
  const Mat3 proj_from_plane = planeToImage(plane_to_world, projector);
  // Edge-on (camera centre in the plane): [r1 r2 t] is singular. Compare the
  // camera's distance to the plane with the scale of the rig (mm).
  const Vec3 normal = plane_to_world.R.col(2);
  const double cam_side = normal.dot(camera.centreWorld() - plane_to_world.t);
  const double proj_side = normal.dot(projector.centreWorld() - plane_to_world.t);
  out.plane_visible = std::abs(cam_side) > 1e-6;
  out.projector_lights_visible_face = out.plane_visible && (cam_side > 0) == (proj_side > 0) && std::abs(proj_side) > 1e-6;
  if (!out.plane_visible) return out;
  // inverse() of K[r1 r2 t] keeps the sign convention: for (x, y, 1) it gives
  // (a, b, 1) / depth_cam, so the third component is 1/depth > 0 in front.
  const Mat3 plane_from_cam = cam_from_plane.inverse();
  out.cam_to_texel = positiveNormalised(plane.texelFromPlaneMm() * plane_from_cam);
  out.cam_to_projector = positiveNormalised(proj_from_plane * plane_from_cam);
  if (out.projector_lights_visible_face)
    out.projector_to_cam = positiveNormalised(cam_from_plane * proj_from_plane.inverse());
  else
    out.projector_to_cam = Mat3::Constant(std::numeric_limits<double>::quiet_NaN());
  return out;
}

}  // namespace stickies::rig
