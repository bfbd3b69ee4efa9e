// systemd's watchdog is fed by the supervisor's loop (common/supervision/watchdog_feed.h).
#include <gtest/gtest.h>

#include "supervision/watchdog_feed.h"

namespace stickies::supervision {
namespace {

TEST(WatchdogFeed, FirstEvidencePingsThenAtMostEveryHalfInterval) {
  WatchdogFeed f(10.0);  // WatchdogSec=10: a ping at most every 5 s
  EXPECT_TRUE(f.onLoopEvidence(100.0));
  EXPECT_FALSE(f.onLoopEvidence(100.5));  // status at 2 Hz: not every one
  EXPECT_FALSE(f.onLoopEvidence(104.9));
  EXPECT_TRUE(f.onLoopEvidence(105.0));
  EXPECT_FALSE(f.onLoopEvidence(109.0));
}

TEST(WatchdogFeed, NoEvidenceNoPing) {
  // A stalled loop publishes nothing, so nothing is asked of the feed: the
  // next evidence, however late, pings at once (systemd may have restarted
  // us by then; if not, the loop is alive again).
  WatchdogFeed f(1.0);
  EXPECT_TRUE(f.onLoopEvidence(0.0));
  EXPECT_TRUE(f.onLoopEvidence(30.0));
  EXPECT_FALSE(f.onLoopEvidence(30.2));
}

}  // namespace
}  // namespace stickies::supervision
