#include "tracking/init_motion.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "geometry/homography.h"
#include "tracking/frame_roi.h"

namespace stickies {
namespace {

struct Found {
  Mat3 H = Mat3::Identity();  ///< lit capture px -> WHITE px
  double correlation = 0.0;
  InitMotionFailure failure = InitMotionFailure::kNone;
};

// Finds the sheet seen through `mask` (CV_8UC1 over `box`) of `lit` in
// `white`: integer search, then a sub-pixel rigid refinement.
Found findInWhite(const cv::Mat& lit32, const cv::Mat& mask, const cv::Rect& box, const cv::Mat& white,
                  const cv::Mat& white32, const InitMotionConfig& cfg) {
  Found res;
  const cv::Rect image(0, 0, white.cols, white.rows);
  const cv::Rect search =
      cv::Rect(box.x - cfg.search_px, box.y - cfg.search_px, box.width + 2 * cfg.search_px,
               box.height + 2 * cfg.search_px) & image;
  if (search.width < box.width || search.height < box.height) {
    res.failure = InitMotionFailure::kBadInput;
    return res;
  }
  cv::Mat mask32, score;
  mask.convertTo(mask32, CV_32F, 1.0 / 255.0);
  cv::matchTemplate(white32(search), lit32(box), score, cv::TM_CCOEFF_NORMED, mask32);
  cv::patchNaNs(score, -1.0);
  double best = -1.0;
  cv::Point at;
  cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
  res.correlation = best;
  if (!(best >= cfg.min_correlation)) {
    res.failure = InitMotionFailure::kNoMatch;
    return res;
  }
  const double dx = search.x + at.x - box.x, dy = search.y + at.y - box.y;

  // Refinement: Gauss-Newton in a rigid motion about the box centre (shift
  // and rotation: the lit cells are the marker's interior, too small a
  // region to fix a homography's perspective terms, which then throw the
  // extrapolated corners by tenths of a pixel on a still sheet) with a
  // uniform gain.
  // Over the search region only (the refinement stays within 3 px of the
  // integer peak, inside it): a whole-frame ROI cost a 1280 x 1024 texel
  // conversion, ~6 ms of CPU, twice per initialisation.
  const cv::Rect region = cv::Rect(search.x - 4, search.y - 4, search.width + 8, search.height + 8) & image;
  const Quad region_quad = {Vec2(region.x, region.y), Vec2(region.x + region.width - 1, region.y),
                            Vec2(region.x + region.width - 1, region.y + region.height - 1),
                            Vec2(region.x, region.y + region.height - 1)};
  FrameRoi roi(region.width, region.height);
  if (!roi.build(white, {&region_quad}, 0)) {
    res.failure = InitMotionFailure::kBadInput;
    return res;
  }
  const double cx = box.x + 0.5 * (box.width - 1), cy = box.y + 0.5 * (box.height - 1);
  struct Point {
    float x, y, t;  // relative to the centre, px; template value
  };
  std::vector<Point> pts;
  pts.reserve(static_cast<size_t>(box.area()));
  for (int y = box.y; y < box.y + box.height; ++y) {
    const uint8_t* m = mask.ptr<uint8_t>(y - box.y);
    const float* row = lit32.ptr<float>(y);
    for (int x = box.x; x < box.x + box.width; ++x)
      if (m[x - box.x] != 0) {
        pts.push_back({static_cast<float>(x - cx), static_cast<float>(y - cy), row[x]});
      }
  }
  double p[3] = {dx, dy, 0.0};  // shift x, y (px), rotation (rad)
  bool converged = false;
  for (int it = 0; it < cfg.iterations && !converged; ++it) {
    const double c = std::cos(p[2]), sn = std::sin(p[2]);
    double JtJ[3][3] = {}, Jtr[3] = {}, w_sum = 0.0, valid_t = 0.0;
    int n = 0;
    std::vector<float> val, jx, jy, jr;
    std::vector<const Point*> used;
    for (const Point& q : pts) {
      const double rx = c * q.x - sn * q.y, ry = sn * q.x + c * q.y;
      float v, gx, gy;
      if (!sampleTexel(roi.texels(), roi.width(), roi.height(), static_cast<float>(cx + rx + p[0] - roi.x0()),
                       static_cast<float>(cy + ry + p[1] - roi.y0()), v, gx, gy))
        continue;
      val.push_back(v), jx.push_back(gx), jy.push_back(gy);
      jr.push_back(static_cast<float>(-gx * ry + gy * rx));  // d/dtheta of the rotated point
      used.push_back(&q);
      w_sum += v;
      valid_t += q.t;
      ++n;
    }
    if (n < std::max(16, cfg.min_pixels / 2) || !(w_sum > 0)) break;
    const double gain = valid_t / w_sum;
    for (int i = 0; i < n; ++i) {
      const double J[3] = {gain * jx[static_cast<size_t>(i)], gain * jy[static_cast<size_t>(i)],
                           gain * jr[static_cast<size_t>(i)]};
      const double r = gain * val[static_cast<size_t>(i)] - used[static_cast<size_t>(i)]->t;
      for (int a = 0; a < 3; ++a) {
        Jtr[a] += J[a] * r;
        for (int b = 0; b < 3; ++b) JtJ[a][b] += J[a] * J[b];
      }
    }
    Eigen::Matrix3d A;
    Eigen::Vector3d g;
    for (int a = 0; a < 3; ++a) {
      g[a] = Jtr[a];
      for (int b = 0; b < 3; ++b) A(a, b) = JtJ[a][b];
    }
    const Eigen::Vector3d step = -A.ldlt().solve(g);
    if (!step.allFinite()) break;
    for (int a = 0; a < 3; ++a) p[a] += step[a];
    const double radius = 0.5 * std::max(box.width, box.height);
    converged = std::hypot(step[0], step[1]) + std::abs(step[2]) * radius < 1e-3;
  }
  if (!converged || !(std::hypot(p[0] - dx, p[1] - dy) < 3.0) || !(std::abs(p[2]) < 0.3)) {
    res.failure = InitMotionFailure::kDiverged;  // not a refinement of the integer peak
    return res;
  }
  // x' = c + R (x - c) + d as a homography.
  const double c = std::cos(p[2]), sn = std::sin(p[2]);
  res.H << c, -sn, cx - c * cx + sn * cy + p[0], sn, c, cy - sn * cx - c * cy + p[1], 0, 0, 1;
  return res;
}

cv::Mat litMask(const cv::Mat& brighter32, const cv::Mat& darker32, const cv::Rect& box, const Quad& marker,
                const InitMotionConfig& cfg) {
  cv::Mat diff = brighter32(box) - darker32(box);
  cv::Mat mask = diff > cfg.min_contrast;
  // Only inside the marker quad (its outer border belongs to ARUCO_INV's lit set).
  cv::Mat inside(box.size(), CV_8UC1, cv::Scalar(0));
  std::vector<cv::Point> poly;
  for (const Vec2& c : marker) poly.emplace_back(cvRound(c.x() - box.x), cvRound(c.y() - box.y));
  cv::fillConvexPoly(inside, poly, cv::Scalar(255));
  mask &= inside;
  const int k = 2 * cfg.erosion_px + 1;
  cv::erode(mask, mask, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
  return mask;
}

}  // namespace

std::string_view toString(InitMotionFailure f) {
  switch (f) {
    case InitMotionFailure::kNone: return "ok";
    case InitMotionFailure::kBadInput: return "bad input";
    case InitMotionFailure::kFewPixels: return "too few lit pixels to see the sheet";
    case InitMotionFailure::kNoMatch: return "the sheet under the marker is not found in WHITE";
    case InitMotionFailure::kDiverged: return "motion refinement diverged";
    case InitMotionFailure::kInconsistent: return "the motion is not steady across the init frames";
  }
  return "unknown";
}

InitMotion measureInitMotion(const cv::Mat& white, const cv::Mat& black, const cv::Mat& aruco,
                             const cv::Mat& aruco_inv, const Quad& marker, const InitMotionConfig& cfg) {
  InitMotion res;
  for (const cv::Mat* m : {&white, &black, &aruco, &aruco_inv})
    if (m->empty() || m->type() != CV_8UC1 || m->size() != white.size()) return res;
  QuadLimits lim;
  lim.image_width = white.cols;
  lim.image_height = white.rows;
  if (checkQuad(marker, lim) != QuadStatus::kOk) return res;
  res.white_corners = res.black_corners = marker;
  if (!cfg.enabled) {
    res.still = true;
    res.failure = InitMotionFailure::kNone;
    return res;
  }
  double x0 = marker[0].x(), x1 = x0, y0 = marker[0].y(), y1 = y0;
  for (const Vec2& c : marker) {
    x0 = std::min(x0, c.x()), x1 = std::max(x1, c.x());
    y0 = std::min(y0, c.y()), y1 = std::max(y1, c.y());
  }
  const cv::Rect box = cv::Rect(cv::Point(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0))),
                                cv::Point(static_cast<int>(std::ceil(x1)) + 1, static_cast<int>(std::ceil(y1)) + 1)) &
                       cv::Rect(0, 0, white.cols, white.rows);
  if (box.width < 16 || box.height < 16) return res;

