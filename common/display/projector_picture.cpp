#include "display/projector_picture.h"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "rig/content.h"

namespace stickies::display {

rig::PatternKind patternKindOf(FramePattern pattern) {
  switch (pattern) {
    case FramePattern::kF: return rig::PatternKind::kF;
    case FramePattern::kNotF: return rig::PatternKind::kNotF;
    case FramePattern::kWhite: return rig::PatternKind::kWhite;
    case FramePattern::kAruco: return rig::PatternKind::kAruco;
    case FramePattern::kArucoInv: return rig::PatternKind::kArucoInv;
    case FramePattern::kBlack:
    case FramePattern::kBlank:
    case FramePattern::kObserver:
    case FramePattern::kUnknown: break;
  }
  return rig::PatternKind::kBlack;
}

PictureRenderer::PictureRenderer(cv::Size size, cv::Mat content8u, PictureStyle style)
    : size_(size), content_(std::move(content8u)), style_(std::move(style)) {
  if (content_.empty() || content_.type() != CV_8UC1)
    throw std::invalid_argument("PictureRenderer: content must be a non-empty CV_8UC1 image");
  if (size_.width < 16 || size_.height < 16) throw std::invalid_argument("PictureRenderer: projector under 16 x 16");
  out_.create(size_, CV_8UC1);
  scratch_.create(size_, CV_8UC1);
}

void PictureRenderer::setContent(const cv::Mat& content8u) {
  if (content8u.empty() || content8u.type() != CV_8UC1)
    throw std::invalid_argument("PictureRenderer::setContent: content must be a non-empty CV_8UC1 image");
  content8u.copyTo(content_);
}

const cv::Mat& PictureRenderer::draw(rig::PatternKind k, const rig::ShownState& s) {
  using rig::PatternKind;
  const bool track = s.mode == rig::ProjectorMode::kTrack;
  switch (k) {
    case PatternKind::kContent:
      if (!track || s.content_hidden) break;
      // Share 1, no fiducial: exactly the content warp, in the unit-square
      // convention of content_h (one place knows it: rig/content.cpp).
      rig::composeObserverPattern(content_, s.content_h, s.fiducial, false, 1.0, size_, scratch_, out_);
      return out_;
    case PatternKind::kF:
    case PatternKind::kNotF:
      if (!track) break;
      rig::makeFiducial(out_, size_, s.fiducial, k == PatternKind::kF ? Polarity::kF : Polarity::kNotF, style_.layout);
      return out_;
    case PatternKind::kAruco:
    case PatternKind::kArucoInv:
      rig::makeAruco(out_, size_, s.init_rect, style_.marker, k == PatternKind::kArucoInv);
      return out_;
    case PatternKind::kWhite: rig::makeWhite(out_, size_); return out_;
    case PatternKind::kBlack: break;
  }
  rig::makeBlack(out_, size_);
  return out_;
}

const cv::Mat& PictureRenderer::drawAverage(const rig::ShownState& s) {
  const double fiducial_share = 1.0 - style_.content_share;
  switch (s.mode) {
    case rig::ProjectorMode::kTrack:
      rig::composeObserverPattern(content_, s.content_h, s.fiducial, true, style_.content_share, size_, scratch_, out_,
                                  !s.content_hidden);
      return out_;
    case rig::ProjectorMode::kInit: {
      // The content slots are dark during initialisation; the fiducial slots
      // cycle WHITE, BLACK, ARUCO, ARUCO_INV.
      acc_.create(size_, CV_32FC1);
      acc_.setTo(0.0);
      for (rig::PatternKind k : {rig::PatternKind::kWhite, rig::PatternKind::kBlack, rig::PatternKind::kAruco,
                                 rig::PatternKind::kArucoInv})
        cv::accumulate(draw(k, s), acc_);
      acc_.convertTo(out_, CV_8UC1, fiducial_share / 4.0);
      return out_;
    }
    case rig::ProjectorMode::kBlank: break;
  }
  rig::makeBlack(out_, size_);
  return out_;
}

}  // namespace stickies::display
