// stickies-surface-tracker: initialisation and surface tracking (DESIGN
// sec. 5). Answers every STICKIES_FRAME with one STICKIES_SURFACE; what it
// answers, and when it initialises, re-acquires or resumes, is decided by
// surface_tracker_logic.h (without LCM or a clock, so that tests reach every
// decision); this file wires it to LCM and the clock, and publishes
// STICKIES_TRACKING_STATUS every 500 ms and at once when the state changes.
#include <optional>
#include <utility>

#include <opencv2/core.hpp>

#include <spdlog/spdlog.h>

#include "stickies/fiducial_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/surface_t.hpp"
#include "stickies/templates_t.hpp"
#include "stickies/tracking_status_t.hpp"
#include "support/clock.h"
#include "support/convert.h"
#include "support/frame_lag.h"
#include "support/frame_source.h"
#include "support/latest_frame.h"
#include "support/lcm_node.h"
#include "support/service_main.h"
#include "support/stamped_publisher.h"
#include "surface_tracker_logic.h"
#include "tracking/init_warm_up.h"
#include "tracking/reacquire_near.h"

namespace stickies {
namespace {

surface_tracker::Now now() { return {support::monoUs(), support::nowUtime()}; }

/// The logic's answers, stamped and published. The heartbeat counts from
/// the logic (answered(), lastSeq()), which also reports them in its status.
class LcmOutput : public surface_tracker::SurfaceTrackerOutput {
 public:
  LcmOutput(support::LcmEndpoint& lcm, const Channels& ch) : surface_(lcm, ch.surface), templates_(lcm, ch.templates) {}
  void surface(surface_t& m) override { surface_.publish(m, m.seq); }
  void templates(templates_t& m) override { templates_.publish(m, m.seq); }

 private:
  support::StampedPublisher<surface_t> surface_;
  support::StampedPublisher<templates_t> templates_;
};

class SurfaceService {
 public:
  explicit SurfaceService(const support::ServiceContext& ctx)
      : ctx_(ctx),
        cfg_(surface_tracker::parseSurfaceTrackerConfig(ctx.root)),
        ch_(parseChannels(ctx.root)),
        lcm_(support::parseLcmUrls(ctx.root).control),
        heartbeat_(lcm_, ch_.heartbeat, ctx.name),
        out_(lcm_, ch_),
        logic_(cfg_, out_, support::nowUtime() * 1000, &support::monoUs) {
    // OpenCV's thread pool (the initialiser's blur and ArUco detection) on a
    // 2-core machine shared with the whole loop: workers wake late and fight
    // the other services. surface_tracker.opencv_threads (default 1).
    const int threads = ctx.root.sectionOr("surface_tracker").get<int>("opencv_threads", 1);
    if (threads < 0) throw ConfigError(ctx.root.sectionOr("surface_tracker").where("opencv_threads") + ": must be >= 0");
    cv::setNumThreads(threads);
    // Inline pixels come on the bulk URL (support/frame_source.h).
    if (support::framesOnBulk(ctx.root))
      frames_lcm_.emplace(support::parseLcmUrls(ctx.root).bulk, support::kFramesLocalBus);
    newest_only_ = support::newestFrameOnly(ctx.root);
    latest_.keepWithin(support::newestFrameKeepUs(ctx.root));
    // Only fiducial frames while tracking may be superseded: an init set is
    // four consecutive frames, each of them needed.
    (frames_lcm_ ? *frames_lcm_ : lcm_).subscribe<frame_t>(ch_.frame, [this](const frame_t& m, int64_t rt) {
      if (newest_only_) latest_.reserve(m.data.size());  // sized at the first (whole) frame, long before it keeps any
      if (newest_only_ && logic_.initialised() && support::isFiducialPattern(m.pattern)) {
        latest_.put(m, rt);
        return;
      }
      // An init frame while tracking answers a request that can still wait
      // on the control socket: frames and requests come on two sockets, and
      // handled now the frame would be skipped and the re-acquisition's WHITE
      // frame lost (the projector then shows the markers). It is handled
      // after this turn, once the control URL is drained (run()).
      if (logic_.initialised() && support::isInitPattern(m.pattern) && !deferred_) {
        deferred_.emplace(m, rt);
        ++deferred_frames_;
        return;
      }
      latest_.take(on_frame_);
      takeDeferred();
      onFrame(m, rt);
    });
    lcm_.subscribe<fiducial_t>(ch_.fiducial, [this](const fiducial_t& m, int64_t) { logic_.onFiducial(m, now()); });
    lcm_.subscribe<mode_t>(ch_.mode, [this](const mode_t& m, int64_t) { logic_.onMode(m); });
    lcm_.subscribe<templates_t>(ch_.templates, [this](const templates_t& m, int64_t) { logic_.onTemplates(m); });
  }

