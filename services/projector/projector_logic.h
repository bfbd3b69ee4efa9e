#pragma once
// The projector service's decisions without LCM or a clock (main.cpp wires
// them to LCM and a backend; tests/services/projector feeds them garbage). Time is an
// argument: `mono_us` (monotonic, for the watchdogs) and `utime` (wall
// clock, only stamped on the commands the projector makes up itself).
//   - every STICKIES_PROJECTOR_CMD goes through the CommandGate
//     (command_check.h). A rejected one is answered by a HOLD, so the device
//     keeps its state and lock-step peers go on; that HOLD carries the
//     geometry of the last command forwarded, never the rejected one. A
//     TRACK the gate refuses while TRACK content is up (and no init frames
//     are showing) hides the content instead: the last accepted fiducial,
//     content hidden, answers the frame;
//   - STICKIES_MODE: BLANK blanks; a new INIT request shows the init frames
//     at its rectangle (the configured one when it is unusable), and TRACK
//     commands not answering that request are held until one does;
//   - until the first command, the init frames are announced every 500 ms,
//     the first time startup_quiet_ms after start();
//   - watchdogs (0 = off): no command for hide_after_ms while TRACK content is
//     up hides it (the fiducial stays), for hide_moving_after_ms already when
//     the last two TRACK commands' fiducial moved more than moving_px per
//     camera frame (content held on a moving sheet is off it within a frame); no command for watchdog_ms in TRACK
//     blanks, once per silence. When commands are back after a blank, the
//     last fiducial is shown again, content hidden (the trackers need one to
//     find; the sheet may have moved, so not its content);
//   - stop(): with the hide watchdog on, content still up is hidden (a device
//     that keeps its last state must not outlive the service with content).
// Nothing the gate rejected ever reaches the device.
#include <cstdint>

#include "command_check.h"
#include "projector_config.h"
#include "stickies/mode_t.hpp"
#include "stickies/projector_cmd_t.hpp"
#include "stickies/projector_state_t.hpp"

namespace stickies::projector {

/// A moment, in the two clocks the projector uses (microseconds).
struct Now {
  int64_t mono_us = 0;  ///< monotonic: the watchdogs
  int64_t utime = 0;    ///< wall clock: stamps of the projector's own commands
};

/// Where the decided commands go (the backend, then STICKIES_PROJECTOR_STATE).
class ProjectorDevice {
 public:
  virtual ~ProjectorDevice() = default;
  /// Hands `cmd` to the device (stamping cmd.forward_utime); false when the
  /// device did not take it: the state is then left as it was.
  virtual bool apply(projector_cmd_t& cmd) = 0;
  /// After every command the device took: the projector's state to report.
  virtual void report(const projector_state_t& state) = 0;
};

class ProjectorLogic {
 public:
  ProjectorLogic(const ProjectorConfig& config, ProjectorDevice& device);

  /// The service starts listening: the init frames are announced from
  /// now + startup_quiet_ms until the first command.
  void start(const Now& now);
  /// One turn of the service loop: the announcement and the watchdogs.
  void tick(const Now& now);
  void onCommand(const projector_cmd_t& cmd, const Now& now);
  void onMode(const mode_t& m, const Now& now);
  /// The service stops (a restart, the end of a run).
  void stop(const Now& now);

  /// How long the event loop may sleep at `mono_us`: until the next watchdog
  /// could fire (1 ms granularity), at least 1 ms, at most 20 ms.
  int waitMs(int64_t mono_us) const;
  /// TRACK content is up on the device.
  bool contentShown() const;
  bool initialising() const { return initialising_; }

  const projector_state_t& state() const { return state_; }
  const CommandGate& gate() const { return gate_; }
  const ProjectorConfig& config() const { return cfg_; }
  /// Stale TRACK commands held while initialising.
  int64_t heldForInit() const { return held_for_init_; }

 private:
  /// The last TRACK state's fiducial, its content hidden (a local command).
  void showFiducialOnly(const Now& now);
  /// A command of the projector's own (seq < 0) at the configured init rectangle.
  projector_cmd_t local(int8_t mode, int64_t seq, const Now& now) const;
  void forward(const projector_cmd_t& m);

  ProjectorConfig cfg_;
  ProjectorDevice& device_;
  CommandGate gate_;
  projector_state_t state_{};
  projector_cmd_t out_{};         ///< the last command forwarded (taken or not)
  projector_cmd_t last_track_{};  ///< the last TRACK command the device took
  bool have_last_track_ = false;
  int64_t last_command_us_ = 0;
  int64_t next_announce_us_ = 0;
  bool initialising_ = false;   ///< a MODE_INIT request is showing its init frames
  int64_t init_request_ = -1;   ///< the newest MODE_INIT request id
  int64_t held_for_init_ = 0;
  bool watchdog_fired_ = false;  ///< blanked for the current silence already
  double content_speed_px_ = 0;  ///< the fiducial's speed over the last two TRACK commands, projector px per frame
  /// The silence (us) after which the content is hidden now; 0 = never.
  int64_t hideAfterUs() const;
};

}  // namespace stickies::projector
