#include "rig/lockstep_clock.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stickies::rig {

LockstepClock::LockstepClock(double latency_frames, double timeout_ms)
    : latency_(latency_frames) {
  if (!(latency_frames >= 0.0) || !std::isfinite(latency_frames))
    throw std::invalid_argument("LockstepClock: latency_frames must be finite and >= 0");
  // Checked before the conversion: NaN or inf to int64 is undefined (UBSan).
  if (!(timeout_ms > 0.0) || !std::isfinite(timeout_ms) || timeout_ms > 9e12)
    throw std::invalid_argument("LockstepClock: timeout_ms must be finite and > 0");
  timeout_us_ = static_cast<int64_t>(timeout_ms * 1000.0);
}

LockstepClock::Step LockstepClock::gate(bool ready, int64_t now_us, bool stop_requested) {
  Step s;
  if (ready) {
    waiting_ = false;
    return s;
  }
  if (!waiting_) {
    waiting_ = true;
    wait_start_us_ = now_us;
    deadline_us_ = now_us + timeout_us_;
  }
  if (now_us >= deadline_us_ || stop_requested) {
    waiting_ = false;
    s.action = Action::kGiveUp;
    return s;
  }
  // Waiting for the command is lock-step's normal beat; only a long wait is slow.
  s.action = Action::kWait;
  s.slow = now_us - wait_start_us_ > kSlowUs;
  s.wait_ms = static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(50, (deadline_us_ - now_us) / 1000)));
  return s;
}

}  // namespace stickies::rig
