// stickies-fiducial-tracker: the projected fiducial (DESIGN sec. 5).
// Answers every STICKIES_SURFACE with one STICKIES_FIDUCIAL: for a tracked
// surface it normalises the frame by the warped I- and runs ESM against the
// binary template of the frame's polarity, from the previous fiducial pose;
// the loss detector rates each frame. Templates come from
// STICKIES_TEMPLATES (so a restarted tracker resumes from the last ones).
#include <algorithm>
#include <optional>

#include <spdlog/spdlog.h>

#include "stickies/fiducial_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/surface_t.hpp"
#include "stickies/templates_t.hpp"
#include "stickies/tracking_status_t.hpp"
#include "support/clock.h"
#include "support/convert.h"
#include "support/frame_inbox.h"
#include "support/frame_lag.h"
#include "support/frame_source.h"
#include "support/lcm_node.h"
#include "support/service_main.h"
#include "support/stamped_publisher.h"
#include "support/surface_pairing.h"
#include "support/templates_msg.h"
#include "support/tracker_config.h"
#include "tracking/drawn_fiducial.h"
#include "tracking/fiducial_tracker.h"
#include "tracking/frame_roi.h"
#include "tracking/loss_detector.h"
#include "tracking/tracking_config.h"
#include "util/loop_mode.h"

namespace stickies {
namespace {

class FiducialService {
 public:
  explicit FiducialService(const support::ServiceContext& ctx)
      : ctx_(ctx),
        tcfg_(parseTrackingConfig(ctx.root.sectionOr("tracking"))),
        ch_(parseChannels(ctx.root)),
        lcm_(support::parseLcmUrls(ctx.root).control),
        heartbeat_(lcm_, ch_.heartbeat, ctx.name),
        out_(lcm_, ch_.fiducial),
        inbox_(kMaxW, kMaxH, kInboxFrames),
        roi_(kMaxW, kMaxH),
        tracker_(tcfg_.fiducial),
        loss_(lossConfig()),
        // onSurface never calls back into the pairing. An answer waits for
        // its frame at most 20 ms in real time (8 frames at 400 fps: the
        // supervisor's hang watch suspects a stage after 8 inputs and 30 ms),
        // 1 s in lock-step, where one frame at a time is in flight.
        pairing_([this](const surface_t& s) { onSurface(s); }, kInboxFrames,
                 parseLoopMode(ctx.root) == LoopMode::kLockstep ? 1000000 : 20000) {
    margin_ = support::parseRoiMargin(ctx.root, "fiducial_tracker");
    if (support::framesOnBulk(ctx.root))
      frames_lcm_.emplace(support::parseLcmUrls(ctx.root).bulk, support::kFramesLocalBus);
    frames().subscribe<frame_t>(ch_.frame, [this](const frame_t& m, int64_t rt) { onFrame(m, rt); });
    lcm_.subscribe<surface_t>(ch_.surface, [this](const surface_t& m, int64_t) { onSurfaceAnswer(m); });
    lcm_.subscribe<templates_t>(ch_.templates, [this](const templates_t& m, int64_t) { onTemplates(m); });
    lcm_.subscribe<mode_t>(ch_.mode, [this](const mode_t& m, int64_t) {
      if (m.mode == mode_t::MODE_INIT) latest_request_ = std::max(latest_request_, m.request_id);
    });
  }

  int run() {
    while (!ctx_.stopRequested()) {
      const int timeout_ms = pairing_.waiting() > 0 ? 1 : 20;  // a waiting answer is given up on time
      frames_lcm_ ? support::handleBoth(*frames_lcm_, lcm_, timeout_ms) : lcm_.handle(timeout_ms);
      pairing_.tick(support::monoUs());
      heartbeat_.tick(out_.progress(), out_.lastSeq());
    }
    spdlog::info("fiducial_tracker: {} frames, {} tracked, {} dropped, {} outside the region of interest",
                 out_.progress(), tracked_, inbox_.dropped(), inbox_.outsideCrop());
    spdlog::info("fiducial_tracker: frame lag (to the surface answer), {}", lag_.summary());
    spdlog::info("fiducial_tracker: {} surface answers came before their frame, {} of them given up", pairing_.waited(),
                 pairing_.gaveUp());
    return 0;
  }

