#include "rig/content.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rig/patterns.h"

namespace stickies::rig {

cv::Mat makeTestCard(cv::Size size) {
  cv::Mat m(size, CV_8UC1, cv::Scalar(0));  // unlit between the lines: they stand out on any print
  const int w = size.width, h = size.height;
  const int step = std::max(8, std::min(w, h) / 8);
  for (int x = step; x < w; x += step) cv::line(m, {x, 0}, {x, h - 1}, cv::Scalar(170), 2);
  for (int y = step; y < h; y += step) cv::line(m, {0, y}, {w - 1, y}, cv::Scalar(170), 2);
  const int t = std::max(2, std::min(w, h) / 40);
  cv::rectangle(m, {0, 0}, {w - 1, h - 1}, cv::Scalar(255), t);
  cv::circle(m, {w / 2, h / 2}, std::min(w, h) / 3, cv::Scalar(230), t);
  cv::circle(m, {w / 2, h / 2}, std::min(w, h) / 12, cv::Scalar(255), cv::FILLED);
  // A corner marker at the top left so that rotations are visible.
  cv::rectangle(m, {2 * t, 2 * t}, {w / 6, h / 6}, cv::Scalar(255), cv::FILLED);
  const double scale = std::min(w, h) / 260.0;
  int base = 0;
  const cv::Size ts = cv::getTextSize("stickies", cv::FONT_HERSHEY_SIMPLEX, scale, t, &base);
  cv::putText(m, "stickies", {(w - ts.width) / 2, h - h / 6}, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255), t,
              cv::LINE_AA);
  return m;
}

bool isDicomFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 132> head{};
  if (!in.read(head.data(), head.size())) return false;
  return std::string(head.data() + 128, 4) == "DICM";
}

cv::Mat loadContent(const std::string& path, cv::Size size) {
  if (path.empty()) return makeTestCard(size);
  if (isDicomFile(path)) throw std::runtime_error("cannot read content image '" + path + "': DICOM is not supported");
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    // A header promising more than CV_IO_MAX_IMAGE_PIXELS (2^30) throws
    // instead of returning empty (found by tests/fuzz, fuzz.content_image).
    throw std::runtime_error("cannot read content image '" + path + "': " + e.err);
  }
  if (m.empty()) throw std::runtime_error("cannot read content image '" + path + "'");
  return m;
}

namespace {

Mat3 contentPxToProjector(const cv::Mat& content8u, const Mat3& content_h) {
  // content_h maps the unit square; makeContent wants content px -> projector px.
  const double w = content8u.cols, h = content8u.rows;
  Mat3 px_to_unit;
  px_to_unit << 1.0 / w, 0, 0.5 / w, 0, 1.0 / h, 0.5 / h, 0, 0, 1;
  return content_h * px_to_unit;
}

std::vector<cv::Point> roundedPolygon(const Quad& q, cv::Point origin) {
  std::vector<cv::Point> poly;
  for (const Vec2& p : q) poly.emplace_back(cvRound(p.x()) - origin.x, cvRound(p.y()) - origin.y);
  return poly;
}

int fiducialLevel(double content_share) {
  return cvRound(255.0 * (1.0 - content_share) * 0.5);
}

}  // namespace

