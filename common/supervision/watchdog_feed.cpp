#include "supervision/watchdog_feed.h"

namespace stickies::supervision {

bool WatchdogFeed::onLoopEvidence(double now_s) {
  if (pinged_ && now_s - last_ping_s_ < min_gap_s_) return false;
  pinged_ = true;
  last_ping_s_ = now_s;
  return true;
}

}  // namespace stickies::supervision
