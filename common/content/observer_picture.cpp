#include "content/observer_picture.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "rig/patterns.h"

namespace stickies::content {

ObserverPicture::ObserverPicture(cv::Size projector, BitplaneSequence sequence, FiducialLayout layout,
                                 ContrastSettings contrast)
    : size_(projector), seq_(std::move(sequence)), layout_(std::move(layout)), contrast_(contrast) {
  lut_.create(1, 256, CV_8UC3);
  for (int v = 0; v < 256; ++v)
    for (int c = 0; c < 3; ++c)
      lut_.at<cv::Vec3b>(v)[c] = cv::saturate_cast<uint8_t>(255.0 * contrast_.content_level * seq_.channelLight(c, v));
  warped_.create(size_, CV_8UC3);
  f_.create(size_, CV_8UC1);
  nf_.create(size_, CV_8UC1);
  fid_.create(size_, CV_8UC1);
  for (cv::Mat& p : planes_) p.create(size_, CV_8UC1);
}

const std::array<cv::Mat, 3>& ObserverPicture::track(const cv::Mat& content_bgr, const Mat3& content_h,
                                                     const Quad& fiducial, const AnnotationOverlay* overlay,
                                                     const Quad* surface_texels, bool content_visible) {
  CV_Assert(content_bgr.type() == CV_8UC3 && !content_bgr.empty());
  cv::LUT(content_bgr, lut_, content_avg_);
  // content_h maps the unit square; warpPerspective wants content px -> projector px
  // (pixel centres at (i + 0.5) / w, as rig::composeObserverPattern).
  const double w = content_bgr.cols, h = content_bgr.rows;
  Mat3 px_to_unit;
  px_to_unit << 1.0 / w, 0, 0.5 / w, 0, 1.0 / h, 0.5 / h, 0, 0, 1;
  const Mat3 m = content_h * px_to_unit;
  cv::Mat hm;
  cv::eigen2cv(m, hm);
  cv::warpPerspective(content_avg_, warped_, hm, size_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  cv::split(warped_, planes_.data());
  if (!content_visible)
    for (cv::Mat& p : planes_) p.setTo(0);
  // The fiducial slots: F at even fiducial indices, ~F at odd ones, white light.
  rig::makeFiducial(f_, size_, fiducial, Polarity::kF, layout_);
  rig::makeFiducial(nf_, size_, fiducial, Polarity::kNotF, layout_);
  const double a_f = seq_.fiducialAverage(true, false) * contrast_.fiducial_level;
  const double a_nf = seq_.fiducialAverage(false, true) * contrast_.fiducial_level;
  cv::addWeighted(f_, a_f, nf_, a_nf, 0.0, fid_);
  for (cv::Mat& p : planes_) cv::add(p, fid_, p);
  if (content_visible && overlay && surface_texels && !overlay->empty())
    overlay->draw(*surface_texels, content_h,  // as bright as the brightest content
                  contrast_.content_level * std::max({seq_.peakLight(0), seq_.peakLight(1), seq_.peakLight(2)}),
                  planes_);
  return planes_;
}

const std::array<cv::Mat, 3>& ObserverPicture::uniform(double light) {
  for (cv::Mat& p : planes_) p.setTo(cv::Scalar(std::clamp(255.0 * light, 0.0, 255.0)));
  return planes_;
}

}  // namespace stickies::content
