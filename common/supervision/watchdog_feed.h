#pragma once
// When to tell systemd's watchdog that the supervisor is alive (WATCHDOG=1).
// The evidence is the supervisor's loop doing its work: each of its own
// status messages (STICKIES_SUPERVISOR, published from the loop at 2 Hz and
// on every change) is one. A ping goes out on evidence, at most every half
// interval (systemd's advice, sd_watchdog_enabled(3)); no evidence, no ping,
// and systemd restarts the unit after WatchdogSec.
// Pure: times in, decisions out; seconds on any monotonic clock.
namespace stickies::supervision {

class WatchdogFeed {
 public:
  /// `interval_s`: WatchdogSec (WATCHDOG_USEC / 1e6), > 0.
  explicit WatchdogFeed(double interval_s) : min_gap_s_(interval_s / 2.0) {}
  /// The loop showed it runs at `now_s`: true = send WATCHDOG=1 now.
  bool onLoopEvidence(double now_s);

 private:
  double min_gap_s_;
  double last_ping_s_ = 0.0;
  bool pinged_ = false;
};

}  // namespace stickies::supervision
