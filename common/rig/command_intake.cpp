#include "rig/command_intake.h"

namespace stickies::rig {
namespace {

/// A little before `frame`: in effect at its exposure.
double justBefore(int64_t frame) { return static_cast<double>(frame) - 1e-6; }

}  // namespace

CommandIntake::CommandIntake(double hide_after_ms)
    : hide_after_us_(hide_after_ms > 0 ? std::optional<int64_t>(static_cast<int64_t>(hide_after_ms * 1000))
                                       : std::nullopt) {}

CommandIntake::Taken CommandIntake::take(ProjectorCommand c, int64_t now_us, int64_t next_frame,
                                         double loop_effective, ProjectorTimeline& tl) {
  last_arrival_us_ = now_us;
  deadman_fired_ = false;
  if (!c.hold && !(allFinite(c.fiducial) && allFinite(c.init_rect) && c.content_h.allFinite())) {
    c.hold = true;
    ++rejected_;
  }
  if (!c.hold) last_shown_ = c;
  switch (commandOrigin(c.seq)) {
    case CommandOrigin::kStartup:
      if (startup_seen_) return Taken::kRepeatedStartup;
      startup_seen_ = true;
      tl.add(c, -1e18);  // in effect at once
      break;
    case CommandOrigin::kLocal: tl.add(c, justBefore(next_frame)); break;
    case CommandOrigin::kLoop:
      if (!tl.add(c, loop_effective)) return Taken::kDuplicate;
      break;
  }
  return Taken::kScheduled;
}

bool CommandIntake::checkDeadman(int64_t now_us, int64_t next_frame, ProjectorTimeline& tl) {
  if (!hide_after_us_ || !last_arrival_us_ || deadman_fired_ || last_shown_.mode != ProjectorMode::kTrack ||
      last_shown_.content_hidden)
    return false;
  if (now_us - *last_arrival_us_ <= *hide_after_us_) return false;
  ProjectorCommand c = last_shown_;
  c.seq = kLocalSeq;
  c.content_hidden = true;
  tl.add(c, justBefore(next_frame));
  deadman_fired_ = true;
  ++device_hidden_;
  return true;
}

}  // namespace stickies::rig
