#include "observer_view.h"

#include <cmath>

#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "rig/content.h"

namespace stickies::rig_sim {
namespace {

/// No sensor noise, the observer's exposure, and a darker room darker off the sheet too.
rig::RenderSettings observerSettings(rig::RenderSettings s, const SimConfig& sc) {
  s.noise = false;
  s.gain *= sc.observer_gain;
  if (sc.observer_ambient_dn >= 0) {
    if (s.ambient_dn > 0) s.background_dn *= sc.observer_ambient_dn / s.ambient_dn;
    s.ambient_dn = sc.observer_ambient_dn;
  }
  return s;
}

}  // namespace

ObserverView::ObserverView(const Config& root, const SimConfig& sc, const FiducialLayout& layout,
                           const rig::Scene& scene)
    : content_share_(sc.content_share), renderer_(scene, observerSettings(sc.rig.render, sc)) {
  cam_ = cv::Size(sc.rig.camera.intrinsics().width_px, sc.rig.camera.intrinsics().height_px);
  proj_ = cv::Size(sc.rig.projector.intrinsics().width_px, sc.rig.projector.intrinsics().height_px);
  pattern_.create(proj_, CV_8UC1);
  scratch_.create(proj_, CV_8UC1);
  display_lut_.create(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i)
    display_lut_.at<uint8_t>(i) = cv::saturate_cast<uint8_t>(255.0 * std::pow(i / 255.0, 1.0 / 2.2));
  content_ = rig::loadContent(sc.content_image, cv::Size(sc.content_width, sc.content_height));
  // The static grey image (source image, sequence grey) is the path the tests know; another
  // source gives grey frames, a sequence the colour average of its binary frames.
  const Config c = root.sectionOr("projector").sectionOr("content");
  spec_ = content::parseContentSpec(c);
  if (spec_.source != "image" || spec_.colour()) source_ = content::openContent(spec_, c);
  if (spec_.colour()) {
    picture_.emplace(proj_, content::sequenceOf(spec_, c, sc.binary_per_camera), layout, spec_.contrast);
    overlay_ = content::AnnotationOverlay(spec_.anchors, spec_.anchor_radius_px);
    for (cv::Mat& m : channels_) m.create(cam_, CV_8UC1);
    const content::BitplaneSequence& q = picture_->sequence();
    spdlog::info("rig_sim: observer in colour, sequence {} ({} binary frames, {} fiducial slots, {} levels per "
                 "channel, peak light R {:.3f} G {:.3f} B {:.3f} of full)",
                 spec_.sequence_name, q.size(), q.fiducialSlots(), q.levels(2), q.peakLight(2), q.peakLight(1),
                 q.peakLight(0));
  }
  if (source_) spdlog::info("rig_sim: content {}", source_->describe());
}

void ObserverView::render(const rig::FrameGeometry& g, const rig::ShownState& st, int64_t seq, double content_t,
                          const Quad* anchor_texels, uint8_t* out) {
  if (picture_) return renderColour(g, st, seq, content_t, anchor_texels, out);
  if (source_ && st.mode == rig::ProjectorMode::kTrack)
    cv::cvtColor(source_->frameAt(content_t), content_, cv::COLOR_BGR2GRAY);
  renderGrey(g, st, seq, out);
}

// One render per colour channel: the texture is one reflectance for all
// three, each channel lit by its plane of the averaged sequence.
void ObserverView::renderColour(const rig::FrameGeometry& g, const rig::ShownState& st, int64_t seq,
                                double content_t, const Quad* anchor_texels, uint8_t* out) {
  const content::BitplaneSequence& q = picture_->sequence();
  const std::array<cv::Mat, 3>* planes = nullptr;
  if (st.mode == rig::ProjectorMode::kTrack) {
    planes = &picture_->track(source_->frameAt(content_t), st.content_h, st.fiducial, &overlay_, anchor_texels,
                              !st.content_hidden);
  } else if (st.mode == rig::ProjectorMode::kInit) {
    // WHITE, BLACK, ARUCO, ARUCO_INV in the fiducial slots: about a quarter lit on average.
    planes = &picture_->uniform(0.25 * q.fiducialSlots() / q.size() * spec_.contrast.fiducial_level);
  } else {
    planes = &picture_->uniform(0.0);
  }
  for (size_t c = 0; c < 3; ++c) renderer_.render(g, (*planes)[c], static_cast<uint64_t>(seq), channels_[c]);
  cv::Mat view(cam_, CV_8UC3, out);
  cv::merge(channels_.data(), 3, view);
  cv::LUT(view, display_lut_, view);
}

void ObserverView::renderGrey(const rig::FrameGeometry& g, const rig::ShownState& st, int64_t seq, uint8_t* out) {
  if (st.mode == rig::ProjectorMode::kTrack) {
    rig::composeObserverPattern(content_, st.content_h, st.fiducial, true, content_share_, proj_, scratch_,
                                pattern_, !st.content_hidden);
  } else {
    // Init frames: WHITE, BLACK, ARUCO, ARUCO_INV average to a quarter-lit
    // screen plus a half-lit rectangle in the fiducial share.
    pattern_.setTo(cv::Scalar(cvRound(255.0 * (1.0 - content_share_) * 0.25)));
  }
  cv::Mat view(cam_, CV_8UC1, out);
  renderer_.render(g, pattern_, static_cast<uint64_t>(seq), view);
  cv::LUT(view, display_lut_, view);
}

}  // namespace stickies::rig_sim
