#pragma once
// The virtual projector device's inbox: puts each command the projector
// service forwards on the timeline at the frame it takes effect, by its
// origin (device/command_origin.h):
//   start-up   the first takes effect at once (before frame 0); its repeats
//              are ignored. Its arrival means the projector is up.
//   local      from the next frame the rig renders on;
//   loop       at `loop_effective`, which the clock decides
//              (LockstepClock / RealtimeClock::effectiveFrame).
// A command with a non-finite fiducial, init rectangle or content_h becomes
// a HOLD (the projector service validates; a device never shows garbage
// either) and is counted as rejected.
//
// Real time only, the device's dead-man, as a DMD board has one: when no
// command came for `hide_after_ms` while TRACK content is up, the device
// hides the content (keeping the fiducial for the trackers) from the next
// frame on, once per silence. It covers the projector service itself dying.
// Time is injected (monotonic us); nothing here reads a clock.
#include <cstdint>
#include <optional>

#include "device/command_origin.h"
#include "rig/projector_timeline.h"

namespace stickies::rig {

using device::CommandOrigin;
using device::commandOrigin;
using device::kLocalSeq;
using device::kStartupSeq;

class CommandIntake {
 public:
  /// `hide_after_ms` > 0 arms the dead-man; 0 (or less) turns it off.
  explicit CommandIntake(double hide_after_ms);

  enum class Taken : uint8_t {
    kScheduled,        ///< on the timeline (a HOLD counts as answered there)
    kRepeatedStartup,  ///< a start-up state after the first: ignored
    kDuplicate,        ///< a loop seq already taken: ignored (a seq is applied once)
  };
  /// `c` arrived at `now_us`; `next_frame` is the next frame the rig renders.
  Taken take(ProjectorCommand c, int64_t now_us, int64_t next_frame, double loop_effective, ProjectorTimeline& tl);

  /// Before rendering `next_frame` at `now_us`: true when the dead-man fired
  /// (a local command that hides the content went on the timeline).
  bool checkDeadman(int64_t now_us, int64_t next_frame, ProjectorTimeline& tl);

  bool startupSeen() const { return startup_seen_; }
  int64_t rejected() const { return rejected_; }
  int64_t deviceHidden() const { return device_hidden_; }

 private:
  std::optional<int64_t> hide_after_us_;  ///< nullopt: the dead-man is off
  bool startup_seen_ = false;
  ProjectorCommand last_shown_;                ///< the last command that changed what is shown
  std::optional<int64_t> last_arrival_us_;     ///< any command; nullopt: none yet
  bool deadman_fired_ = false;                 ///< the device hid the content in the current silence
  int64_t rejected_ = 0, device_hidden_ = 0;
};

}  // namespace stickies::rig