  cv::Mat w32, a32, ai32;
  white.convertTo(w32, CV_32F);
  aruco.convertTo(a32, CV_32F);
  aruco_inv.convertTo(ai32, CV_32F);
  const cv::Mat mask2 = litMask(a32, ai32, box, marker, cfg), mask3 = litMask(ai32, a32, box, marker, cfg);
  if (cv::countNonZero(mask2) < cfg.min_pixels || cv::countNonZero(mask3) < cfg.min_pixels) {
    res.failure = InitMotionFailure::kFewPixels;
    return res;
  }
  const Found f2 = findInWhite(a32, mask2, box, white, w32, cfg);
  const Found f3 = findInWhite(ai32, mask3, box, white, w32, cfg);
  res.correlation = std::min(f2.correlation, f3.correlation);
  if (!f2.H.allFinite() || f2.failure != InitMotionFailure::kNone) {
    res.failure = f2.failure;
    return res;
  }
  if (f3.failure != InitMotionFailure::kNone) {
    res.failure = f3.failure;
    return res;
  }
  const Quad at2 = applyH(f2.H, marker), at3 = applyH(f3.H, marker);
  Quad predicted3, half;
  for (int k = 0; k < 4; ++k) {
    predicted3[k] = marker[k] + 1.5 * (at2[k] - marker[k]);
    half[k] = 0.5 * (marker[k] + at2[k]);
  }
  res.motion_px = cornerRms(at2, marker);
  res.inconsistency_px = cornerRms(at3, predicted3);
  if (!std::isfinite(res.motion_px) || !(res.inconsistency_px <= cfg.max_inconsistency_px)) {
    res.failure = InitMotionFailure::kInconsistent;
    return res;
  }
  res.failure = InitMotionFailure::kNone;
  res.aruco_to_white = f2.H;
  res.aruco_inv_to_white = f3.H;
  if (res.motion_px < cfg.still_px) {
    res.still = true;
    return res;
  }
  if (checkQuad(at2, lim) != QuadStatus::kOk || checkQuad(half, lim) != QuadStatus::kOk) {
    res.failure = InitMotionFailure::kBadInput;  // the sheet points were outside WHITE's view
    return res;
  }
  res.white_corners = at2;
  res.black_corners = half;
  return res;
}

}  // namespace stickies