cv::Rect warpFootprint(cv::Size src_size, const Mat3& src_to_dst, cv::Size size, int margin_px) {
  const cv::Rect all(0, 0, size.width, size.height);
  // Bilinear reads a source pixel's neighbours: a destination point up to
  // one source pixel outside [-0.5, n - 0.5] can still get a non-zero value.
  const double x0 = -1.5, y0 = -1.5, x1 = src_size.width + 0.5, y1 = src_size.height + 0.5;
  const double cx[4] = {x0, x1, x1, x0}, cy[4] = {y0, y0, y1, y1};
  double lo_x = HUGE_VAL, lo_y = HUGE_VAL, hi_x = -HUGE_VAL, hi_y = -HUGE_VAL;
  int positive = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = src_to_dst * Eigen::Vector3d(cx[i], cy[i], 1.0);
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()) || p.z() == 0.0) return all;
    positive += p.z() > 0.0;
    lo_x = std::min(lo_x, p.x() / p.z());
    hi_x = std::max(hi_x, p.x() / p.z());
    lo_y = std::min(lo_y, p.y() / p.z());
    hi_y = std::max(hi_y, p.y() / p.z());
  }
  // The denominator is linear over the rectangle: one sign at its corners is
  // one sign inside, so the image is the convex hull of the four corners.
  if (positive != 0 && positive != 4) return all;
  const double lim = 4.0 * (size.width + size.height);  // keeps the casts in range
  const int bx0 = static_cast<int>(std::floor(std::clamp(lo_x, -lim, lim))) - margin_px;
  const int by0 = static_cast<int>(std::floor(std::clamp(lo_y, -lim, lim))) - margin_px;
  const int bx1 = static_cast<int>(std::ceil(std::clamp(hi_x, -lim, lim))) + margin_px + 1;
  const int by1 = static_cast<int>(std::ceil(std::clamp(hi_y, -lim, lim))) + margin_px + 1;
  return cv::Rect(cv::Point(bx0, by0), cv::Point(bx1, by1)) & all;
}

void composeObserverPattern(const cv::Mat& content8u, const Mat3& content_h, const Quad& fiducial, bool fiducial_visible,
                            double content_share, cv::Size projector_size, cv::Mat& scratch, cv::Mat& out,
                            bool content_visible) {
  CV_Assert(content8u.type() == CV_8UC1);
  if (out.type() != CV_8UC1 || out.size() != projector_size) out.create(projector_size, CV_8UC1);
  if (scratch.type() != CV_8UC1 || scratch.size() != projector_size) scratch.create(projector_size, CV_8UC1);
  out.setTo(0);
  if (content_visible) {
    const Mat3 h = contentPxToProjector(content8u, content_h);
    const cv::Rect box = warpFootprint(content8u.size(), h, projector_size);
    if (!box.empty()) {
      // The warp into the box is the whole-image warp with the box's origin
      // moved into the map: destination (x, y) of the box is (x0 + x, y0 + y).
      Mat3 shift = Mat3::Identity();
      shift(0, 2) = -box.x;
      shift(1, 2) = -box.y;
      cv::Mat m, roi = out(box);
      cv::eigen2cv(Mat3(shift * h), m);
      cv::warpPerspective(content8u, roi, m, box.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
      roi.convertTo(roi, CV_8UC1, content_share);
    }
  }
  if (fiducial_visible) {
    std::vector<cv::Point> poly = roundedPolygon(fiducial, {0, 0});
    // LINE_AA reaches about a pixel beyond the rounded corners; two of margin.
    const cv::Rect box = (cv::boundingRect(poly) + cv::Size(4, 4) - cv::Point(2, 2)) &
                         cv::Rect(0, 0, projector_size.width, projector_size.height);
    if (!box.empty()) {
      for (cv::Point& p : poly) p -= box.tl();
      cv::Mat mask = scratch(box);
      mask.setTo(0);
      cv::fillConvexPoly(mask, poly, cv::Scalar(fiducialLevel(content_share)), cv::LINE_AA);
      cv::Mat roi = out(box);
      cv::add(roi, mask, roi);
    }
  }
}

void composeObserverPatternReference(const cv::Mat& content8u, const Mat3& content_h, const Quad& fiducial,
                                     bool fiducial_visible, double content_share, cv::Size projector_size,
                                     cv::Mat& scratch, cv::Mat& out, bool content_visible) {
  if (content_visible) {
    makeContent(scratch, projector_size, content8u, contentPxToProjector(content8u, content_h));
    scratch.convertTo(out, CV_8UC1, content_share);
  } else {
    out.create(projector_size, CV_8UC1);
    out.setTo(0);
  }
  if (fiducial_visible) {
    cv::Mat mask(projector_size, CV_8UC1, cv::Scalar(0));
    cv::fillConvexPoly(mask, roundedPolygon(fiducial, {0, 0}), cv::Scalar(fiducialLevel(content_share)), cv::LINE_AA);
    cv::add(out, mask, out);
  }
}

}  // namespace stickies::rig
