// stickies-projector: the last gate before light. Every STICKIES_PROJECTOR_CMD
// is checked (command_check.h: finite, convex, inside the projector image,
// content homography consistent with the corners); a rejected command is
// counted and replaced by HOLD, so the device keeps its last good state and
// lock-step peers are still answered. Accepted commands go to the backend,
// then STICKIES_PROJECTOR_STATE reports them with the time they left.
//
// At start the projector shows the init frames at projector.init_rect_px
// (the user's rectangle), announced until the first command arrives. In
// real time it first listens for projector.startup_quiet_ms (100): a
// projector restarted under a running loop hears commands at once and must
// not flash init frames over the tracked surface.
// Watchdogs (off in lock-step, where wall time means nothing; 0 = off): in
// TRACK mode, no command for projector.hide_after_ms (10) hides the content
// and keeps the fiducial where it is, so a dead or hung peer never leaves
// stale content on a moving sheet while the trackers can still find the
// fiducial when it is back; no command for projector.watchdog_ms (100)
// blanks everything (the vision side is gone).
#include <algorithm>

#include <spdlog/spdlog.h>

#include "command_check.h"
#include "projector_backend.h"
#include "stickies/mode_t.hpp"
#include "stickies/projector_state_t.hpp"
#include "support/clock.h"
#include "support/convert.h"
#include "support/projector_geometry.h"
#include "support/lcm_node.h"
#include "support/service_main.h"
#include "util/loop_mode.h"

namespace stickies {
namespace {

struct ProjectorConfig {
  projector::CommandLimits limits;
  Quad init_rect{};  ///< projector.init_rect_px (support/projector_geometry.h)
  double watchdog_ms = 100;
  double hide_after_ms = 10;
  double startup_quiet_ms = 0;  ///< listen this long for commands before announcing the init frames
};

ProjectorConfig parseProjectorConfig(const Config& root) {
  ProjectorConfig c;
  const Config p = root.sectionOr("projector");
  const svc::ProjectorGeometry g = svc::parseProjectorGeometry(root);
  c.limits.width_px = g.width_px;
  c.limits.height_px = g.height_px;
  c.init_rect = g.init_rect;
  c.limits.margin_px = p.get<double>("margin_px", c.limits.margin_px);
  c.limits.max_condition = p.get<double>("max_condition", c.limits.max_condition);
  if (!(c.limits.max_condition == 0 || c.limits.max_condition >= 1))
    throw ConfigError(p.where("max_condition") + ": must be >= 1 (0 = off)");
  c.limits.max_corner_step_px = p.get<double>("max_corner_step_px", c.limits.max_corner_step_px);
  if (!(c.limits.max_corner_step_px >= 0)) throw ConfigError(p.where("max_corner_step_px") + ": must be >= 0 (0 = off)");
  const bool lockstep = parseLoopMode(root) == LoopMode::kLockstep;
  c.watchdog_ms = p.get<double>("watchdog_ms", c.watchdog_ms);
  if (!(c.watchdog_ms >= 0)) throw ConfigError(p.where("watchdog_ms") + ": must be >= 0");
  c.hide_after_ms = p.get<double>("hide_after_ms", c.hide_after_ms);
  if (!(c.hide_after_ms >= 0)) throw ConfigError(p.where("hide_after_ms") + ": must be >= 0");
  c.startup_quiet_ms = p.get<double>("startup_quiet_ms", lockstep ? 0.0 : 100.0);
  if (!(c.startup_quiet_ms >= 0)) throw ConfigError(p.where("startup_quiet_ms") + ": must be >= 0");
  if (lockstep) c.watchdog_ms = c.hide_after_ms = 0;  // wall time means nothing in lock-step
  return c;
}

class ProjectorService {
 public:
  explicit ProjectorService(const svc::ServiceContext& ctx)
      : ctx_(ctx),
        cfg_(parseProjectorConfig(ctx.root)),
        ch_(parseChannels(ctx.root)),
        lcm_(svc::parseLcmUrls(ctx.root).control),
        heartbeat_(lcm_, ch_.heartbeat, ctx.name),
        backend_(projector::makeProjectorBackend(ctx.root.sectionOr("projector"), lcm_, ch_)),
        gate_(cfg_.limits) {
    lcm_.subscribe<projector_cmd_t>(ch_.projector_cmd, [this](const projector_cmd_t& m, int64_t) { onCommand(m); });
    lcm_.subscribe<mode_t>(ch_.mode, [this](const mode_t& m, int64_t) { onMode(m); });
    state_.cmd_seq = -1;
    state_.mode = projector_cmd_t::MODE_BLANK;  // what a device shows before its first command
    state_.binary_frame = -1;
  }