 private:
  static constexpr int kMaxW = 1280, kMaxH = 1024;
  /// Frames kept for the surface answers: 80 ms at 400 fps. The surface
  /// tracker answers a frame after it arrives here; behind after a slow step
  /// (an initialisation), its answers would otherwise find their frames gone.
  static constexpr int kInboxFrames = 32;

  /// Where frames arrive: the bulk URL for inline pixels, else the control URL.
  support::LcmEndpoint& frames() { return frames_lcm_ ? *frames_lcm_ : lcm_; }

  LossConfig lossConfig() const {
    LossConfig l = tcfg_.loss;
    // image size comes with the frames; keep the configured limits otherwise
    return l;
  }

  void onTemplates(const templates_t& m) {
    if (m.id == templates_id_ && tracker_.ready()) return;  // republished: nothing new
    if (m.request_id < latest_request_) {  // a late answer to an older re-init request
      spdlog::info("fiducial_tracker: templates {} answer request {}, older than request {}: ignored", m.id,
                   m.request_id, latest_request_);
      return;
    }
    std::string why;
    auto t = support::templatesFromMessage(m, &why);
    if (!t || !tracker_.setTemplates(*t)) {
      spdlog::warn("fiducial_tracker: templates {} rejected: {}", m.id, why.empty() ? "tracker refused them" : why);
      return;
    }
    templates_id_ = m.id;
    drawn_.reset();
    drawn_.setHomography(support::toMat3(m.h_pc));
    templates_rect_ = support::toQuad(m.projector_rect);
    fiducial_prev_ = t->surface_corners;
    fiducial_prev_drawn_ = templates_rect_;
    fiducial_seq_ = m.seq;
    if (m.resume && support::allFinite(support::toQuad(m.resume_fiducial_corners))) {
      // Restarted: go on from the last tracked pose, not the init marker's.
      fiducial_prev_ = support::toQuad(m.resume_fiducial_corners);
      fiducial_prev_drawn_.reset();
      if (const Quad d = support::toQuad(m.resume_projector_corners); support::allFinite(d)) fiducial_prev_drawn_ = d;
      fiducial_seq_ = m.resume_seq;
    }
    loss_.reset();
    spdlog::info("fiducial_tracker: templates {} from frame {}{}", m.id, m.seq,
                 tracker_.lowAmbient() ? " (low ambient: fallback normalisation)" : "");
  }

  void onFrame(const frame_t& m, int64_t recv) {
    if (!inbox_.add(m, recv)) return;
    newest_frame_seq_ = std::max(newest_frame_seq_, m.seq);
    pairing_.onFrame(m.seq);
  }

  /// A surface answer is looked at when its frame is here or cannot come
  /// any more (support/surface_pairing.h).
  void onSurfaceAnswer(const surface_t& s) {
    pairing_.onSurface(s, newest_frame_seq_, support::monoUs());
  }

