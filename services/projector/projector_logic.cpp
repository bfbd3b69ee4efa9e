#include "projector_logic.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <spdlog/spdlog.h>

#include "support/convert.h"

namespace stickies::projector {

ProjectorLogic::ProjectorLogic(const ProjectorConfig& config, ProjectorDevice& device)
    : cfg_(config), device_(device), gate_(config.limits) {
  state_.cmd_seq = -1;
  state_.mode = projector_cmd_t::MODE_BLANK;  // what a device shows before its first command
  state_.binary_frame = -1;
}

void ProjectorLogic::start(const Now& now) {
  next_announce_us_ = now.mono_us + static_cast<int64_t>(cfg_.startup_quiet_ms * 1000.0);
}

bool ProjectorLogic::contentShown() const {
  return state_.mode == projector_cmd_t::MODE_TRACK && have_last_track_ && !last_track_.content_hidden;
}

void ProjectorLogic::tick(const Now& now) {
  if (state_.received == 0 && now.mono_us >= next_announce_us_) {
    projector_cmd_t c = local(projector_cmd_t::MODE_INIT, -1, now);
    forward(c);
    next_announce_us_ = now.mono_us + 500000;
  }
  // Once per silence: a device that refuses the BLANK (usb board unplugged)
  // leaves the mode at TRACK, and this must not fire on every loop turn.
  const int64_t silent_us = now.mono_us - last_command_us_;
  if (const int64_t hide_us = hideAfterUs(); hide_us > 0 && contentShown() && silent_us > hide_us) {
    if (state_.hidden < 10 || state_.hidden % 1000 == 0)
      spdlog::info("projector: no command for {} ms (content moving {:.1f} px per frame): content hidden, fiducial "
                   "kept", hide_us / 1000.0, content_speed_px_);
    ++state_.hidden;
    showFiducialOnly(now);
  }
  if (cfg_.watchdog_ms > 0 && state_.mode == projector_cmd_t::MODE_TRACK && !watchdog_fired_ &&
      silent_us > static_cast<int64_t>(cfg_.watchdog_ms * 1000)) {
    spdlog::warn("projector: no command for {} ms: content blanked", cfg_.watchdog_ms);
    forward(local(projector_cmd_t::MODE_BLANK, -2, now));
    ++state_.blanked;
    watchdog_fired_ = true;
  }
}

void ProjectorLogic::stop(const Now& now) {
  // Real time only: a lock-step run (watchdogs off) stops only at its end.
  if (cfg_.hide_after_ms > 0 && contentShown()) showFiducialOnly(now);
}

int64_t ProjectorLogic::hideAfterUs() const {
  if (!(cfg_.hide_after_ms > 0)) return 0;
  double ms = cfg_.hide_after_ms;
  if (cfg_.hide_moving_after_ms > 0 && content_speed_px_ > cfg_.moving_px) ms = std::min(ms, cfg_.hide_moving_after_ms);
  return static_cast<int64_t>(ms * 1000);
}

int ProjectorLogic::waitMs(int64_t mono_us) const {
  int64_t wait_us = 20000;
  const int64_t since = mono_us - last_command_us_;
  for (int64_t limit_us : {hideAfterUs(), static_cast<int64_t>(cfg_.watchdog_ms * 1000)})
    if (limit_us > 0) {
      const int64_t left = limit_us - since;
      if (left > 0) wait_us = std::min(wait_us, left);
    }
  return static_cast<int>(std::max<int64_t>(1, (wait_us + 999) / 1000));
}

void ProjectorLogic::showFiducialOnly(const Now& now) {
  projector_cmd_t c = last_track_;
  c.seq = -2;
  c.request_id = -1;
  c.content_hidden = true;
  c.publish_utime = c.input_utime = now.utime;
  forward(c);
}

projector_cmd_t ProjectorLogic::local(int8_t mode, int64_t seq, const Now& now) const {
  projector_cmd_t c{};
  c.seq = seq;
  c.mode = mode;
  c.request_id = -1;
  support::fromQuad(cfg_.init_rect, c.init_rect);
  support::fromMat3(Mat3::Identity(), c.content_h);
  c.publish_utime = c.input_utime = c.exposure_utime = now.utime;
  return c;
}

void ProjectorLogic::onMode(const mode_t& m, const Now& now) {
  gate_.noteRequest(m.request_id);
  if (m.mode == mode_t::MODE_BLANK) {
    forward(local(projector_cmd_t::MODE_BLANK, -2, now));
  } else if (m.mode == mode_t::MODE_INIT) {
    if (m.request_id >= 0 && m.request_id <= init_request_) return;  // a repeat or an older request
    // Until the controller answers this request (its first TRACK after the
    // new templates carries the request id), TRACK commands are stale: they
    // were computed before the request and would end the init frames early.
    initialising_ = true;
    init_request_ = std::max(init_request_, m.request_id);
    const Quad r = support::toQuad(m.rect);
    QuadLimits q;
    q.image_width = cfg_.limits.width_px;
    q.image_height = cfg_.limits.height_px;
    projector_cmd_t c = local(projector_cmd_t::MODE_INIT, -2, now);
    c.request_id = m.request_id;
    if (checkQuad(r, q) == QuadStatus::kOk) support::fromQuad(r, c.init_rect);
    forward(c);
  }
}

void ProjectorLogic::onCommand(const projector_cmd_t& m, const Now& now) {
  ++state_.received;
  last_command_us_ = now.mono_us;
  if (watchdog_fired_ && state_.mode == projector_cmd_t::MODE_BLANK && have_last_track_ && !initialising_) {
    // Commands are back after a silence that blanked the content: the last
    // fiducial again, so the trackers have one to find (the controller only
    // holds until they do). Not its content: the sheet may have moved since.
    showFiducialOnly(now);
    spdlog::info("projector: commands are back: last fiducial shown again, content hidden until tracked");
  }
  watchdog_fired_ = false;
  const std::string why = gate_.check(m);
  if (!why.empty()) {
    ++state_.rejected;
    state_.rejected_geometry = gate_.rejected(Reject::kGeometry);
    state_.rejected_conditioning = gate_.rejected(Reject::kConditioning);
    state_.rejected_speed = gate_.rejected(Reject::kSpeed);
    state_.rejected_request = gate_.rejected(Reject::kRequest);
    state_.last_reject = why;
    if (state_.rejected < 10 || state_.rejected % 1000 == 0)
      spdlog::warn("projector: command of frame {} rejected: {}", m.seq, why);
    projector_cmd_t held = m;
    held.mode = projector_cmd_t::MODE_HOLD;  // answered, but nothing changes
    // The rejected geometry (NaN, a bow-tie, a jump) never reaches the
    // device, not even in a HOLD: it carries the last forwarded state's.
    std::memcpy(held.fiducial_corners, out_.fiducial_corners, sizeof held.fiducial_corners);
    std::memcpy(held.content_h, out_.content_h, sizeof held.content_h);
    std::memcpy(held.init_rect, out_.init_rect, sizeof held.init_rect);
    std::memcpy(held.goal_corners, out_.goal_corners, sizeof held.goal_corners);
    if (!initialising_ && contentShown() && m.mode == projector_cmd_t::MODE_TRACK) {
      // A TRACK the gate refuses says the loop is off (the law chasing a
      // sheet that has left): its content must not stay up either. The last
      // accepted fiducial, content hidden, answers the frame. (Not while init
      // frames are up: a TRACK would end them.)
      held = last_track_;
      held.seq = m.seq;
      held.exposure_utime = m.exposure_utime;
      held.input_utime = m.input_utime;
      held.publish_utime = m.publish_utime;
      held.request_id = -1;
      held.content_hidden = true;
    }
    forward(held);
    return;
  }
  if (initialising_ && m.mode == projector_cmd_t::MODE_TRACK) {
    if (m.request_id != init_request_) {
      ++held_for_init_;
      projector_cmd_t held = m;
      held.mode = projector_cmd_t::MODE_HOLD;
      forward(held);
      return;
    }
    initialising_ = false;  // the answer to the request: tracking again
  }
  forward(m);
}

void ProjectorLogic::forward(const projector_cmd_t& m) {
  out_ = m;
  if (!device_.apply(out_)) return;
  gate_.applied(m);
  if (m.seq >= 0 || m.mode != projector_cmd_t::MODE_HOLD) ++state_.applied;
  if (m.mode != projector_cmd_t::MODE_HOLD) state_.mode = m.mode;
  if (m.mode == projector_cmd_t::MODE_TRACK) {
    // The speed from two loop commands of known frames (the projector's own have seq < 0).
    content_speed_px_ = 0;
    if (have_last_track_ && m.seq > last_track_.seq && last_track_.seq >= 0)
      content_speed_px_ =
          maxCornerDistance(support::toQuad(m.fiducial_corners), support::toQuad(last_track_.fiducial_corners)) /
          static_cast<double>(m.seq - last_track_.seq);
    if (!std::isfinite(content_speed_px_)) content_speed_px_ = 0;
    std::memcpy(state_.fiducial_corners, m.fiducial_corners, sizeof state_.fiducial_corners);
    last_track_ = m;
    have_last_track_ = true;
  }
  state_.cmd_seq = m.seq;
  state_.cmd_exposure_utime = m.exposure_utime;
  state_.cmd_forward_utime = out_.forward_utime;
  device_.report(state_);
}

}  // namespace stickies::projector