  int run() {
    // Before the first dispatch, which is where a spare waits for promotion.
    const int64_t t0 = support::monoUs();
    const bool warm = warmUpReacquisition();
    const int64_t t1 = support::monoUs();
    const bool init_warm = warmUpInitialiser(cfg_.tracking.init);
    spdlog::info("surface_tracker: re-acquisition warmed up in {:.1f} ms{}, the initialiser in {:.1f} ms{}",
                 (t1 - t0) / 1000.0, warm ? "" : " (the synthetic scene was not found: check the build)",
                 (support::monoUs() - t1) / 1000.0, init_warm ? "" : " (its marker was not found: check tracking.init)");
    spdlog::info("surface_tracker: waiting for init frames on {}", ch_.frame);
    while (!ctx_.stopRequested()) {
      // One kept frame a turn, the fiducial answers drained between them: no wait while frames are kept.
      const int timeout_ms = latest_.kept() > 0 ? 0 : logic_.waiting() ? 1 : 20;
      frames_lcm_ ? support::handleBoth(*frames_lcm_, lcm_, timeout_ms) : lcm_.handle(timeout_ms);
      latest_.take(on_frame_);
      if (deferred_) {
        lcm_.drain();
        takeDeferred();
      }
      logic_.tick(now());
      heartbeat_.tick(logic_.answered(), logic_.lastSeq());
      publishStatusIfDue();
    }
    spdlog::info("surface_tracker: {} frames, {} initialisations ({} of them re-acquisitions, {} near the "
                 "prediction, {} WHITE frames searched in vain), {} fiducial waits timed out, {} frames dropped, {} "
                 "outside the region of interest; lock ncc min {:.3f}, {} doubtful frames, {} wrong locks", logic_.answered(),
                 logic_.initialisations(), logic_.reacquired(), logic_.reacquiredNear(), logic_.reacquireMisses(),
                 logic_.fiducialWaitsTimedOut(), logic_.framesDropped(), logic_.framesOutsideCrop(),
                 logic_.minLockNcc(), logic_.doubtfulLockFrames(), logic_.wrongLocks());
    spdlog::info("surface_tracker: frame lag, {}; {} superseded (at most {} arrived between two frames handled)",
                 lag_.summary(), latest_.superseded(), latest_.maxBurst());
    spdlog::info("surface_tracker: {} init frames came while tracking and waited for the control URL; {} of them "
                 "answered a request heard only then", deferred_frames_, deferred_answered_);
    return 0;
  }

 private:
  void onFrame(const frame_t& m, int64_t receive_utime) {
    const surface_tracker::Now t = now();
    lag_.started(m.exposure_utime, receive_utime, t.utime);
    logic_.onFrame(m, receive_utime, t);
  }

  void takeDeferred() {
    if (!deferred_) return;
    const std::pair<frame_t, int64_t> d = std::move(*deferred_);
    deferred_.reset();
    // It came while tracking: not tracking now means a request was heard meanwhile.
    if (!logic_.initialised()) ++deferred_answered_;
    onFrame(d.first, d.second);
  }

  void publishStatusIfDue() {
    const int64_t t = support::monoUs();
    if (logic_.takeStatusChange()) status_due_us_ = 0;
    if (t < status_due_us_) return;
    status_due_us_ = t + 500000;
    tracking_status_t s = logic_.status();
    s.utime = support::nowUtime();
    s.service = ctx_.name;
    lcm_.publish(ch_.tracking_status, s);
  }

  const support::ServiceContext& ctx_;
  surface_tracker::SurfaceTrackerConfig cfg_;
  Channels ch_;
  support::LcmEndpoint lcm_;
  std::optional<support::LcmEndpoint> frames_lcm_;  ///< transport.mode inline: the bulk URL
  std::optional<std::pair<frame_t, int64_t>> deferred_;  ///< an init frame that came while tracking, with its receive time
  int64_t deferred_frames_ = 0, deferred_answered_ = 0;  ///< such frames; of them, used for a request heard in the drain
  support::Heartbeat heartbeat_;
  LcmOutput out_;
  surface_tracker::SurfaceTrackerLogic logic_;
  bool newest_only_ = false;  ///< transport.newest_frame_only (inline)
  support::LatestFrame latest_{[this](const frame_t& m, int64_t) { logic_.onFrameSuperseded(m, now()); }};
  support::LatestFrame::Handler on_frame_{[this](const frame_t& m, int64_t rt) { onFrame(m, rt); }};
  support::FrameLag lag_;
  int64_t status_due_us_ = 0;
};

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) {
  return stickies::support::runService("surface_tracker", argc, argv, [](const stickies::support::ServiceContext& ctx) {
    stickies::SurfaceService s(ctx);
    return s.run();
  });
}