  void onSurface(const surface_t& s) {
    const support::FrameMeta* f = inbox_.find(s.seq);
    if (!f) {
      // Lost, or older than the inbox: the surface tracker is that far behind.
      answer(s, nullptr, fiducial_t::STATUS_FRAME_DROPPED, "no frame");
      return;
    }
    input_utime_ = support::nowUtime();
    lag_.started(f->exposure_utime, f->receive_utime, input_utime_);
    if (s.status == surface_t::STATUS_INIT_OK) {
      fiducial_prev_ = support::toQuad(s.corners);
      fiducial_prev_drawn_ = templates_rect_;  // the first TRACK draws the fiducial at the templates' rectangle
      fiducial_seq_ = s.seq;
      loss_.reset();
      answer(s, f, fiducial_t::STATUS_SKIPPED, "initialised");
      return;
    }
    if (s.status == surface_t::STATUS_SKIPPED) {  // not a fiducial frame (init frames, ...): neither good nor bad
      answer(s, f, fiducial_t::STATUS_SKIPPED, "surface skipped this frame");
      return;
    }
    if (s.status == surface_t::STATUS_FRAME_DROPPED) {
      answer(s, f, fiducial_t::STATUS_FRAME_DROPPED, "surface tracker lost the frame");
      return;
    }
    if (s.status != surface_t::STATUS_TRACKED) {
      answer(s, f, fiducial_t::STATUS_NO_SURFACE, "surface not tracked");
      return;
    }
    if (!tracker_.ready() || s.templates_id != templates_id_) {
      answer(s, f, fiducial_t::STATUS_SKIPPED, "no templates for this surface");
      return;
    }
    if (!support::isFiducialPattern(f->pattern)) {
      answer(s, f, fiducial_t::STATUS_SKIPPED, "not a fiducial frame");
      return;
    }
    const Quad surface_now = support::toQuad(s.corners);
    cv::Mat px = inbox_.acquire(s.seq);
    if (px.empty()) {
      answer(s, f, fiducial_t::STATUS_FRAME_DROPPED, "frame overwritten before it was read");
      return;
    }
    // Drawn somewhere new (a controller back from a stall re-places the
    // fiducial in one step): start where the drawn corners put it.
    const Quad drawn = support::toQuad(f->projector_corners);
    const Quad start = drawn_.start(drawn, fiducial_prev_, fiducial_prev_drawn_);
    const bool roi_ok = roi_.build(px, {&surface_now, &start}, margin_);
    if (!inbox_.release(s.seq)) {
      answer(s, f, fiducial_t::STATUS_FRAME_DROPPED, "frame torn while read");
      return;
    }
    if (!roi_ok) {
      answer(s, f, fiducial_t::STATUS_FAILED, "quad outside the image");
      return;
    }
    if (!inbox_.covers(s.seq, roi_.x0(), roi_.y0(), roi_.width(), roi_.height())) {
      answer(s, f, fiducial_t::STATUS_FRAME_DROPPED, support::kOutsideCropDetail);
      return;
    }
    const esm::Result r = tracker_.track(roi_, support::polarityOf(f->pattern), surface_now, start);
    esm::Result sr;
    sr.status = s.converged ? esm::Status::kConverged : esm::Status::kMaxIterations;
    sr.corners = surface_now;
    sr.residual_rms = s.residual;
    const bool as_drawn = r.ok() && drawn_.asDrawn(r.corners, drawn, DrawnFiducial::kAsDrawnPx);
    loss_.update(sr, r, as_drawn);
    // Only a fiducial that sits on the sheet teaches H_pc: a wrong fiducial
    // lock must not become the reference it is judged by.
    if (r.ok() && loss_.state() == TrackingState::kTracking &&
        cornerRms(surface_now, r.corners) <= tcfg_.loss.max_disagreement_px)
      drawn_.trusted(r.corners, drawn);
    msg_.iterations = static_cast<int16_t>(r.iterations);
    msg_.residual = static_cast<float>(r.residual_rms);
    msg_.converged = r.status == esm::Status::kConverged;
    if (!r.ok() || !support::allFinite(r.corners)) {
      answer(s, f, fiducial_t::STATUS_FAILED, "ESM diverged");
      return;
    }
    fiducial_prev_ = r.corners;
    fiducial_prev_drawn_ = drawn;
    fiducial_seq_ = s.seq;
    support::fromQuad(r.corners, msg_.corners);
    ++tracked_;
    answer(s, f, fiducial_t::STATUS_TRACKED, "");
  }

