#include "rig/patterns.h"

#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

namespace stickies::rig {
namespace {

void prepare(cv::Mat& out, cv::Size size, uint8_t value) {
  if (out.type() != CV_8UC1 || out.size() != size) out.create(size, CV_8UC1);
  out.setTo(value);
}

}  // namespace

const char* toString(PatternKind k) {
  switch (k) {
    case PatternKind::kF: return "F";
    case PatternKind::kNotF: return "~F";
    case PatternKind::kWhite: return "WHITE";
    case PatternKind::kBlack: return "BLACK";
    case PatternKind::kAruco: return "ARUCO";
    case PatternKind::kArucoInv: return "ARUCO_INV";
    case PatternKind::kContent: return "CONTENT";
  }
  return "?";
}

void makeWhite(cv::Mat& out, cv::Size size) { prepare(out, size, 255); }
void makeBlack(cv::Mat& out, cv::Size size) { prepare(out, size, 0); }

void makeFiducial(cv::Mat& out, cv::Size size, const Quad& corners, Polarity polarity, const FiducialLayout& layout) {
  prepare(out, size, 0);
  layout.renderInto(out, corners, polarity);
}

bool makeAruco(cv::Mat& out, cv::Size size, const Quad& corners, const ArucoSpec& spec, bool inverted) {
  prepare(out, size, 0);
  return renderArucoInto(out, corners, spec, inverted);
}

void makeContent(cv::Mat& out, cv::Size size, const cv::Mat& content8u, const Mat3& content_to_projector) {
  CV_Assert(content8u.type() == CV_8UC1);
  if (out.type() != CV_8UC1 || out.size() != size) out.create(size, CV_8UC1);
  cv::Mat h;
  cv::eigen2cv(content_to_projector, h);
  cv::warpPerspective(content8u, out, h, size, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
}

std::optional<Mat3> contentHomography(cv::Size content_size, const Quad& corners) {
  const double w = content_size.width, h = content_size.height;
  // Pixel-centre convention: the image spans [-0.5, w-0.5]; its outer corners go to the quad.
  return homographyFrom4(rectQuad(-0.5, -0.5, w, h), corners);
}

}  // namespace stickies::rig
