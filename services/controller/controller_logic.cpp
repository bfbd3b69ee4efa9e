#include "controller_logic.h"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "geometry/homography.h"
#include "support/convert.h"

namespace stickies::control {

ControllerLogic::ControllerLogic(const ControllerConfig& config, const QuadLimits& limits)
    : ctl_(makeController(config)), limits_(limits) {}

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
  const Quad rect = svc::toQuad(m.projector_rect);
  if (checkQuad(rect, limits_) != QuadStatus::kOk) {
    spdlog::warn("controller: templates {} with an unusable init rectangle, ignored", m.id);
    return;
  }
  start_ = Start{m.id, m.seq, rect, m.request_id};
}

const projector_cmd_t& ControllerLogic::onFiducial(const fiducial_t& f) {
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
    return command(projector_cmd_t::MODE_TRACK, start_.rect, start_.rect);
  }
  if (!tracking_ && resume_id_ >= 0 && f.templates_id == resume_id_ && f.status == fiducial_t::STATUS_TRACKED &&
      checkQuad(svc::toQuad(f.projector_corners), limits_) == QuadStatus::kOk) {
    // Resumed after a restart: the law starts again from where this fiducial was drawn.
    const Quad drawn = svc::toQuad(f.projector_corners);
    ctl_->reset(drawn);
    commanded_ = drawn;
    tracking_ = true;
    templates_id_ = resume_id_;
    last_update_seq_ = f.seq - 1;
    spdlog::info("controller: resumed with templates {} at frame {}", resume_id_, f.seq);
    resume_id_ = -1;
  }
  if (!tracking_ || f.status != fiducial_t::STATUS_TRACKED || f.templates_id != templates_id_ ||
      f.tracking_state == fiducial_t::TRACKING_LOST)
    return command(projector_cmd_t::MODE_HOLD, commanded_, commanded_);
  const Quad fid_cam = svc::toQuad(f.corners), fid_proj = svc::toQuad(f.projector_corners),
             surf_cam = svc::toQuad(f.surface_corners);
  const auto goal = goalCorners(fid_cam, fid_proj, surf_cam);
  if (!goal) {
    ++held_bad_;
    return command(projector_cmd_t::MODE_HOLD, commanded_, commanded_);
  }
  const int gap = static_cast<int>(std::clamp<int64_t>(f.seq - last_update_seq_, 1, 1000));
  const Quad next = ctl_->update(*goal, fid_proj, gap);
  last_update_seq_ = f.seq;
  if (checkQuad(next, limits_) != QuadStatus::kOk) {
    ++held_bad_;
    if (held_bad_ < 10 || held_bad_ % 1000 == 0)
      spdlog::warn("controller: frame {}: commanded quad unusable (outside the projector or degenerate), held", f.seq);
    return command(projector_cmd_t::MODE_HOLD, commanded_, *goal);
  }
  commanded_ = next;
  ++tracked_;
  return command(projector_cmd_t::MODE_TRACK, next, *goal);
}

const projector_cmd_t& ControllerLogic::command(int8_t mode, const Quad& corners, const Quad& goal) {
  cmd_.mode = mode;
  svc::fromQuad(corners, cmd_.fiducial_corners);
  svc::fromQuad(goal, cmd_.goal_corners);
  const auto h = homographyFrom4(unitSquare(), corners);
  svc::fromMat3(h ? *h : Mat3::Identity(), cmd_.content_h);
  if (!h && mode == projector_cmd_t::MODE_TRACK) cmd_.mode = projector_cmd_t::MODE_HOLD;
  return cmd_;
}

}  // namespace stickies::control
