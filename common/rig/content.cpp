#include "rig/content.h"

#include <array>
#include <fstream>
#include <stdexcept>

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

void composeObserverPattern(const cv::Mat& content8u, const Mat3& content_h, const Quad& fiducial, bool fiducial_visible,
                            double content_share, cv::Size projector_size, cv::Mat& scratch, cv::Mat& out,
                            bool content_visible) {
  if (content_visible) {
    // content_h maps the unit square; makeContent wants content px -> projector px.
    const double w = content8u.cols, h = content8u.rows;
    Mat3 px_to_unit;
    px_to_unit << 1.0 / w, 0, 0.5 / w, 0, 1.0 / h, 0.5 / h, 0, 0, 1;
    makeContent(scratch, projector_size, content8u, content_h * px_to_unit);
    scratch.convertTo(out, CV_8UC1, content_share);
  } else {
    out.create(projector_size, CV_8UC1);
    out.setTo(0);
  }
  if (fiducial_visible) {
    std::vector<cv::Point> poly;
    for (const Vec2& p : fiducial) poly.emplace_back(cvRound(p.x()), cvRound(p.y()));
    cv::Mat mask(projector_size, CV_8UC1, cv::Scalar(0));
    cv::fillConvexPoly(mask, poly, cv::Scalar(cvRound(255.0 * (1.0 - content_share) * 0.5)), cv::LINE_AA);
    cv::add(out, mask, out);
  }
}

}  // namespace stickies::rig
