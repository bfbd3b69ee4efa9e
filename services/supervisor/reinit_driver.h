#pragma once
// The supervisor's side of re-initialisation after loss: feeds the state
// machine (common/supervision/reinit_machine.h) from the loop's messages
// and turns its actions into STICKIES_MODE requests.
//
//   STICKIES_FIDUCIAL      -> one FrameReport per frame (loop time = seq / camera fps)  } fed by the
//   STICKIES_TEMPLATES     -> replies (request_id)                                     } supervisor
//   STICKIES_MODE_REQUEST  -> a user's request (stickies-supervisor --reinit)
//   STICKIES_MODE          <- MODE_INIT with the attempt's request id and rectangle
//                          -> every supervisor's MODE_INIT: later ids come after theirs
//
// Only the owner acts (supervisor.reinit.owner: a --host name; without
// one, the supervisor started without --host); another host's supervisor
// keeps an inactive driver that follows the loop time and acts once it
// takes over (owner_failover.h). Config, all optional:
//   supervisor:
//     reinit:
//       enabled: true
//       owner: hostA
//       lost_after_frames: 8      # untracked frames while TRACKING -> LOST
//       attempt_timeout_s: 0.1    # per attempt (loop time), then a new request
//       fail_after_s: 5           # LOST -> FAILED -> SAFE; 0 = keep trying
//       startup_fail_after_s: 0   # the same for the start-up init; 0 = wait
//       camera_fps: 400           # loop clock; default rig.camera_fps, else 400
//       on_owner_lost: safe       # the owner host silent: safe | takeover (docs/multihost.md, "Failover")
//       owner_lost_after_s: 1.5   # s of the owner's silence before that (three status periods)
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "stickies/fiducial_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/templates_t.hpp"
#include "supervision/owner_failover.h"
#include "supervision/reinit_machine.h"
#include "support/lcm_node.h"
#include "util/channels.h"
#include "util/config.h"

namespace stickies::supervisor {

struct ReinitSettings {
  bool enabled = true;
  std::string owner;  ///< host name; "" = the supervisor without --host
  double camera_fps = 400.0;
  supervision::ReinitConfig machine;
  /// host_lost_safe_after_s is machine.fail_after_s: a lost loop host costs the owner what a failed re-init does.
  supervision::FailoverConfig failover;
  std::vector<std::string> loop_hosts;  ///< the `host` of every service, each once
};

/// supervisor.reinit (ConfigError naming the key); the rectangle is projector.init_rect_px.
ReinitSettings parseReinitSettings(const Config& root);

class ReinitDriver {
 public:
  using OnFailed = std::function<void(const std::string& why)>;
  /// `active`: this supervisor owns re-initialisation now (else it only follows the loop time).
  ReinitDriver(const ReinitSettings& s, support::LcmEndpoint& lcm, const Channels& ch, OnFailed on_failed, bool active);

  bool active() const { return active_; }
  /// Owns from now: a new machine (ids from now) starts an attempt at once (ReinitMachine::onTakeover).
  void takeOver(const std::string& why);
  /// Stops acting (the configured owner is back); the machine's state stays for the status.
  void handBack() { active_ = false; }
  /// A request id another supervisor used (its MODE_INIT, or its status):
  /// this one's next requests come after it (ReinitMachine::observeRequestId).
  void observeRequestId(int64_t id);

  const supervision::ReinitMachine& machine() const { return machine_; }
  /// The supervisor's one subscription to each channel feeds these (the
  /// resume keeper reads the same messages: decoded once for both). A
  /// fiducial answer of templates some tracker's STICKIES_TRACKING_STATUS
  /// called LOST (the surface tracker's wrong lock) is reported to the
  /// machine as the loss detector's LOST.
  void onFiducial(const fiducial_t& f);
  void onTemplates(const templates_t& m);
  /// One line for the console and the status message.
  std::string summary() const;

 private:
  void act(const supervision::ReinitAction& a);
  void logChange();

  ReinitSettings s_;
  support::LcmEndpoint& lcm_;
  Channels ch_;
  OnFailed on_failed_;
  supervision::ReinitMachine machine_;
  supervision::ReinitState logged_state_ = supervision::ReinitState::kInit;
  int logged_attempt_ = 0;
  double last_time_s_ = 0;
  bool active_;
  int64_t highest_request_seen_ = -1;  ///< of every MODE_INIT on STICKIES_MODE
  bool first_tracked_logged_ = false;  ///< this tracking phase's first tracked frame was logged
  int64_t lost_templates_id_ = -1;     ///< templates a tracker's STICKIES_TRACKING_STATUS called LOST
};

}  // namespace stickies::supervisor