  int run() {
    spdlog::info("projector: backend {}, init rectangle at ({:.1f}, {:.1f}), content hidden after {} ms and blanked "
                 "after {} ms without commands", backend_->describe(), cfg_.init_rect[0].x(), cfg_.init_rect[0].y(),
                 cfg_.hide_after_ms, cfg_.watchdog_ms);
    int64_t next_announce = svc::monoUs() + static_cast<int64_t>(cfg_.startup_quiet_ms * 1000.0);
    while (!ctx_.stopRequested()) {
      const int64_t now = svc::monoUs();
      if (state_.received == 0 && now >= next_announce) {
        sendStartup();
        next_announce = now + 500000;
      }
      // Once per silence: a backend that refuses the BLANK (usb board unplugged)
      // leaves the mode at TRACK, and this must not fire on every loop turn.
      const int64_t silent_us = now - last_command_us_;
      if (cfg_.hide_after_ms > 0 && contentShown() && silent_us > static_cast<int64_t>(cfg_.hide_after_ms * 1000)) {
        if (state_.hidden < 10 || state_.hidden % 1000 == 0)
          spdlog::info("projector: no command for {} ms: content hidden, fiducial kept", cfg_.hide_after_ms);
        ++state_.hidden;
        showFiducialOnly();
      }
      if (cfg_.watchdog_ms > 0 && state_.mode == projector_cmd_t::MODE_TRACK && !watchdog_fired_ &&
          silent_us > static_cast<int64_t>(cfg_.watchdog_ms * 1000)) {
        spdlog::warn("projector: no command for {} ms: content blanked", cfg_.watchdog_ms);
        sendLocal(projector_cmd_t::MODE_BLANK, -2);
        ++state_.blanked;
        watchdog_fired_ = true;
      }
      lcm_.handle(waitMs(now));
      backend_->poll();
      heartbeat_.tick(state_.received, state_.cmd_seq);
    }
    // Stopped (a restart, the end of a run): the content must not outlive its
    // service on a device that keeps the last state. Real time only: a
    // lock-step run stops only at its end.
    if (cfg_.hide_after_ms > 0 && contentShown()) showFiducialOnly();
    spdlog::info("projector: {} received, {} applied, {} rejected, {} blanked by the watchdog, {} stale TRACK held "
                 "during re-initialisation", state_.received, state_.applied, state_.rejected, state_.blanked,
                 held_for_init_);
    spdlog::info("projector: rejected by reason: geometry {}, conditioning {}, speed {}, request {}; largest corner "
                 "step accepted {:.2f} px/frame (limit {}), largest condition {:.2f} (limit {})",
                 state_.rejected_geometry, state_.rejected_conditioning, state_.rejected_speed,
                 state_.rejected_request, gate_.maxStepSeen(), cfg_.limits.max_corner_step_px,
                 gate_.maxConditionSeen(), cfg_.limits.max_condition);
    return 0;
  }

 private:
  /// TRACK content is up on the device.
  bool contentShown() const {
    return state_.mode == projector_cmd_t::MODE_TRACK && have_last_track_ && !last_track_.content_hidden;
  }

  /// The last TRACK state's fiducial, its content hidden (a local command).
  void showFiducialOnly() {
    projector_cmd_t c = last_track_;
    c.seq = -2;
    c.request_id = -1;
    c.content_hidden = true;
    c.publish_utime = c.input_utime = svc::nowUtime();
    forward(c);
  }

