// rig::ProjectorTimeline (common/rig/projector_timeline.h): the lock-step
// gate, when commands take effect, HOLD, duplicates, time-outs, late
// commands, and the pattern shown at an exposure.
#include <gtest/gtest.h>

#include <cmath>

#include "rig/projector_timeline.h"
#include "stickies/frame_t.hpp"

namespace stickies::rig {
namespace {

// frame_t::PATTERN_* by value (the LCM constants have no out-of-line definition to bind a reference to).
constexpr int8_t kF = frame_t::PATTERN_F, kNotF = frame_t::PATTERN_NOT_F, kWhite = frame_t::PATTERN_WHITE,
                 kBlack = frame_t::PATTERN_BLACK, kAruco = frame_t::PATTERN_ARUCO,
                 kArucoInv = frame_t::PATTERN_ARUCO_INV, kBlankPattern = frame_t::PATTERN_BLANK;

Quad square(double x, double y, double s = 100.0) {
  return {Vec2(x, y), Vec2(x + s, y), Vec2(x + s, y + s), Vec2(x, y + s)};
}

ProjectorCommand track(int64_t seq, double x = 100.0) {
  ProjectorCommand c;
  c.seq = seq;
  c.mode = ProjectorMode::kTrack;
  c.fiducial = square(x, 200.0);
  return c;
}

ProjectorCommand hold(int64_t seq) {
  ProjectorCommand c;
  c.seq = seq;
  c.hold = true;
  c.mode = ProjectorMode::kTrack;  // ignored: HOLD changes nothing
  c.fiducial = square(999.0, 999.0);
  return c;
}

ProjectorCommand init(int64_t seq, const Quad& rect) {
  ProjectorCommand c;
  c.seq = seq;
  c.mode = ProjectorMode::kInit;
  c.init_rect = rect;
  return c;
}

// ---- the gate ----------------------------------------------------------

// ready(t) <=> every seq s >= 0 with s + latency <= t has arrived. For each
// latency, commands arrive one at a time in order and the gate is probed
// against a brute-force evaluation of that definition.
class TimelineGate : public ::testing::TestWithParam<double> {};

TEST_P(TimelineGate, ReadyExactlyWhenEveryDueSeqArrived) {
  const double latency = GetParam();
  ProjectorTimeline tl(latency);
  int64_t arrived_up_to = -1;  // seqs 0..arrived_up_to have arrived
  auto expected = [&](int64_t t) {
    for (int64_t s = 0; static_cast<double>(s) + latency <= static_cast<double>(t); ++s)
      if (s > arrived_up_to) return false;
    return true;
  };
  for (int64_t t = 0; t < 40; ++t) {
    // Before anything new arrives, probe t.
    EXPECT_EQ(tl.ready(t), expected(t)) << "latency " << latency << ", frame " << t << ", arrived up to "
                                        << arrived_up_to;
    // The pipeline answers frame t - 1 (so at most seq t - 1 exists before frame t is rendered).
    if (t >= 1) {
      ASSERT_TRUE(tl.addLockstep(hold(t - 1)));
      arrived_up_to = t - 1;
    }
    EXPECT_EQ(tl.ready(t), expected(t)) << "latency " << latency << ", frame " << t;
    // In the loop frame t is then always renderable for latency >= 1.
    EXPECT_TRUE(tl.ready(t)) << "latency " << latency << ", frame " << t;
  }
}

TEST_P(TimelineGate, DueSeqIsTheLastSeqWhoseEffectPrecedesTheFrame) {
  const double latency = GetParam();
  ProjectorTimeline tl(latency);
  for (int64_t t = 0; t < 20; ++t) {
    const int64_t due = tl.dueSeq(t);
    EXPECT_LE(static_cast<double>(due) + latency, static_cast<double>(t));
    EXPECT_GT(static_cast<double>(due + 1) + latency, static_cast<double>(t));
  }
  // The documented examples.
  if (latency == 1.0) {
    EXPECT_EQ(tl.dueSeq(10), 9);
  }
  if (latency == 1.5) {
    EXPECT_EQ(tl.dueSeq(10), 8);
  }
  if (latency == 2.0) {
    EXPECT_EQ(tl.dueSeq(10), 8);
  }
}

TEST_P(TimelineGate, OutOfOrderArrivalsOpenTheGateOnlyWhenTheHoleIsFilled) {
  const double latency = GetParam();
  ProjectorTimeline tl(latency);
  const int64_t t = 10;
  const int64_t due = tl.dueSeq(t);
  ASSERT_GE(due, 3);
  for (int64_t s = 0; s <= due; ++s)
    if (s != 3) tl.addLockstep(hold(s));
  EXPECT_FALSE(tl.ready(t)) << "seq 3 is missing";
  EXPECT_FALSE(tl.ready(t)) << "asking twice changes nothing";
  tl.addLockstep(track(3));
  EXPECT_TRUE(tl.ready(t));
  EXPECT_FALSE(tl.ready(t + 1)) << "seq " << due + 1 << " is due at " << t + 1 << " and has not arrived";
}

INSTANTIATE_TEST_SUITE_P(Latencies, TimelineGate, ::testing::Values(1.0, 1.5, 2.0),
                         [](const ::testing::TestParamInfo<double>& i) {
                           return "latency_" + std::to_string(static_cast<int>(std::lround(i.param * 10)));
                         });

TEST(ProjectorTimeline, NothingIsDueBeforeTheLatency) {
  ProjectorTimeline tl(1.5);
  EXPECT_TRUE(tl.ready(0));
  EXPECT_TRUE(tl.ready(1));  // seq 0 takes effect at 1.5
  EXPECT_FALSE(tl.ready(2));
  EXPECT_EQ(tl.dueSeq(0), -2);
  EXPECT_EQ(tl.dueSeq(1), -1);
}

TEST(ProjectorTimeline, RejectsNegativeOrNonFiniteLatency) {
  for (double bad : {-1.0, std::nan(""), HUGE_VAL})
    EXPECT_THROW(ProjectorTimeline{bad}, std::invalid_argument) << bad;
}

// ---- when commands take effect -----------------------------------------

TEST(ProjectorTimeline, CommandTakesEffectAtSeqPlusLatency) {
  for (double latency : {1.0, 1.5, 2.0}) {
    ProjectorTimeline tl(latency);
    tl.addLockstep(track(5, 300.0));
    const int64_t first = static_cast<int64_t>(std::ceil(5.0 + latency));
    for (int64_t t = 0; t < first; ++t) EXPECT_EQ(tl.at(t).cmd_seq, -1) << "latency " << latency << " frame " << t;
    const ShownState& s = tl.at(first);
    EXPECT_EQ(s.cmd_seq, 5) << "latency " << latency;
    EXPECT_EQ(s.mode, ProjectorMode::kTrack);
    EXPECT_DOUBLE_EQ(s.fiducial[0].x(), 300.0);
  }
}

TEST(ProjectorTimeline, CommandsAppliedInOrderOfEffectWhateverTheArrivalOrder) {
  ProjectorTimeline tl(1.5);
  // Arrive out of order; all due by frame 6 (effects 1.5 .. 5.5).
  tl.addLockstep(track(2, 120.0));
  tl.addLockstep(track(0, 100.0));
  tl.addLockstep(track(4, 140.0));
  tl.addLockstep(track(1, 110.0));
  tl.addLockstep(track(3, 130.0));
  EXPECT_EQ(tl.at(1).cmd_seq, -1);
  EXPECT_EQ(tl.at(2).cmd_seq, 0);  // 1.5 <= 2
  EXPECT_EQ(tl.at(3).cmd_seq, 1);
  EXPECT_EQ(tl.at(4).cmd_seq, 2);
  EXPECT_EQ(tl.at(5).cmd_seq, 3);
  const ShownState& s = tl.at(6);
  EXPECT_EQ(s.cmd_seq, 4);
  EXPECT_DOUBLE_EQ(s.fiducial[0].x(), 140.0);
}

TEST(ProjectorTimeline, SkippedFramesApplyEveryDueCommandLatestWins) {
  ProjectorTimeline tl(1.0);
  for (int64_t s = 0; s < 5; ++s) tl.addLockstep(track(s, 100.0 + s));
  const ShownState& st = tl.at(10);
  EXPECT_EQ(st.cmd_seq, 4);
  EXPECT_DOUBLE_EQ(st.fiducial[0].x(), 104.0);
}

TEST(ProjectorTimeline, HoldCountsAsArrivedButChangesNothing) {
  ProjectorTimeline tl(1.5);
  tl.addLockstep(track(0, 100.0));
  tl.addLockstep(hold(1));
  tl.addLockstep(hold(2));
  EXPECT_TRUE(tl.ready(4));  // seqs 0..2 due at 4 (2 + 1.5 <= 4)
  EXPECT_EQ(tl.received(), 3);
  const ShownState& s = tl.at(4);
  EXPECT_EQ(s.cmd_seq, 0) << "a HOLD does not become the command in effect";
  EXPECT_EQ(s.mode, ProjectorMode::kTrack);
  EXPECT_DOUBLE_EQ(s.fiducial[0].x(), 100.0) << "the HOLD's corners are ignored";
  EXPECT_EQ(s.mode_since, 4) << "first frame shown in TRACK";
}

TEST(ProjectorTimeline, DuplicatesIgnored) {
  ProjectorTimeline tl(1.5);
  EXPECT_TRUE(tl.addLockstep(track(0, 100.0)));
  EXPECT_FALSE(tl.addLockstep(track(0, 500.0))) << "second copy of seq 0";
  EXPECT_FALSE(tl.addLockstep(hold(0)));
  EXPECT_EQ(tl.received(), 1);
  EXPECT_DOUBLE_EQ(tl.at(3).fiducial[0].x(), 100.0);
  // Still ignored after it was applied.
  EXPECT_FALSE(tl.addLockstep(track(0, 500.0)));
  EXPECT_DOUBLE_EQ(tl.at(4).fiducial[0].x(), 100.0);
}

TEST(ProjectorTimeline, StartUpStateAppliesAtOnceAndIsNotASeq) {
  ProjectorTimeline tl(1.5);
  const Quad rect = square(350.0, 220.0, 320.0);
  ProjectorCommand c = init(-1, rect);
  EXPECT_TRUE(tl.add(c, -1e18));
  EXPECT_TRUE(tl.add(c, -1e18)) << "seq -1 is not a camera frame: repeats are not duplicates";
  const ShownState& s = tl.at(0);
  EXPECT_EQ(s.mode, ProjectorMode::kInit);
  EXPECT_EQ(s.cmd_seq, -1);
  EXPECT_DOUBLE_EQ(s.init_rect[0].x(), 350.0);
  EXPECT_FALSE(tl.ready(2)) << "the start-up state does not answer seq 0";
}

TEST(ProjectorTimeline, MarkTimedOutCountsTheMissingAndOpensTheGate) {
  ProjectorTimeline tl(1.5);
  // Seqs 0..7 are due at frame 9 (7 + 1.5 <= 9 < 8 + 1.5). 2 and 5 never arrive.
  for (int64_t s = 0; s <= 7; ++s)
    if (s != 2 && s != 5) tl.addLockstep(hold(s));
  EXPECT_FALSE(tl.ready(9));
  EXPECT_EQ(tl.markTimedOut(9), 2);
  EXPECT_EQ(tl.timedOut(), 2);
  EXPECT_TRUE(tl.ready(9));
  // Nothing more is missing for frame 9; a second call finds nothing.
  EXPECT_EQ(tl.markTimedOut(9), 0);
  EXPECT_EQ(tl.timedOut(), 2);
  // Frame 10 needs seq 8, which is missing.
  EXPECT_FALSE(tl.ready(10));
  EXPECT_EQ(tl.markTimedOut(10), 1);
  EXPECT_EQ(tl.timedOut(), 3);
  EXPECT_TRUE(tl.ready(10));
  // Frame 11 needs seq 9.
  EXPECT_FALSE(tl.ready(11));
  tl.addLockstep(hold(9));
  EXPECT_TRUE(tl.ready(11)) << "seq 9 arrived";
  EXPECT_EQ(tl.timedOut(), 3);
}

TEST(ProjectorTimeline, LateCommandAfterTimeOutIsStillAppliedOnce) {
  ProjectorTimeline tl(1.5);
  tl.addLockstep(track(0, 100.0));
  tl.addLockstep(hold(1));
  // seq 2 is due at frame 4 (3.5) and has not come.
  EXPECT_FALSE(tl.ready(4));
  EXPECT_EQ(tl.markTimedOut(4), 1);
  EXPECT_EQ(tl.at(4).cmd_seq, 0);
  // It arrives late: shown at the next exposure, never twice.
  EXPECT_TRUE(tl.addLockstep(track(2, 220.0)));
  EXPECT_FALSE(tl.addLockstep(track(2, 220.0)));
  const ShownState& s = tl.at(5);
  EXPECT_EQ(s.cmd_seq, 2);
  EXPECT_DOUBLE_EQ(s.fiducial[0].x(), 220.0);
  EXPECT_EQ(tl.timedOut(), 1) << "a late arrival does not undo the time-out count";
}

// The header: "The state during exposure t is the latest command with
// effective <= t". A command that timed out and arrives after a newer one was
// already shown must not bring the older state back.
TEST(ProjectorTimeline, LateCommandDoesNotReplaceANewerOneAlreadyShown) {
  ProjectorTimeline tl(1.5);
  for (int64_t s = 0; s <= 4; ++s) tl.addLockstep(track(s, 100.0 + s));
  EXPECT_FALSE(tl.ready(7));  // seq 5 (effect 6.5) missing
  EXPECT_EQ(tl.markTimedOut(7), 1);
  EXPECT_EQ(tl.at(7).cmd_seq, 4);
  tl.addLockstep(track(6, 106.0));  // effect 7.5
  ASSERT_TRUE(tl.ready(8));
  EXPECT_EQ(tl.at(8).cmd_seq, 6);
  tl.addLockstep(track(5, 105.0));  // the late one (effect 6.5, older than what is shown)
  const ShownState& s = tl.at(9);
  EXPECT_EQ(s.cmd_seq, 6) << "the late seq 5 replaced the newer seq 6 already on screen";
  EXPECT_DOUBLE_EQ(s.fiducial[0].x(), 106.0);
}

// ---- patterns ---------------------------------------------------------

TEST(ProjectorTimeline, TrackAlternatesFAndNotFByFrameParity) {
  ShownState s;
  s.mode = ProjectorMode::kTrack;
  for (int64_t since : {0, 3}) {
    s.mode_since = since;
    for (int64_t t = 4; t < 12; ++t)
      EXPECT_EQ(patternAt(s, t), t % 2 == 0 ? kF : kNotF)
          << "frame " << t << ", mode since " << since << ": parity of the frame, not of the mode";
  }
}

TEST(ProjectorTimeline, InitCyclesFromModeSince) {
  ShownState s;
  s.mode = ProjectorMode::kInit;
  const int8_t cycle[4] = {kWhite, kBlack, kAruco,
                           kArucoInv};
  for (int64_t since : {0, 5, 7}) {
    s.mode_since = since;
    for (int64_t t = since; t < since + 9; ++t)
      EXPECT_EQ(patternAt(s, t), cycle[(t - since) % 4]) << "frame " << t << ", since " << since;
  }
}

TEST(ProjectorTimeline, BlankShowsBlank) {
  ShownState s;
  s.mode = ProjectorMode::kBlank;
  for (int64_t t = 0; t < 4; ++t) EXPECT_EQ(patternAt(s, t), kBlankPattern);
}

TEST(ProjectorTimeline, ModeSinceIsTheFirstFrameShownInTheMode) {
  ProjectorTimeline tl(1.5);
  tl.add(init(-1, square(350.0, 220.0, 320.0)), -1e18);
  EXPECT_EQ(tl.at(0).mode_since, 0);
  EXPECT_EQ(patternAt(tl.at(0), 0), kWhite);
  tl.addLockstep(hold(0));
  tl.addLockstep(hold(1));
  EXPECT_EQ(patternAt(tl.at(1), 1), kBlack);
  EXPECT_EQ(patternAt(tl.at(2), 2), kAruco);
  EXPECT_EQ(patternAt(tl.at(3), 3), kArucoInv);
  tl.addLockstep(track(2));  // effect 3.5
  const ShownState& s = tl.at(4);
  EXPECT_EQ(s.mode, ProjectorMode::kTrack);
  EXPECT_EQ(s.mode_since, 4);
  EXPECT_EQ(patternAt(s, 4), kF);
  tl.addLockstep(track(3));  // same mode: mode_since stays
  EXPECT_EQ(tl.at(5).mode_since, 4);
  EXPECT_EQ(patternAt(tl.at(5), 5), kNotF);
  // Back to INIT at 7 (seq 5, effect 6.5): the cycle restarts with WHITE there.
  tl.addLockstep(hold(4));
  tl.addLockstep(init(5, square(300.0, 200.0, 300.0)));
  EXPECT_EQ(tl.at(6).mode, ProjectorMode::kTrack);
  const ShownState& i = tl.at(7);
  EXPECT_EQ(i.mode, ProjectorMode::kInit);
  EXPECT_EQ(i.mode_since, 7);
  EXPECT_DOUBLE_EQ(i.init_rect[0].x(), 300.0);
  EXPECT_EQ(patternAt(i, 7), kWhite);
  EXPECT_EQ(patternAt(tl.at(8), 8), kBlack);
}

TEST(ProjectorTimeline, TrackKeepsTheInitRectAndInitKeepsTheFiducial) {
  ProjectorTimeline tl(1.0);
  tl.addLockstep(init(0, square(300.0, 200.0, 300.0)));
  tl.addLockstep(track(1, 123.0));
  const ShownState& s = tl.at(2);
  EXPECT_EQ(s.mode, ProjectorMode::kTrack);
  EXPECT_DOUBLE_EQ(s.init_rect[0].x(), 300.0);
  tl.addLockstep(init(2, square(310.0, 200.0, 300.0)));
  const ShownState& i = tl.at(3);
  EXPECT_DOUBLE_EQ(i.fiducial[0].x(), 123.0);
  EXPECT_DOUBLE_EQ(i.init_rect[0].x(), 310.0);
}

}  // namespace
}  // namespace stickies::rig
