// stickies-projector: the last gate before light. What it shows for each
// STICKIES_PROJECTOR_CMD and STICKIES_MODE, and when its watchdogs fire, is
// decided by projector_logic.h (without LCM or a clock, so that tests reach
// every decision); this file wires it to LCM, the clock and the backend
// (projector_backend.h), and reports STICKIES_PROJECTOR_STATE.
#include <algorithm>
#include <cstring>

#include <spdlog/spdlog.h>

#include "device/command_origin.h"
#include "projector_backend.h"
#include "projector_config.h"
#include "projector_logic.h"
#include "stickies/mode_t.hpp"
#include "stickies/projector_state_t.hpp"
#include "support/clock.h"
#include "support/convert.h"
#include "support/shown_msg.h"
#include "support/lcm_node.h"
#include "support/service_main.h"

namespace stickies {
namespace {

projector::Now now() { return {support::monoUs(), support::nowUtime()}; }

/// The backend, and STICKIES_PROJECTOR_STATE after every command it took and,
/// with projector.state_per_report, after every device report that moved
/// the shown-state history on (the history rides along either way).
class LcmDevice : public projector::ProjectorDevice {
 public:
  LcmDevice(projector::ProjectorBackend& backend, support::LcmEndpoint& lcm, const std::string& channel,
            bool per_report)
      : backend_(backend), lcm_(lcm), channel_(channel), per_report_(per_report) {
    // What a publication before the first report() says (an announced
    // command of the projector's own): no command applied yet.
    msg_.cmd_seq = -1;
    msg_.mode = projector_cmd_t::MODE_BLANK;
  }
  bool apply(projector_cmd_t& cmd) override {
    cmd.forward_utime = support::nowUtime();
    // Recorded even when the device does not take it now: the usb link
    // re-sends the last mode once the board is connected, and the board's
    // report of it must find its geometry here.
    if (cmd.mode >= 0 && cmd.mode < static_cast<int8_t>(device::kModeCount))
      shown_.onForwarded(static_cast<device::BoardMode>(cmd.mode), cmd.seq, support::toQuad(cmd.fiducial_corners),
                         support::toQuad(cmd.init_rect));
    // The projector's own commands take effect whenever the device next
    // renders: capture must know of one before it can be shown, so it is
    // published before the device has it (device/shown_prediction.h).
    const bool own = !device::isLoopCommand(cmd.seq);
    if (own) {
      noteForwarded(cmd, true);
      publish();
    }
    const bool taken = backend_.apply(cmd);
    if (taken && !own) noteForwarded(cmd, false);
    return taken;
  }
  void report(const projector_state_t& state) override {
    msg_ = state;
    publish();
  }
  /// Takes the backend's device reports; publishes the state again when one
  /// moved the history on and per_report is set.
  void takeReports() {
    device::DeviceReport r;
    bool moved = false;
    while (backend_.takeReport(r)) {
      const device::ShownHistoryBuilder::Outcome o = shown_.onReport(r);
      using O = device::ShownHistoryBuilder::Outcome;
      if (o == O::kAdded || o == O::kSameState) {
        moved = true;
      } else if (shown_.dropped() <= 5 || shown_.dropped() % 1000 == 0) {
        spdlog::warn("projector: device report of command {} at binary frame {} ignored: {} ({} so far)", r.cmd_seq,
                     r.binary_frame, device::toString(o), shown_.dropped());
      }
    }
    if (shown_.gaps() != gaps_logged_) {
      gaps_logged_ = shown_.gaps();
      if (gaps_logged_ <= 5 || gaps_logged_ % 1000 == 0)
        spdlog::warn("projector: device reports were lost ({} times so far): the shown history starts over, what "
                     "was shown meanwhile is unknown", gaps_logged_);
    }
    if (moved && per_report_) publish();
  }
  int64_t reportsDropped() const { return shown_.dropped(); }

 private:
  /// The newest command handed over, as every publication names it.
  void noteForwarded(const projector_cmd_t& cmd, bool announced) {
    ++forwarded_;
    fwd_seq_ = cmd.seq;
    fwd_mode_ = cmd.mode;
    fwd_announced_ = announced;
    if (cmd.mode == projector_cmd_t::MODE_TRACK) std::memcpy(fwd_fiducial_, cmd.fiducial_corners, sizeof fwd_fiducial_);
    else std::memset(fwd_fiducial_, 0, sizeof fwd_fiducial_);
  }

  void publish() {
    msg_.forwarded = forwarded_;
    msg_.forwarded_seq = fwd_seq_;
    msg_.forwarded_mode = fwd_mode_;
    msg_.forwarded_announced = fwd_announced_;
    std::memcpy(msg_.forwarded_fiducial, fwd_fiducial_, sizeof fwd_fiducial_);
    msg_.binary_frame = backend_.binaryFrame();
    support::fillShown(shown_.history(), msg_);
    msg_.status_dropped = shown_.dropped();
    msg_.utime = support::nowUtime();
    lcm_.publish(channel_, msg_);
  }
  projector::ProjectorBackend& backend_;
  support::LcmEndpoint& lcm_;
  std::string channel_;
  bool per_report_;
  int64_t gaps_logged_ = 0;
  int64_t forwarded_ = 0;  ///< commands handed to the device (the projector's own counted when announced)
  int64_t fwd_seq_ = device::kStartupSeq;
  int8_t fwd_mode_ = projector_cmd_t::MODE_HOLD;
  bool fwd_announced_ = false;
  double fwd_fiducial_[4][2] = {};
  static constexpr size_t kShownKept = 16;  ///< capture keeps a longer history of its own (aravis_pattern.cpp)
  projector_state_t msg_{};
  device::ShownHistoryBuilder shown_{kShownKept};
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
        device_(*backend_, lcm_, ch_.projector_state, cfg_.state_per_report),
        logic_(cfg_, device_) {
    lcm_.subscribe<projector_cmd_t>(ch_.projector_cmd,
                                    [this](const projector_cmd_t& m, int64_t) { logic_.onCommand(m, now()); });
    lcm_.subscribe<mode_t>(ch_.mode, [this](const mode_t& m, int64_t) { logic_.onMode(m, now()); });
  }

  int run() {
    const projector::ProjectorConfig& cfg = cfg_;
    spdlog::info("projector: backend {}, init rectangle at ({:.1f}, {:.1f}), content hidden after {} ms and blanked "
                 "after {} ms without commands; state published after every command{}", backend_->describe(),
                 cfg.init_rect[0].x(), cfg.init_rect[0].y(), cfg.hide_after_ms, cfg.watchdog_ms,
                 cfg.state_per_report ? " and every device report" : "");
    logic_.start(now());
    while (!ctx_.stopRequested()) {
      const projector::Now t = now();
      logic_.tick(t);
      lcm_.handle(std::min(logic_.waitMs(t.mono_us), backend_->pollIntervalMs()));
      backend_->poll();
      device_.takeReports();
      heartbeat_.tick(logic_.state().received, logic_.state().cmd_seq);
    }
    logic_.stop(now());
    const projector_state_t& s = logic_.state();
    spdlog::info("projector: {} received, {} applied, {} rejected, {} blanked by the watchdog, {} stale TRACK held "
                 "during re-initialisation", s.received, s.applied, s.rejected, s.blanked, logic_.heldForInit());
    if (device_.reportsDropped() > 0)
      spdlog::info("projector: {} device reports ignored (unknown or old command seq, counter back)",
                   device_.reportsDropped());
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