  /// How long the event loop may sleep: until the next watchdog could fire
  /// (1 ms granularity), at most 20 ms.
  int waitMs(int64_t now) const {
    int64_t wait_us = 20000;
    const int64_t since = now - last_command_us_;
    for (double ms : {cfg_.hide_after_ms, cfg_.watchdog_ms})
      if (ms > 0) {
        const int64_t left = static_cast<int64_t>(ms * 1000) - since;
        if (left > 0) wait_us = std::min(wait_us, left);
      }
    return static_cast<int>(std::max<int64_t>(1, (wait_us + 999) / 1000));
  }

  void sendStartup() {
    projector_cmd_t c{};
    c.seq = -1;
    c.mode = projector_cmd_t::MODE_INIT;
    c.request_id = -1;
    svc::fromQuad(cfg_.init_rect, c.init_rect);
    svc::fromMat3(Mat3::Identity(), c.content_h);
    c.publish_utime = c.input_utime = c.exposure_utime = svc::nowUtime();
    forward(c);
  }

  void sendLocal(int8_t mode, int64_t seq) {
    projector_cmd_t c{};
    c.seq = seq;
    c.mode = mode;
    c.request_id = -1;
    svc::fromQuad(cfg_.init_rect, c.init_rect);
    svc::fromMat3(Mat3::Identity(), c.content_h);
    c.publish_utime = c.input_utime = c.exposure_utime = svc::nowUtime();
    forward(c);
  }

  void onMode(const mode_t& m) {
    gate_.noteRequest(m.request_id);
    if (m.mode == mode_t::MODE_BLANK) {
      sendLocal(projector_cmd_t::MODE_BLANK, -2);
    } else if (m.mode == mode_t::MODE_INIT) {
      if (m.request_id >= 0 && m.request_id <= init_request_) return;  // a repeat or an older request
      // Until the controller answers this request (its first TRACK after the
      // new templates carries the request id), TRACK commands are stale: they
      // were computed before the request and would end the init frames early
      // (seen in real time: the first attempt never got its four frames).
      initialising_ = true;
      init_request_ = std::max(init_request_, m.request_id);
      const Quad r = svc::toQuad(m.rect);
      QuadLimits q;
      q.image_width = cfg_.limits.width_px;
      q.image_height = cfg_.limits.height_px;
      projector_cmd_t c{};
      c.seq = -2;
      c.mode = projector_cmd_t::MODE_INIT;
      c.request_id = m.request_id;
      svc::fromQuad(checkQuad(r, q) == QuadStatus::kOk ? r : cfg_.init_rect, c.init_rect);
      svc::fromMat3(Mat3::Identity(), c.content_h);
      c.publish_utime = c.input_utime = c.exposure_utime = svc::nowUtime();
      forward(c);
    }
  }

