// The rig's two clocks, driven with injected time: rig::LockstepClock
// (common/rig/lockstep_clock.h: the gate, its time-out, when a loop command
// takes effect) and rig::RealtimeClock (common/rig/realtime_clock.h: frame
// due times, when a loop command takes effect, the observer view's pacing).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "rig/lockstep_clock.h"
#include "rig/projector_timeline.h"
#include "rig/realtime_clock.h"

namespace {

using namespace stickies;
using namespace stickies::rig;
using Action = LockstepClock::Action;

TEST(RigLockstepClock, ReadyFrameRendersAtOnce) {
  LockstepClock c(1.5, 1000.0);
  EXPECT_EQ(c.gate(true, 0, false).action, Action::kRender);
  EXPECT_EQ(c.gate(true, 5'000'000, false).action, Action::kRender);
}

TEST(RigLockstepClock, WaitsForTheCommandAndIsSlowOnlyAfter100ms) {
  LockstepClock c(1.5, 1000.0);
  LockstepClock::Step s = c.gate(false, 1'000'000, false);
  EXPECT_EQ(s.action, Action::kWait);
  EXPECT_EQ(s.wait_ms, 50) << "at most 50 ms per wait, so the heartbeat keeps going";
  EXPECT_FALSE(s.slow);
  s = c.gate(false, 1'000'000 + LockstepClock::kSlowUs, false);
  EXPECT_EQ(s.action, Action::kWait);
  EXPECT_FALSE(s.slow) << "exactly 100 ms is still the normal beat";
  s = c.gate(false, 1'000'000 + LockstepClock::kSlowUs + 1, false);
  EXPECT_TRUE(s.slow);
  EXPECT_EQ(c.gate(true, 1'200'000, false).action, Action::kRender);
  // The next frame's wait starts afresh: not slow.
  s = c.gate(false, 1'300'000, false);
  EXPECT_EQ(s.action, Action::kWait);
  EXPECT_FALSE(s.slow);
}

TEST(RigLockstepClock, GivesUpAtTheTimeoutAndWaitsNoLongerThanTheDeadline) {
  LockstepClock c(1.5, 10.0);
  LockstepClock::Step s = c.gate(false, 1000, false);
  EXPECT_EQ(s.action, Action::kWait);
  EXPECT_EQ(s.wait_ms, 10);
  s = c.gate(false, 10'999, false);
  EXPECT_EQ(s.action, Action::kWait);
  EXPECT_EQ(s.wait_ms, 1) << "never a zero wait (a busy loop)";
  EXPECT_EQ(c.gate(false, 11'000, false).action, Action::kGiveUp);
  // A new frame gets its own 10 ms.
  EXPECT_EQ(c.gate(false, 50'000, false).action, Action::kWait);
  EXPECT_EQ(c.gate(false, 59'999, false).action, Action::kWait);
  EXPECT_EQ(c.gate(false, 60'000, false).action, Action::kGiveUp);
}

TEST(RigLockstepClock, StopGivesUpAtOnceButReadyStillRenders) {
  LockstepClock c(1.5, 1000.0);
  EXPECT_EQ(c.gate(false, 0, true).action, Action::kGiveUp);
  EXPECT_EQ(c.gate(true, 0, true).action, Action::kRender);
}

TEST(RigLockstepClock, LoopCommandTakesEffectAtSeqPlusLatencyAndOpensTheGate) {
  LockstepClock c(1.5, 1000.0);
  EXPECT_DOUBLE_EQ(c.effectiveFrame(10), 11.5);
  ProjectorTimeline tl(1.5);
  // Frame 2 needs seq 0 (0 + 1.5 <= 2): the gate waits until it arrives.
  EXPECT_EQ(c.gate(tl.ready(2), 0, false).action, Action::kWait);
  ProjectorCommand cmd;
  cmd.seq = 0;
  cmd.mode = ProjectorMode::kTrack;
  cmd.fiducial = {Vec2(1, 1), Vec2(9, 1), Vec2(9, 9), Vec2(1, 9)};
  tl.add(cmd, c.effectiveFrame(cmd.seq));
  EXPECT_EQ(c.gate(tl.ready(2), 1000, false).action, Action::kRender);
  EXPECT_EQ(tl.at(1).mode, ProjectorMode::kBlank) << "in effect at 1.5, not before";
  EXPECT_EQ(tl.at(2).mode, ProjectorMode::kTrack);
}

TEST(RigLockstepClock, RejectsBadSettings) {
  EXPECT_THROW(LockstepClock(-1.0, 1000.0), std::invalid_argument);
  EXPECT_THROW(LockstepClock(1.5, 0.0), std::invalid_argument);
  EXPECT_THROW(LockstepClock(1.5, std::nan("")), std::invalid_argument);
}

TEST(RigRealtimeClock, FramesAreDueAtTheCameraRateFromTheStart) {
  RealtimeClock c(400.0, 1.5, 0.0, 13);
  c.start(1000);
  EXPECT_EQ(c.dueUs(0), 1000);
  EXPECT_EQ(c.dueUs(1), 3500);
  EXPECT_EQ(c.dueUs(400), 1'001'000);
  RealtimeClock odd(750.0, 1.5, 0.0, 13);
  odd.start(0);
  EXPECT_EQ(odd.dueUs(1), 1333) << "rounded to the nearest us, not accumulated";
  EXPECT_EQ(odd.dueUs(3), 4000);
}

TEST(RigRealtimeClock, OnTimeCommandTakesEffectLatencyFramesAfterTheExposureItAnswers) {
  RealtimeClock c(400.0, 1.5, 0.0, 13);  // 2500 us per frame
  c.start(0);
  c.exposed(5, 12'600);  // exposure 5, rendered 100 us late
  // Back 0.4 frame after exposure 5: on time, shown at 6.5 as in lock-step.
  EXPECT_DOUBLE_EQ(c.arrivalFrame(13'600), 5.4);
  EXPECT_DOUBLE_EQ(c.effectiveFrame(5, 13'600), 6.5);
  LockstepClock lockstep(1.5, 1000.0);
  EXPECT_DOUBLE_EQ(c.effectiveFrame(5, 13'600), lockstep.effectiveFrame(5)) << "the same plant as lock-step";
  ProjectorTimeline tl(1.5);
  ProjectorCommand cmd;
  cmd.seq = 5;
  cmd.mode = ProjectorMode::kInit;
  tl.add(cmd, c.effectiveFrame(5, 13'600));
  EXPECT_EQ(tl.atTime(6.4).mode, ProjectorMode::kBlank) << "not before 6.5 (the binary frames between exposures)";
  EXPECT_EQ(tl.atTime(6.5).mode, ProjectorMode::kInit);
}

TEST(RigRealtimeClock, LateCommandTakesEffectAtItsArrivalOnTheRigsOwnClock) {
  RealtimeClock c(400.0, 1.5, 0.0, 13);
  c.start(0);
  c.exposed(6, 15'000);
  // Answering exposure 4, back 0.6 frame after exposure 6: 0.1 frame later than 4 + 1.5.
  EXPECT_DOUBLE_EQ(c.effectiveFrame(4, 16'500), 6.6);
  // Back after the rig fell a whole frame behind: shown from the next exposure it renders.
  EXPECT_DOUBLE_EQ(c.effectiveFrame(4, 30'000), 7.0 - 1e-6);
  // The rig's own clock, not the schedule: exposure 6 was made 7500 us after
  // its due time, and a command 0.2 frame after it is 0.2 frame late, not 3.2.
  RealtimeClock behind(400.0, 0.1, 0.0, 13);
  behind.start(0);
  behind.exposed(6, 22'500);
  EXPECT_DOUBLE_EQ(behind.effectiveFrame(6, 23'000), 6.2);
}

TEST(RigRealtimeClock, DeviceLatencyAddsToTheArrival) {
  RealtimeClock c(400.0, 1.5, 1250.0, 13);  // half a frame from the arrival
  c.start(0);
  c.exposed(5, 12'500);
  EXPECT_DOUBLE_EQ(c.effectiveFrame(5, 13'000), 6.5) << "arrival 5.2 + 0.5 < 5 + 1.5";
  EXPECT_DOUBLE_EQ(c.effectiveFrame(5, 15'000), 6.5) << "arrival 6.0 + 0.5 = 5 + 1.5";
  c.exposed(6, 15'000);
  EXPECT_DOUBLE_EQ(c.effectiveFrame(5, 15'500), 6.7) << "arrival 6.2 + 0.5: late";
}

TEST(RigRealtimeClock, BeforeTheFirstExposureTheLatencyAloneDecides) {
  RealtimeClock c(400.0, 1.5, 0.0, 13);
  EXPECT_DOUBLE_EQ(c.arrivalFrame(123), -1.0);
  EXPECT_DOUBLE_EQ(c.effectiveFrame(0, 123), 1.5);
}

TEST(RigRealtimeClock, ObserverViewIsDeferredWhileItWouldMakeTheNextFrameLate) {
  RealtimeClock c(400.0, 1.5, 0.0, 3);
  c.start(0);
  EXPECT_TRUE(c.observerFits(0, 2000)) << "no cost measured yet";
  c.observerDrawn(5000);  // 0.8 * 0 + 0.2 * 5000
  EXPECT_DOUBLE_EQ(c.observerCostUs(), 1000.0);
  // Frame 1 is due at 2500 us: a 1000 us view fits when started by 1500 us.
  EXPECT_TRUE(c.observerFits(0, 1500));
  EXPECT_FALSE(c.observerFits(0, 1501));
  EXPECT_EQ(c.observerDeferred(), 1);
  EXPECT_FALSE(c.observerFits(1, 4001));
  EXPECT_FALSE(c.observerFits(2, 6501));
  EXPECT_EQ(c.observerDeferred(), 3);
  EXPECT_TRUE(c.observerFits(3, 9001)) << "after observer_every frames of waiting it is drawn anyway";
  EXPECT_EQ(c.observerDeferred(), 3);
  EXPECT_FALSE(c.observerFits(4, 11501)) << "and the wait starts again";
}

TEST(RigRealtimeClock, ObserverCostIsSmoothed) {
  RealtimeClock c(400.0, 1.5, 0.0, 13);
  c.observerDrawn(1000);
  c.observerDrawn(1000);
  EXPECT_DOUBLE_EQ(c.observerCostUs(), 360.0);
}

TEST(RigRealtimeClock, RejectsBadSettings) {
  EXPECT_THROW(RealtimeClock(0.0, 1.5, 0.0, 13), std::invalid_argument);
  EXPECT_THROW(RealtimeClock(400.0, -0.5, 0.0, 13), std::invalid_argument);
  EXPECT_THROW(RealtimeClock(400.0, std::nan(""), 0.0, 13), std::invalid_argument);
  EXPECT_THROW(RealtimeClock(400.0, 1.5, -1.0, 13), std::invalid_argument);
  EXPECT_THROW(RealtimeClock(400.0, 1.5, 0.0, -1), std::invalid_argument);
}

}  // namespace
