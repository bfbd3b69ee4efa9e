#pragma once
// The supervisor's side of re-initialisation after loss: feeds the state
// machine (common/supervision/reinit_machine.h) from the loop's messages
// and turns its actions into STICKIES_MODE requests.
//
//   STICKIES_FIDUCIAL      -> one FrameReport per frame (loop time = seq / camera fps)  } fed by the
//   STICKIES_TEMPLATES     -> replies (request_id)                                     } supervisor
//   STICKIES_MODE_REQUEST  -> a user's request (stickies-supervisor --reinit)
//   STICKIES_MODE          <- MODE_INIT with the attempt's request id and rectangle
//
// Only the owner runs it (supervisor.reinit.owner: a --host name; without
// one, the supervisor started without --host). Config, all optional:
//   supervisor:
//     reinit:
//       enabled: true
//       owner: hostA
//       lost_after_frames: 8      # untracked frames while TRACKING -> LOST
//       attempt_timeout_s: 0.1    # per attempt (loop time), then a new request
//       fail_after_s: 5           # LOST -> FAILED -> SAFE; 0 = keep trying
//       startup_fail_after_s: 0   # the same for the start-up init; 0 = wait
//       camera_fps: 400           # loop clock; default rig.camera_fps, else 400
#include <functional>
#include <optional>
#include <string>

#include "stickies/fiducial_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/templates_t.hpp"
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
};

/// supervisor.reinit (ConfigError naming the key); the rectangle is projector.init_rect_px.
ReinitSettings parseReinitSettings(const Config& root);

class ReinitDriver {
 public:
  using OnFailed = std::function<void(const std::string& why)>;
  ReinitDriver(const ReinitSettings& s, support::LcmEndpoint& lcm, const Channels& ch, OnFailed on_failed);

  const supervision::ReinitMachine& machine() const { return machine_; }
  /// The supervisor's one subscription to each channel feeds these (the
  /// resume keeper reads the same messages: decoded once for both).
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
};

}  // namespace stickies::supervisor