  void onCommand(const projector_cmd_t& m) {
    ++state_.received;
    last_command_us_ = svc::monoUs();
    if (watchdog_fired_ && state_.mode == projector_cmd_t::MODE_BLANK && have_last_track_ && !initialising_) {
      // Commands are back after a silence that blanked the content: show the
      // last fiducial again, so the trackers have one to find (the
      // controller only holds until they do; measured: a restarted surface
      // tracker under one_for_one never resumed while the content stayed
      // blank). Not its content: the sheet may have moved since.
      showFiducialOnly();
      spdlog::info("projector: commands are back: last fiducial shown again, content hidden until tracked");
    }
    watchdog_fired_ = false;
    const std::string why = gate_.check(m);
    if (!why.empty()) {
      ++state_.rejected;
      state_.rejected_geometry = gate_.rejected(projector::Reject::kGeometry);
      state_.rejected_conditioning = gate_.rejected(projector::Reject::kConditioning);
      state_.rejected_speed = gate_.rejected(projector::Reject::kSpeed);
      state_.rejected_request = gate_.rejected(projector::Reject::kRequest);
      state_.last_reject = why;
      if (state_.rejected < 10 || state_.rejected % 1000 == 0)
        spdlog::warn("projector: command of frame {} rejected: {}", m.seq, why);
      held_ = m;
      held_.mode = projector_cmd_t::MODE_HOLD;  // answered, but nothing changes
      // The rejected geometry (NaN, a bow-tie, a jump) never reaches the
      // backend, not even in a HOLD: it carries the last forwarded state's.
      std::memcpy(held_.fiducial_corners, out_.fiducial_corners, sizeof held_.fiducial_corners);
      std::memcpy(held_.content_h, out_.content_h, sizeof held_.content_h);
      std::memcpy(held_.init_rect, out_.init_rect, sizeof held_.init_rect);
      std::memcpy(held_.goal_corners, out_.goal_corners, sizeof held_.goal_corners);
      if (!initialising_ && contentShown() && m.mode == projector_cmd_t::MODE_TRACK) {
        // A TRACK the gate refuses says the loop is off (measured: the law
        // chasing a sheet that had left, 40+ px per frame): its content must
        // not stay up either. The last accepted fiducial, content hidden,
        // answers the frame. (Not while init frames are up: a TRACK would
        // end them.)
        held_ = last_track_;
        held_.seq = m.seq;
        held_.exposure_utime = m.exposure_utime;
        held_.input_utime = m.input_utime;
        held_.publish_utime = m.publish_utime;
        held_.request_id = -1;
        held_.content_hidden = true;
      }
      forward(held_);
      return;
    }
    if (initialising_ && m.mode == projector_cmd_t::MODE_TRACK) {
      if (m.request_id != init_request_) {
        ++held_for_init_;
        held_ = m;
        held_.mode = projector_cmd_t::MODE_HOLD;
        forward(held_);
        return;
      }
      initialising_ = false;  // the answer to the request: tracking again
    }
    forward(m);
  }

  void forward(const projector_cmd_t& m) {
    out_ = m;
    out_.forward_utime = svc::nowUtime();
    if (!backend_->apply(out_)) return;
    gate_.applied(m);
    if (m.seq >= 0 || m.mode != projector_cmd_t::MODE_HOLD) ++state_.applied;
    if (m.mode != projector_cmd_t::MODE_HOLD) state_.mode = m.mode;
    if (m.mode == projector_cmd_t::MODE_TRACK) {
      std::memcpy(state_.fiducial_corners, m.fiducial_corners, sizeof state_.fiducial_corners);
      last_track_ = m;
      have_last_track_ = true;
    }
    state_.cmd_seq = m.seq;
    state_.cmd_exposure_utime = m.exposure_utime;
    state_.cmd_forward_utime = out_.forward_utime;
    state_.binary_frame = backend_->binaryFrame();
    state_.utime = svc::nowUtime();
    lcm_.publish(ch_.projector_state, state_);
  }

  const svc::ServiceContext& ctx_;
  ProjectorConfig cfg_;
  Channels ch_;
  svc::LcmEndpoint lcm_;
  svc::Heartbeat heartbeat_;
  std::unique_ptr<projector::ProjectorBackend> backend_;
  projector::CommandGate gate_;
  projector_state_t state_{};
  projector_cmd_t out_{}, held_{};
  int64_t last_command_us_ = 0;
  bool initialising_ = false;     ///< a MODE_INIT request is showing its init frames
  projector_cmd_t last_track_{};  ///< the last TRACK command applied
  bool have_last_track_ = false;
  int64_t init_request_ = -1;     ///< the newest MODE_INIT request id
  int64_t held_for_init_ = 0;     ///< stale TRACK commands held while initialising
  bool watchdog_fired_ = false;  // blanked for the current silence already
};

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) {
  return stickies::svc::runService("projector", argc, argv, [argv](const stickies::svc::ServiceContext& ctx) {
    // Before anything opens a socket: the window backend is another binary.
    if (stickies::projector::needsWindowBinary(ctx.root.sectionOr("projector")))
      stickies::projector::execWindowProjector(argv);
    stickies::ProjectorService s(ctx);
    return s.run();
  });
}
