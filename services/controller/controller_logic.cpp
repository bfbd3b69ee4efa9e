#include "controller_logic.h"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "geometry/homography.h"
#include "support/convert.h"

namespace stickies::controller {

namespace {

/// The command's way from the controller to the device (controller ->
/// projector -> rig), us: 0.1-0.2 ms at p50 on this machine (docs/realtime.md).
constexpr double kForwardUs = 200.0;

}  // namespace

ControllerLogic::ControllerLogic(const control::ControllerConfig& config, const QuadLimits& limits)
    : ctl_(control::makeController(config)),
      timing_(config.learn_horizon ? std::optional<control::DisplayTiming>(
                                         std::in_place, std::max(0.0, config.horizon_frames - 0.5), kForwardUs)
                                   : std::nullopt),
      limits_(limits),
      hide_drift_px_(config.hide_drift_px),
      show_within_px_(config.show_within_px),
      hide_misaligned_px_(config.hide_misaligned_px),
      hide_content_(config.hide_content),
      seq_restart_frames_(config.seq_restart_frames) {}

void ControllerLogic::noteSurface(int64_t seq, const Quad& surface_cam) {
  if (last_surface_seq_ >= 0 && seq > last_surface_seq_)
    surface_speed_px_ = maxCornerDistance(surface_cam, last_surface_) / static_cast<double>(seq - last_surface_seq_);
  last_surface_ = surface_cam;
  last_surface_seq_ = seq;
}

void ControllerLogic::restartSeq(int64_t seq) {
  spdlog::info("controller: frame {} is more than {} frames before frame {}: the camera's count restarted, a new "
               "seq origin", seq, seq_restart_frames_, last_update_seq_);
  ++seq_restarts_;
  last_update_seq_ = seq - 1;
  last_surface_seq_ = -1;
  if (timing_) timing_->restartSeq();
}

const projector_cmd_t& ControllerLogic::untrusted(const fiducial_t& f, const Quad& goal) {
  if (hide_content_ && !hidden_) {
    const double held = static_cast<double>(std::max<int64_t>(0, f.seq - last_update_seq_)) + 1.0;
    if (f.tracking_state == fiducial_t::TRACKING_LOST || surface_speed_px_ * held > hide_drift_px_) {
      hidden_ = true;
      spdlog::debug("controller: frame {}: content hidden ({})", f.seq,
                    f.tracking_state == fiducial_t::TRACKING_LOST ? "lost" : "untracked on a moving sheet");
    }
  }
  // Hidden: a TRACK of the fiducial where it is, content off (sent again each
  // frame, so a command lost on the way does not leave the content up).
  return command(hidden_ ? projector_cmd_t::MODE_TRACK : projector_cmd_t::MODE_HOLD, commanded_, goal);
}

void ControllerLogic::onMode(const mode_t& m) {
  if (m.mode != mode_t::MODE_TRACK) tracking_ = false;  // INIT / BLANK: hold until new templates
  if (m.mode == mode_t::MODE_INIT) latest_request_ = std::max(latest_request_, m.request_id);
}

void ControllerLogic::onTemplates(const templates_t& m) {
  if (tracking_ && m.id == templates_id_) return;  // republished: nothing new
  if (m.request_id < latest_request_) {
    // An answer to an older re-init request than the last one seen: the
    // supervisor ignores it too, and a newer answer is on its way.
    spdlog::info("controller: templates {} answer request {}, older than request {}: ignored", m.id, m.request_id,
                 latest_request_);
    return;
  }
  if (m.resume) {
    resume_id_ = m.id;
    return;
  }
  const Quad rect = support::toQuad(m.projector_rect);
  if (checkQuad(rect, limits_) != QuadStatus::kOk) {
    spdlog::warn("controller: templates {} with an unusable init rectangle, ignored", m.id);
    return;
  }
  start_ = Start{m.id, m.seq, rect, m.request_id};
}

const projector_cmd_t& ControllerLogic::onFiducial(const fiducial_t& f, int64_t now_utime) {
  if (f.seq >= 0 && last_update_seq_ >= 0 && f.seq < last_update_seq_ - seq_restart_frames_) restartSeq(f.seq);
  if (timing_) timing_->exposed(f.seq, f.exposure_utime, support::toQuad(f.projector_corners));
  cmd_.seq = f.seq;
  cmd_.exposure_utime = f.exposure_utime;
  cmd_.request_id = -1;
  if (start_.id >= 0 && f.seq >= start_.seq) {
    // First command after an initialisation: the fiducial where the marker was.
    ctl_->reset(start_.rect);
    commanded_ = start_.rect;
    tracking_ = true;
    templates_id_ = start_.id;
    cmd_.request_id = start_.request_id;
    start_.id = -1;
    last_update_seq_ = f.seq;
    last_surface_seq_ = -1;
    surface_speed_px_ = 0;
    hidden_ = hide_content_;  // until this fiducial is seen on the sheet
    if (timing_) {
      timing_->resetCommands();
      timing_->commanded(f.seq, start_.rect);
    }
    return command(projector_cmd_t::MODE_TRACK, start_.rect, start_.rect);
  }
  if (!tracking_ && resume_id_ >= 0 && f.templates_id == resume_id_ && f.status == fiducial_t::STATUS_TRACKED &&
      checkQuad(support::toQuad(f.projector_corners), limits_) == QuadStatus::kOk) {
    // Resumed after a restart: the law starts again from where this fiducial was drawn.
    const Quad drawn = support::toQuad(f.projector_corners);
    ctl_->reset(drawn);
    commanded_ = drawn;
    tracking_ = true;
    templates_id_ = resume_id_;
    last_update_seq_ = f.seq - 1;
    last_surface_seq_ = -1;
    surface_speed_px_ = 0;
    hidden_ = hide_content_;
    spdlog::info("controller: resumed with templates {} at frame {}", resume_id_, f.seq);
    resume_id_ = -1;
  }
  if (!tracking_) return command(projector_cmd_t::MODE_HOLD, commanded_, commanded_);
  // Arrived after a newer frame (or twice): its goal is history already.
  if (f.seq <= last_update_seq_) return command(projector_cmd_t::MODE_HOLD, commanded_, commanded_);
  if (f.status != fiducial_t::STATUS_TRACKED || f.templates_id != templates_id_ ||
      f.tracking_state == fiducial_t::TRACKING_LOST)
    return untrusted(f, commanded_);
  const Quad fid_cam = support::toQuad(f.corners), fid_proj = support::toQuad(f.projector_corners),
             surf_cam = support::toQuad(f.surface_corners);
  const auto goal = control::goalCorners(fid_cam, fid_proj, surf_cam);
  if (!goal) {
    ++held_bad_;
    return untrusted(f, commanded_);
  }
  noteSurface(f.seq, surf_cam);
  // The misalignment seen at this exposure: the fiducial vs the sheet, camera px.
  const double off = maxCornerDistance(fid_cam, surf_cam);
  if (hidden_ && off <= show_within_px_) hidden_ = false;
  if (hide_content_ && !hidden_ && off > hide_misaligned_px_) {
    hidden_ = true;
    spdlog::debug("controller: frame {}: content hidden (fiducial {:.1f} px off the sheet)", f.seq, off);
  }
  const int gap = static_cast<int>(std::clamp<int64_t>(f.seq - last_update_seq_, 1, 1000));
  if (timing_)
    ctl_->setHorizonFrames(timing_->horizonFrames(f.exposure_utime, now_utime < 0 ? f.exposure_utime : now_utime));
  const Quad next = ctl_->update(*goal, fid_proj, gap);
  last_update_seq_ = f.seq;
  if (checkQuad(next, limits_) != QuadStatus::kOk) {
    ++held_bad_;
    if (held_bad_ < 10 || held_bad_ % 1000 == 0)
      spdlog::warn("controller: frame {}: commanded quad unusable (outside the projector or degenerate), held", f.seq);
    return untrusted(f, *goal);
  }
  commanded_ = next;
  if (timing_) timing_->commanded(f.seq, next);
  ++tracked_;
  return command(projector_cmd_t::MODE_TRACK, next, *goal);
}

const projector_cmd_t& ControllerLogic::command(int8_t mode, const Quad& corners, const Quad& goal) {
  cmd_.mode = mode;
  cmd_.content_hidden = mode == projector_cmd_t::MODE_TRACK && hidden_;
  support::fromQuad(corners, cmd_.fiducial_corners);
  support::fromQuad(goal, cmd_.goal_corners);
  const auto h = homographyFrom4(unitSquare(), corners);
  support::fromMat3(h ? *h : Mat3::Identity(), cmd_.content_h);
  if (!h && mode == projector_cmd_t::MODE_TRACK) {
    cmd_.mode = projector_cmd_t::MODE_HOLD;
    cmd_.content_hidden = false;
  }
  return cmd_;
}

}  // namespace stickies::controller
