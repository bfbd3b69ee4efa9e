// stickies-projector: the last gate before light. What it shows for each
// STICKIES_PROJECTOR_CMD and STICKIES_MODE, and when its watchdogs fire, is
// decided by projector_logic.h (without LCM or a clock, so that tests reach
// every decision); this file wires it to LCM, the clock and the backend
// (projector_backend.h), and reports STICKIES_PROJECTOR_STATE.
#include <spdlog/spdlog.h>

#include "projector_backend.h"
#include "projector_config.h"
#include "projector_logic.h"
#include "stickies/mode_t.hpp"
#include "stickies/projector_state_t.hpp"
#include "support/clock.h"
#include "support/lcm_node.h"
#include "support/service_main.h"

namespace stickies {
namespace {

projector::Now now() { return {support::monoUs(), support::nowUtime()}; }

/// The backend, and STICKIES_PROJECTOR_STATE after every command it took.
class LcmDevice : public projector::ProjectorDevice {
 public:
  LcmDevice(projector::ProjectorBackend& backend, support::LcmEndpoint& lcm, const std::string& channel)
      : backend_(backend), lcm_(lcm), channel_(channel) {}
  bool apply(projector_cmd_t& cmd) override {
    cmd.forward_utime = support::nowUtime();
    return backend_.apply(cmd);
  }
  void report(const projector_state_t& state) override {
    msg_ = state;
    msg_.binary_frame = backend_.binaryFrame();
    msg_.utime = support::nowUtime();
    lcm_.publish(channel_, msg_);
  }

 private:
  projector::ProjectorBackend& backend_;
  support::LcmEndpoint& lcm_;
  std::string channel_;
  projector_state_t msg_{};
};

class ProjectorService {
 public:
  explicit ProjectorService(const support::ServiceContext& ctx)
      : ctx_(ctx),
        cfg_(projector::parseProjectorConfig(ctx.root)),
        ch_(parseChannels(ctx.root)),
        lcm_(support::parseLcmUrls(ctx.root).control),
        heartbeat_(lcm_, ch_.heartbeat, ctx.name),
        backend_(projector::makeProjectorBackend(ctx.root.sectionOr("projector"), lcm_, ch_)),
        device_(*backend_, lcm_, ch_.projector_state),
        logic_(cfg_, device_) {
    lcm_.subscribe<projector_cmd_t>(ch_.projector_cmd,
                                    [this](const projector_cmd_t& m, int64_t) { logic_.onCommand(m, now()); });
    lcm_.subscribe<mode_t>(ch_.mode, [this](const mode_t& m, int64_t) { logic_.onMode(m, now()); });
  }

  int run() {
    const projector::ProjectorConfig& cfg = cfg_;
    spdlog::info("projector: backend {}, init rectangle at ({:.1f}, {:.1f}), content hidden after {} ms and blanked "
                 "after {} ms without commands", backend_->describe(), cfg.init_rect[0].x(), cfg.init_rect[0].y(),
                 cfg.hide_after_ms, cfg.watchdog_ms);
    logic_.start(now());
    while (!ctx_.stopRequested()) {
      const projector::Now t = now();
      logic_.tick(t);
      lcm_.handle(logic_.waitMs(t.mono_us));
      backend_->poll();
      heartbeat_.tick(logic_.state().received, logic_.state().cmd_seq);
    }
    logic_.stop(now());
    const projector_state_t& s = logic_.state();
    spdlog::info("projector: {} received, {} applied, {} rejected, {} blanked by the watchdog, {} stale TRACK held "
                 "during re-initialisation", s.received, s.applied, s.rejected, s.blanked, logic_.heldForInit());
    spdlog::info("projector: rejected by reason: geometry {}, conditioning {}, speed {}, request {}; largest corner "
                 "step accepted {:.2f} px/frame (limit {}), largest condition {:.2f} (limit {})",
                 s.rejected_geometry, s.rejected_conditioning, s.rejected_speed, s.rejected_request,
                 logic_.gate().maxStepSeen(), cfg.limits.max_corner_step_px, logic_.gate().maxConditionSeen(),
                 cfg.limits.max_condition);
    return 0;
  }

 private:
  const support::ServiceContext& ctx_;
  projector::ProjectorConfig cfg_;  ///< read before any device is opened: a bad value fails first
  Channels ch_;
  support::LcmEndpoint lcm_;
  support::Heartbeat heartbeat_;
  std::unique_ptr<projector::ProjectorBackend> backend_;
  LcmDevice device_;
  projector::ProjectorLogic logic_;
};

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) {
  return stickies::support::runService("projector", argc, argv, [argv](const stickies::support::ServiceContext& ctx) {
    // Before anything opens a socket: the window backend is another binary.
    if (stickies::projector::needsWindowBinary(ctx.root.sectionOr("projector")))
      stickies::projector::execWindowProjector(argv);
    stickies::ProjectorService s(ctx);
    return s.run();
  });
}
