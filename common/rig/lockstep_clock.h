#pragma once
// The rig's lock-step clock: frame t is rendered once every loop command due
// before its exposure has arrived (ProjectorTimeline::ready), or after
// `timeout_ms` of waiting (then the rig gives up on the missing commands and
// goes on); a loop command takes effect at its seq + latency_frames. So the
// result does not depend on how fast the peers are: same config and seed,
// same log. Time is injected (monotonic us); nothing here reads a clock.
#include <cstdint>

namespace stickies::rig {

class LockstepClock {
 public:
  /// `latency_frames` >= 0 (camera frames), `timeout_ms` > 0 (wall time).
  LockstepClock(double latency_frames, double timeout_ms);

  /// The frame (fractional) at which a loop command of camera frame `seq` takes effect.
  double effectiveFrame(int64_t seq) const { return static_cast<double>(seq) + latency_; }

  enum class Action : uint8_t {
    kRender,  ///< every due command is in: render the frame
    kWait,    ///< wait for commands up to wait_ms, then ask again
    kGiveUp,  ///< timed out (or a stop was requested): mark the missing commands timed out, render
  };
  struct Step {
    Action action = Action::kRender;
    int wait_ms = 0;    ///< kWait: how long to wait for messages, 1..50 ms
    bool slow = false;  ///< kWait: waiting for over kSlowUs (a peer is slow: heartbeat DEGRADED)
  };
  static constexpr int64_t kSlowUs = 100000;

  /// One look at the gate of the current frame: `ready` is the timeline's
  /// gate, `now_us` the monotonic time. The first not-ready look starts the
  /// frame's wait; kRender and kGiveUp end it (the next look is a new frame's).
  Step gate(bool ready, int64_t now_us, bool stop_requested);

 private:
  double latency_;
  int64_t timeout_us_ = 0;
  bool waiting_ = false;
  int64_t wait_start_us_ = 0, deadline_us_ = 0;
};

}  // namespace stickies::rig
