// stickies-controller: steers the projected fiducial onto the surface
// (DESIGN sec. 6; the control laws are in common/control/corner_controller.h).
// Answers every STICKIES_FIDUCIAL with one STICKIES_PROJECTOR_CMD; what it
// answers is decided by controller_logic.h (without LCM, so that tests can
// feed it garbage); this file wires it to LCM.
#include <spdlog/spdlog.h>

#include "controller_logic.h"
#include "stickies/fiducial_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/projector_cmd_t.hpp"
#include "stickies/templates_t.hpp"
#include "support/clock.h"
#include "support/projector_geometry.h"
#include "support/lcm_node.h"
#include "support/service_main.h"
#include "support/stamped_publisher.h"
#include "util/loop_mode.h"

namespace stickies {
namespace {

QuadLimits commandLimits(const Config& root) {
  const support::ProjectorGeometry g = support::parseProjectorGeometry(root);
  QuadLimits l;
  l.image_width = g.width_px;
  l.image_height = g.height_px;
  l.margin = 0.0;
  l.min_area = 100.0;
  return l;
}

/// In real time the horizon is learnt (controller.learn_horizon, unless the
/// config sets it or a fixed horizon_frames): when each command is drawn and
/// how late it is made vary with the load (docs/control.md). Lock-step keeps
/// the fixed 2.0 frames (rig.latency_frames 1.5 + half a frame), exactly.
control::ControllerConfig controllerConfig(const Config& root) {
  const Config c = root.sectionOr("controller");
  control::ControllerConfig cfg = control::parseControllerConfig(c);
  const bool realtime = parseLoopMode(root) == LoopMode::kRealtime;
  if (realtime && !c.has("learn_horizon") && !c.has("horizon_frames")) cfg.learn_horizon = true;
  return cfg;
}

class ControllerService {
 public:
  explicit ControllerService(const support::ServiceContext& ctx)
      : ctx_(ctx),
        ccfg_(controllerConfig(ctx.root)),
        logic_(ccfg_, commandLimits(ctx.root)),
        ch_(parseChannels(ctx.root)),
        lcm_(support::parseLcmUrls(ctx.root).control),
        heartbeat_(lcm_, ch_.heartbeat, ctx.name),
        out_(lcm_, ch_.projector_cmd) {
    lcm_.subscribe<fiducial_t>(ch_.fiducial, [this](const fiducial_t& m, int64_t) { onFiducial(m); });
    lcm_.subscribe<templates_t>(ch_.templates, [this](const templates_t& m, int64_t) { logic_.onTemplates(m); });
    lcm_.subscribe<mode_t>(ch_.mode, [this](const mode_t& m, int64_t) { logic_.onMode(m); });
    spdlog::info("controller: {} (k {}, Kp {}, Kd {}, horizon {} frames{})", logic_.law().name(), ccfg_.k, ccfg_.kp,
                 ccfg_.kd, ccfg_.horizon_frames, ccfg_.learn_horizon ? " until learnt" : "");
  }

  int run() {
    while (!ctx_.stopRequested()) {
      lcm_.handle(20);
      heartbeat_.tick(out_.progress(), out_.lastSeq());
    }
    spdlog::info("controller: {} commands, {} TRACK, {} held for bad geometry", out_.progress(), logic_.tracked(),
                 logic_.heldBad());
    if (const control::DisplayTiming* t = logic_.timing())
      spdlog::info("controller: commands drawn {:.2f} frames after their exposure ({} samples), frame period {:.1f} us",
                   t->delayFrames(), t->samples(), t->periodUs());
    return 0;
  }

 private:
  void onFiducial(const fiducial_t& f) {
    const int64_t input_utime = support::nowUtime();
    cmd_ = logic_.onFiducial(f, input_utime);
    cmd_.forward_utime = 0;
    out_.publish(cmd_, cmd_.seq, input_utime);
  }

  const support::ServiceContext& ctx_;
  control::ControllerConfig ccfg_;
  controller::ControllerLogic logic_;
  Channels ch_;
  support::LcmEndpoint lcm_;
  support::Heartbeat heartbeat_;
  support::StampedPublisher<projector_cmd_t> out_;
  projector_cmd_t cmd_{};
};

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) {
  return stickies::support::runService("controller", argc, argv, [](const stickies::support::ServiceContext& ctx) {
    stickies::ControllerService s(ctx);
    return s.run();
  });
}