  void answer(const surface_t& s, const support::FrameMeta* f, int8_t status, const char* detail) {
    msg_.seq = s.seq;
    msg_.exposure_utime = s.exposure_utime;
    const int64_t input_utime = input_utime_ ? input_utime_ : support::nowUtime();
    msg_.templates_id = templates_id_;
    msg_.status = status;
    msg_.detail = detail;
    switch (loss_.state()) {
      case TrackingState::kTracking: msg_.tracking_state = fiducial_t::TRACKING_OK; break;
      case TrackingState::kSuspect: msg_.tracking_state = fiducial_t::TRACKING_SUSPECT; break;
      case TrackingState::kLost: msg_.tracking_state = fiducial_t::TRACKING_LOST; break;
    }
    msg_.polarity = f && f->pattern == frame_t::PATTERN_NOT_F ? 1 : 0;
    std::memcpy(msg_.surface_corners, s.corners, sizeof msg_.surface_corners);
    if (f) std::memcpy(msg_.projector_corners, f->projector_corners, sizeof msg_.projector_corners);
    if (status != fiducial_t::STATUS_TRACKED) {
      msg_.iterations = 0;
      msg_.converged = false;
    }
    // The heartbeat's seq never goes back: a held surface answered late is older.
    out_.publish(msg_, std::max(out_.lastSeq(), s.seq), input_utime);
    input_utime_ = 0;
    publishStateChange();
  }

  void publishStateChange() {
    const TrackingState st = loss_.state();
    if (st == last_state_ && support::monoUs() < status_due_us_) return;
    if (st != last_state_)
      spdlog::info("fiducial_tracker: tracking {} ({})", toString(st), toString(loss_.reason()));
    last_state_ = st;
    status_due_us_ = support::monoUs() + 500000;
    tracking_status_t& t = status_msg_;  // kept: its strings reuse their buffers
    t.utime = support::nowUtime();
    t.service = ctx_.name;
    t.seq = out_.lastSeq();
    t.state = st == TrackingState::kLost      ? tracking_status_t::STATE_LOST
              : st == TrackingState::kSuspect ? tracking_status_t::STATE_SUSPECT
                                              : tracking_status_t::STATE_TRACKING;
    t.reason = toString(loss_.reason());
    t.templates_id = templates_id_;
    t.init_attempts = 0;
    lcm_.publish(ch_.tracking_status, t);
  }

  const support::ServiceContext& ctx_;
  tracking_status_t status_msg_{};
  TrackingConfig tcfg_;
  Channels ch_;
  support::LcmEndpoint lcm_;
  std::optional<support::LcmEndpoint> frames_lcm_;  ///< transport.mode inline: the bulk URL
  support::Heartbeat heartbeat_;
  support::StampedPublisher<fiducial_t> out_;
  support::FrameInbox inbox_;
  support::FrameLag lag_;
  FrameRoi roi_;
  FiducialTracker tracker_;
  LossDetector loss_;
  DrawnFiducial drawn_;  ///< H_pc of the sheet: where a fiducial drawn somewhere is seen
  fiducial_t msg_{};
  support::SurfacePairing pairing_;
  int64_t newest_frame_seq_ = -1;
  int64_t latest_request_ = -1;  ///< newest MODE_INIT request id seen
  int margin_ = 24;
  int64_t templates_id_ = -1;
  Quad fiducial_prev_{};
  std::optional<Quad> fiducial_prev_drawn_;  ///< projector px where fiducial_prev_ was drawn, if known
  Quad templates_rect_{};       ///< the templates' projector rectangle
  int64_t fiducial_seq_ = -1;
  int64_t input_utime_ = 0, tracked_ = 0;
  TrackingState last_state_ = TrackingState::kTracking;
  int64_t status_due_us_ = 0;
};

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) {
  return stickies::support::runService("fiducial_tracker", argc, argv, [](const stickies::support::ServiceContext& ctx) {
    stickies::FiducialService s(ctx);
    return s.run();
  });
}
