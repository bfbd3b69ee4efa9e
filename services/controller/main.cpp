// stickies-controller: steers the projected fiducial onto the surface
// (DESIGN sec. 6; the control laws are in common/control/corner_controller.h).
// Answers every STICKIES_FIDUCIAL with one STICKIES_PROJECTOR_CMD:
//   - after an initialisation (STICKIES_TEMPLATES of that frame): TRACK with
//     the fiducial at the init rectangle, where the marker was shown;
//   - a tracked frame: H_pc from the tracked fiducial corners (camera) and
//     where they were drawn (projector), goal = H_pc(surface corners), next
//     corners from the controller, content homography to them: TRACK;
//   - templates republished after a restart (resume = true): the first
//     tracked frame with them restarts the control law from where that
//     fiducial was drawn, then as above;
//   - anything else (init, lost, untracked, degenerate geometry): HOLD, so
//     the projector keeps the last good state and lock-step peers go on.
// Nothing non-finite or degenerate is ever commanded.
#include <spdlog/spdlog.h>

#include "control/corner_controller.h"
#include "stickies/fiducial_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/projector_cmd_t.hpp"
#include "stickies/templates_t.hpp"
#include "support/clock.h"
#include "support/convert.h"
#include "support/projector_geometry.h"
#include "support/lcm_node.h"
#include "support/service_main.h"

namespace stickies {
namespace {

class ControllerService {
 public:
  explicit ControllerService(const svc::ServiceContext& ctx)
      : ctx_(ctx),
        ccfg_(control::parseControllerConfig(ctx.root.sectionOr("controller"))),
        ctl_(control::makeController(ccfg_)),
        ch_(parseChannels(ctx.root)),
        lcm_(svc::parseLcmUrls(ctx.root).control),
        heartbeat_(lcm_, ch_.heartbeat, ctx.name) {
    const svc::ProjectorGeometry g = svc::parseProjectorGeometry(ctx.root);
    limits_.image_width = g.width_px;
    limits_.image_height = g.height_px;
    limits_.margin = 0.0;
    limits_.min_area = 100.0;
    lcm_.subscribe<fiducial_t>(ch_.fiducial, [this](const fiducial_t& m, int64_t) { onFiducial(m); });
    lcm_.subscribe<templates_t>(ch_.templates, [this](const templates_t& m, int64_t) { onTemplates(m); });
    lcm_.subscribe<mode_t>(ch_.mode, [this](const mode_t& m, int64_t) {
      if (m.mode != mode_t::MODE_TRACK) tracking_ = false;  // INIT / BLANK: hold until new templates
      if (m.mode == mode_t::MODE_INIT) latest_request_ = std::max(latest_request_, m.request_id);
    });
    spdlog::info("controller: {} (k {}, Kp {}, Kd {}, horizon {} frames)", ctl_->name(), ccfg_.k, ccfg_.kp, ccfg_.kd,
                 ccfg_.horizon_frames);
  }

  int run() {
    while (!ctx_.stopRequested()) {
      lcm_.handle(20);
      heartbeat_.tick(progress_, last_seq_);
    }
    spdlog::info("controller: {} commands, {} TRACK, {} held for bad geometry", progress_, tracked_, held_bad_);
    return 0;
  }

 private:
  void onTemplates(const templates_t& m) {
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

  void onFiducial(const fiducial_t& f) {
    input_utime_ = svc::nowUtime();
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
      publish(projector_cmd_t::MODE_TRACK, start_.rect, start_.rect);
      return;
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
        f.tracking_state == fiducial_t::TRACKING_LOST) {
      publish(projector_cmd_t::MODE_HOLD, commanded_, commanded_);
      return;
    }
    const Quad fid_cam = svc::toQuad(f.corners), fid_proj = svc::toQuad(f.projector_corners),
               surf_cam = svc::toQuad(f.surface_corners);
    const auto goal = control::goalCorners(fid_cam, fid_proj, surf_cam);
    if (!goal) {
      ++held_bad_;
      publish(projector_cmd_t::MODE_HOLD, commanded_, commanded_);
      return;
    }
    const int gap = static_cast<int>(std::clamp<int64_t>(f.seq - last_update_seq_, 1, 1000));
    const Quad next = ctl_->update(*goal, fid_proj, gap);
    last_update_seq_ = f.seq;
    if (checkQuad(next, limits_) != QuadStatus::kOk) {
      ++held_bad_;
      if (held_bad_ < 10 || held_bad_ % 1000 == 0)
        spdlog::warn("controller: frame {}: commanded quad unusable (outside the projector or degenerate), held",
                     f.seq);
      publish(projector_cmd_t::MODE_HOLD, commanded_, *goal);
      return;
    }
    commanded_ = next;
    ++tracked_;
    publish(projector_cmd_t::MODE_TRACK, next, *goal);
  }

  void publish(int8_t mode, const Quad& corners, const Quad& goal) {
    cmd_.mode = mode;
    svc::fromQuad(corners, cmd_.fiducial_corners);
    svc::fromQuad(goal, cmd_.goal_corners);
    const auto h = homographyFrom4(unitSquare(), corners);
    svc::fromMat3(h ? *h : Mat3::Identity(), cmd_.content_h);
    if (!h && mode == projector_cmd_t::MODE_TRACK) cmd_.mode = projector_cmd_t::MODE_HOLD;
    cmd_.input_utime = input_utime_;
    cmd_.forward_utime = 0;
    cmd_.publish_utime = svc::nowUtime();
    lcm_.publish(ch_.projector_cmd, cmd_);
    ++progress_;
    last_seq_ = cmd_.seq;
  }

  struct Start {
    int64_t id = -1, seq = -1;
    Quad rect{};
    int64_t request_id = -1;
  };
  const svc::ServiceContext& ctx_;
  control::ControllerConfig ccfg_;
  std::unique_ptr<control::CornerController> ctl_;
  Channels ch_;
  svc::LcmEndpoint lcm_;
  svc::Heartbeat heartbeat_;
  QuadLimits limits_;
  projector_cmd_t cmd_{};
  Start start_;
  bool tracking_ = false;
  int64_t templates_id_ = -1;
  int64_t latest_request_ = -1;  ///< newest MODE_INIT request id seen
  int64_t resume_id_ = -1;       ///< templates republished for a resume, until the first tracked frame
  Quad commanded_{};
  int64_t last_update_seq_ = -1, input_utime_ = 0, progress_ = 0, last_seq_ = -1, tracked_ = 0, held_bad_ = 0;
};

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) {
  return stickies::svc::runService("controller", argc, argv, [](const stickies::svc::ServiceContext& ctx) {
    stickies::ControllerService s(ctx);
    return s.run();
  });
}
