// Heartbeat liveness (common/supervision/liveness.h) on scripted heartbeats,
// CPU samples and upstream progress: grace 1 s, liveness timeout 0.5 s.
#include <gtest/gtest.h>

#include "supervision/liveness.h"

namespace stickies::supervision {
namespace {

constexpr double kGrace = 1.0, kLt = 0.5;

TEST(Liveness, NothingDuringTheGraceOrWithTheTimeoutOff) {
  Liveness l(kGrace, kLt);
  l.start(10);
  EXPECT_EQ(l.hung(10.99, false, ""), "");
  Liveness off(kGrace, 0);
  off.start(0);
  EXPECT_EQ(off.hung(100, false, ""), "");
}

TEST(Liveness, SilenceAfterTheGraceWithIdleCpu) {
  Liveness l(kGrace, kLt);
  l.start(0);
  l.onCpuSample(0.05, 100, false);  // no CPU used afterwards
  EXPECT_EQ(l.hung(1.4, false, ""), "");
  EXPECT_EQ(l.hung(1.5, false, ""), "hung: no heartbeat 0.50 s after its grace");
}

TEST(Liveness, SilenceWhileBusyNeedsThreeTimeouts) {
  Liveness l(kGrace, kLt);
  l.start(0);
  ASSERT_FALSE(l.onHeartbeat(1.0, 1));  // the first heartbeat is not a move
  double t = 1.0;
  for (; t < 2.4; t += 0.05) l.onCpuSample(t, static_cast<long long>(t * 100), false);  // busy, silent
  EXPECT_EQ(l.hung(2.45, false, ""), "");  // 1.45 s of silence < 3 x 0.5 s
  l.onCpuSample(2.5, 250, false);
  EXPECT_EQ(l.hung(2.5, false, ""), "hung: no heartbeat for 1.50 s");
}

TEST(Liveness, StoppedProcessIsHungAfterOneTimeout) {
  Liveness l(kGrace, kLt);
  l.start(0);
  l.onHeartbeat(1.0, 1);
  l.onCpuSample(1.2, 50, true);  // SIGSTOP: state 'T'
  EXPECT_EQ(l.hung(1.49, false, ""), "");
  EXPECT_EQ(l.hung(1.5, false, ""), "hung: no heartbeat for 0.50 s");
}

TEST(Liveness, FlatProgressWhileUpstreamMoves) {
  Liveness l(kGrace, kLt);
  l.start(0);
  l.onHeartbeat(1.0, 5);
  EXPECT_TRUE(l.onHeartbeat(1.1, 6));  // moved: the next child is told
  l.onUpstreamMoved(1.2);
  l.onUpstreamMoved(1.5);  // only the first move since its own counts
  for (double t = 1.2; t < 2.3; t += 0.1) {
    EXPECT_FALSE(l.onHeartbeat(t, 6));
    l.onCpuSample(t, static_cast<long long>(t * 100), false);
  }
  EXPECT_EQ(l.hung(2.19, true, "capture"), "");
  EXPECT_EQ(l.hung(2.2, false, "capture"), "");  // upstream not running: no verdict
  EXPECT_EQ(l.hung(2.2, true, "capture"), "hung: progress flat for 1.10 s while capture progressed (for 1.00 s)");
  // Its own move clears it.
  l.onHeartbeat(2.25, 7);
  EXPECT_EQ(l.hung(2.3, true, "capture"), "");
}

TEST(Liveness, RestartForgetsEverything) {
  Liveness l(kGrace, kLt);
  l.start(0);
  l.onHeartbeat(1.0, 9);
  l.start(5);
  EXPECT_FALSE(l.heard());
  EXPECT_EQ(l.progress(), 0);
  EXPECT_TRUE(l.cpuSampleDue(5.06));
  EXPECT_FALSE(l.cpuSampleDue(5.04));
  EXPECT_EQ(l.hung(5.9, false, ""), "");
}

}  // namespace
}  // namespace stickies::supervision
