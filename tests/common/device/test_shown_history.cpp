// The projector side of "what was shown": forwarded commands plus the
// device's reports make the shown-state history; bad reports are ignored
// and counted (device/shown_history.h).
#include <gtest/gtest.h>

#include "device/shown_history.h"

namespace stickies::device {
namespace {

Quad square(double x0) { return {Vec2(x0, 100), Vec2(x0 + 50, 100), Vec2(x0 + 50, 150), Vec2(x0, 150)}; }

DeviceReport report(int64_t now, BoardMode mode, int64_t seq, int64_t first, int64_t start = 0) {
  DeviceReport r;
  r.utime = 1000000 + now * 417;
  r.binary_frame = now;
  r.mode = mode;
  r.cmd_seq = seq;
  r.first_binary_frame = first;
  r.sequence_start_binary_frame = start;
  return r;
}

using O = ShownHistoryBuilder::Outcome;

TEST(ShownHistory, EntriesTakeTheForwardedGeometryAndTheReportedFrames) {
  ShownHistoryBuilder b(4);
  EXPECT_EQ(b.onReport(report(0, BoardMode::kBlank, kStartupSeq, 0)), O::kAdded) << "the power-on state";
  b.onForwarded(BoardMode::kInit, kStartupSeq, Quad{}, square(300));
  EXPECT_EQ(b.onReport(report(12, BoardMode::kInit, kStartupSeq, 12, 12)), O::kAdded);
  b.onForwarded(BoardMode::kHold, 5, square(999), square(999));  // ignored: HOLD shows nothing new
  EXPECT_EQ(b.onReport(report(18, BoardMode::kInit, kStartupSeq, 12, 12)), O::kSameState);
  b.onForwarded(BoardMode::kTrack, 7, square(10), Quad{});
  EXPECT_EQ(b.onReport(report(54, BoardMode::kTrack, 7, 54, 48)), O::kAdded);
  const ShownHistory& h = b.history();
  ASSERT_EQ(h.entries.size(), 3u);
  EXPECT_EQ(h.entries[1].mode, BoardMode::kInit);
  EXPECT_EQ(h.entries[1].init_rect[2], square(300)[2]);
  EXPECT_EQ(h.entries[1].fiducial[2], Vec2(0, 0)) << "an INIT entry carries no fiducial";
  EXPECT_EQ(h.entries[2].cmd_seq, 7);
  EXPECT_EQ(h.entries[2].fiducial[1], square(10)[1]);
  EXPECT_EQ(h.entries[2].first_binary_frame, 54);
  EXPECT_EQ(h.entries[2].sequence_start_binary_frame, 48);
  EXPECT_EQ(h.known_to, 55);
  EXPECT_EQ(h.known_to_utime, 1000000 + 54 * 417);
  EXPECT_EQ(b.dropped(), 0);
}

// The projector's start-up INIT (seq kStartupSeq) is forwarded before the
// device reports its power-on BLANK under the same seq: still the power-on
// state, not a mode mismatch; the INIT once shown takes its rectangle.
TEST(ShownHistory, PowerOnBlankBeforeTheStartupInitIsShown) {
  ShownHistoryBuilder b(4);
  b.onForwarded(BoardMode::kInit, kStartupSeq, Quad{}, square(300));
  EXPECT_EQ(b.onReport(report(58, BoardMode::kBlank, kStartupSeq, 0)), O::kAdded);
  EXPECT_EQ(b.onReport(report(66, BoardMode::kInit, kStartupSeq, 60, 60)), O::kAdded);
  ASSERT_EQ(b.history().entries.size(), 2u);
  EXPECT_EQ(b.history().entries[1].init_rect[0], square(300)[0]);
  EXPECT_EQ(b.dropped(), 0);
  EXPECT_EQ(b.onReport(report(72, BoardMode::kBlank, kStartupSeq, 72)), O::kModeMismatch)
      << "only before any entry: later a BLANK under the INIT's seq is a mismatch";
}

// Statuses were lost (the device's status counter skipped): the history
// starts over from the report after the gap, so nothing extends an older
// state over binary frames no report covered.
TEST(ShownHistory, AReportAfterLostOnesStartsOver) {
  ShownHistoryBuilder b(8);
  b.onForwarded(BoardMode::kTrack, 7, square(10), Quad{});
  b.onForwarded(BoardMode::kTrack, 8, square(11), Quad{});
  b.onForwarded(BoardMode::kTrack, 9, square(12), Quad{});
  ASSERT_EQ(b.onReport(report(42, BoardMode::kTrack, 7, 42)), O::kAdded);
  DeviceReport r = report(60, BoardMode::kTrack, 9, 54);  // 8's report (48) was lost
  r.after_gap = true;
  ASSERT_EQ(b.onReport(r), O::kAdded);
  ASSERT_EQ(b.history().entries.size(), 1u);
  EXPECT_EQ(b.history().entries[0].cmd_seq, 9);
  EXPECT_EQ(b.history().known_to, 61);
  EXPECT_EQ(b.gaps(), 1);
  EXPECT_EQ(b.dropped(), 0);
}

// Capture's merge: a publication that starts after what capture knew leaves
// an unreported stretch between; a reordered older one changes nothing.
TEST(MergeShown, AHistoryThatStartsOverLeavesAnUnreportedStretch) {
  ShownHistoryBuilder p(8);
  p.onForwarded(BoardMode::kTrack, 7, square(10), Quad{});
  p.onForwarded(BoardMode::kTrack, 9, square(12), Quad{});
  ASSERT_EQ(p.onReport(report(42, BoardMode::kTrack, 7, 42)), O::kAdded);
  ShownHistory mine;
  ASSERT_TRUE(mergeShown(mine, p.history(), 64));
  const ShownHistory before = p.history();
  ASSERT_EQ(mine.entries.size(), 1u);
  DeviceReport r = report(60, BoardMode::kTrack, 9, 54);
  r.after_gap = true;
  ASSERT_EQ(p.onReport(r), O::kAdded);
  ASSERT_TRUE(mergeShown(mine, p.history(), 64));
  ASSERT_EQ(mine.entries.size(), 3u);
  EXPECT_EQ(mine.entries[0].cmd_seq, 7);
  EXPECT_TRUE(mine.entries[1].unreported);
  EXPECT_EQ(mine.entries[1].first_binary_frame, 43) << "from the first binary frame capture did not know";
  EXPECT_EQ(mine.entries[2].cmd_seq, 9);
  EXPECT_FALSE(mine.entries[2].unreported);
  EXPECT_EQ(mine.known_to, 61);
  EXPECT_FALSE(mergeShown(mine, before, 64)) << "an older publication";
  EXPECT_EQ(mine.entries.size(), 3u);
  EXPECT_EQ(mine.epoch, 1);
  // The same epoch: a publication that starts later (a publisher that sends
  // only its newest state) continues the history, no stretch.
  ShownHistory again;
  ASSERT_TRUE(mergeShown(again, before, 64));
  ShownHistory later = before;
  later.entries[0].first_binary_frame = 50;
  later.entries[0].cmd_seq = 8;
  later.known_to = 51;
  ASSERT_TRUE(mergeShown(again, later, 64));
  ASSERT_EQ(again.entries.size(), 2u);
  for (const ShownEntry& e : again.entries) EXPECT_FALSE(e.unreported);
}

TEST(ShownHistory, KeepsTheNewestEntries) {
  ShownHistoryBuilder b(3);
  for (int64_t s = 0; s < 6; ++s) {
    b.onForwarded(BoardMode::kTrack, s, square(static_cast<double>(s)), Quad{});
    ASSERT_EQ(b.onReport(report(6 * s + 12, BoardMode::kTrack, s, 6 * s + 12)), O::kAdded);
  }
  ASSERT_EQ(b.history().entries.size(), 3u);
  EXPECT_EQ(b.history().entries.front().cmd_seq, 3);
  EXPECT_EQ(b.history().entries.back().cmd_seq, 5);
}

TEST(ShownHistory, AGarbageSeqIsIgnoredAndCounted) {
  ShownHistoryBuilder b;
  b.onForwarded(BoardMode::kTrack, 10, square(10), Quad{});
  ASSERT_EQ(b.onReport(report(60, BoardMode::kTrack, 10, 60)), O::kAdded);
  EXPECT_EQ(b.onReport(report(66, BoardMode::kTrack, 123456789, 66)), O::kUnknownSeq);
  EXPECT_EQ(b.onReport(report(66, BoardMode::kTrack, -77, 66)), O::kUnknownSeq);
  EXPECT_EQ(b.onReport(report(66, BoardMode::kHold, 10, 60)), O::kModeMismatch) << "HOLD is never shown";
  EXPECT_EQ(b.onReport(report(66, BoardMode::kInit, 10, 66)), O::kModeMismatch) << "seq 10 was a TRACK";
  EXPECT_EQ(b.dropped(), 4);
  ASSERT_EQ(b.history().entries.size(), 1u);
  EXPECT_EQ(b.history().known_to, 61) << "an ignored report vouches for nothing";
}

TEST(ShownHistory, AnOldSeqIsIgnoredAndCounted) {
  ShownHistoryBuilder b;
  for (int64_t s : {10, 11, 12}) b.onForwarded(BoardMode::kTrack, s, square(static_cast<double>(s)), Quad{});
  ASSERT_EQ(b.onReport(report(60, BoardMode::kTrack, 10, 60)), O::kAdded);
  ASSERT_EQ(b.onReport(report(66, BoardMode::kTrack, 12, 66)), O::kAdded);
  // A status that was delayed and reordered: command 11 came before 12.
  EXPECT_EQ(b.onReport(report(72, BoardMode::kTrack, 11, 70)), O::kOldSeq);
  EXPECT_EQ(b.dropped(), 1);
  EXPECT_EQ(b.history().entries.back().cmd_seq, 12);
}

TEST(ShownHistory, ACounterGoingBackIsIgnoredAndCounted) {
  ShownHistoryBuilder b;
  b.onForwarded(BoardMode::kTrack, 10, square(10), Quad{});
  b.onForwarded(BoardMode::kTrack, 11, square(11), Quad{});
  ASSERT_EQ(b.onReport(report(60, BoardMode::kTrack, 10, 60)), O::kAdded);
  EXPECT_EQ(b.onReport(report(54, BoardMode::kTrack, 10, 60)), O::kCounterBack) << "binary frame went back";
  EXPECT_EQ(b.onReport(report(66, BoardMode::kTrack, 11, 48)), O::kCounterBack) << "first shown before seq 10";
  EXPECT_EQ(b.onReport(report(66, BoardMode::kTrack, 11, 72)), O::kCounterBack) << "first shown in the future";
  EXPECT_EQ(b.dropped(), 3);
  EXPECT_EQ(b.onReport(report(66, BoardMode::kTrack, 11, 66)), O::kAdded) << "a good report after the bad ones";
}

TEST(ShownHistory, ACounterThatStartsAgainRestartsTheHistory) {
  // The device was power-cycled: its counter is far below the last report's.
  ShownHistoryBuilder b;
  b.onForwarded(BoardMode::kTrack, 10, square(10), Quad{});
  ASSERT_EQ(b.onReport(report(90000, BoardMode::kTrack, 10, 90000)), O::kAdded);
  b.onForwarded(BoardMode::kInit, kStartupSeq, Quad{}, square(300));
  EXPECT_EQ(b.onReport(report(12, BoardMode::kInit, kStartupSeq, 6, 6)), O::kAdded);
  EXPECT_EQ(b.restarts(), 1);
  EXPECT_EQ(b.dropped(), 0);
  ASSERT_EQ(b.history().entries.size(), 1u);
  EXPECT_EQ(b.history().entries[0].mode, BoardMode::kInit);
  EXPECT_EQ(b.history().known_to, 13);
  // Loop seqs count again from the restart too.
  b.onForwarded(BoardMode::kTrack, 3, square(3), Quad{});
  EXPECT_EQ(b.onReport(report(18, BoardMode::kTrack, 3, 18)), O::kAdded);
}

}  // namespace
}  // namespace stickies::device
