// The board's side of the version-3 status (device/board_sequencer.h), and
// the whole chain a usb projector_state rests on: board status -> device
// report -> shown-state history -> each exposure's pattern and command.
#include <gtest/gtest.h>

#include "device/board_sequencer.h"
#include "device/exposure_map.h"
#include "device/shown_history.h"

namespace stickies::device {
namespace {

constexpr int kPer = 6;

BoardCommand command(uint32_t link, BoardMode mode, int64_t seq) {
  BoardCommand c;
  c.link_seq = link;
  c.mode = mode;
  c.frame_seq = seq;
  if (mode == BoardMode::kTrack) c.fiducial_corners = {10, 10, 60, 10, 60, 60, 10, 60};
  if (mode == BoardMode::kInit) c.init_rect = {300, 200, 620, 200, 620, 520, 300, 520};
  return c;
}

BoardStatus statusAt(BoardSequencer& b, uint64_t now) {
  b.advance(now);
  BoardStatus s;
  s.binary_frame = now;
  b.fill(s, now);
  return s;
}

TEST(BoardSequencer, PowerOnIsBlankSinceFrameZero) {
  BoardSequencer b(kPer);
  const BoardStatus s = statusAt(b, 40);
  EXPECT_EQ(s.mode, BoardMode::kBlank);
  EXPECT_EQ(s.phase, Phase::kNone);
  EXPECT_EQ(s.shown_frame_seq, kStartupSeq);
  EXPECT_EQ(s.shown_since_binary_frame, 0u);
  EXPECT_EQ(s.applied_link_seq, 0u);
  EXPECT_EQ(validate(s), WireError::kOk);
}

TEST(BoardSequencer, ACommandTakesEffectAtTheNextSlotStart) {
  BoardSequencer b(kPer);
  b.onCommand(command(1, BoardMode::kInit, kStartupSeq), 13);  // binary frame 13: slot 2
  EXPECT_FALSE(b.advance(17)) << "not before slot 3 starts";
  EXPECT_EQ(b.waiting(), 1u);
  EXPECT_TRUE(b.advance(18));
  const BoardStatus s = statusAt(b, 18);
  EXPECT_EQ(s.mode, BoardMode::kInit);
  EXPECT_EQ(s.applied_link_seq, 1u);
  EXPECT_EQ(s.shown_since_binary_frame, 18u);
  EXPECT_EQ(s.sequence_start_binary_frame, 18u) << "INIT's WHITE is its first slot";
  EXPECT_EQ(validate(s), WireError::kOk);
}

TEST(BoardSequencer, HoldChangesNothingShownAndTrackAlternatesAcrossCommands) {
  BoardSequencer b(kPer);
  b.onCommand(command(1, BoardMode::kTrack, 100), 31);  // effect 36 = slot 6 (even: F)
  BoardStatus s = statusAt(b, 36);
  EXPECT_EQ(s.phase, Phase::kF);
  EXPECT_EQ(s.sequence_start_binary_frame, 36u);
  b.onCommand(command(2, BoardMode::kHold, 101), 37);
  s = statusAt(b, 42);
  EXPECT_EQ(s.applied_link_seq, 2u);
  EXPECT_EQ(s.applied_frame_seq, 101);
  EXPECT_EQ(s.shown_frame_seq, 100) << "HOLD is applied, never in effect";
  EXPECT_EQ(s.shown_since_binary_frame, 36u);
  EXPECT_EQ(s.phase, Phase::kNotF);
  b.onCommand(command(3, BoardMode::kTrack, 102), 43);  // effect 48 = slot 8
  s = statusAt(b, 48);
  EXPECT_EQ(s.shown_frame_seq, 102);
  EXPECT_EQ(s.shown_since_binary_frame, 48u);
  EXPECT_EQ(s.sequence_start_binary_frame, 36u) << "F / ~F go on across TRACK commands";
  EXPECT_EQ(s.phase, Phase::kF);
  // Entering TRACK at an odd slot: the sequence counts from the even slot before it.
  b.onCommand(command(4, BoardMode::kBlank, kLocalSeq), 49);
  EXPECT_EQ(statusAt(b, 54).mode, BoardMode::kBlank);
  b.onCommand(command(5, BoardMode::kTrack, 103), 61);  // effect 66 = slot 11
  s = statusAt(b, 66);
  EXPECT_EQ(s.shown_since_binary_frame, 66u);
  EXPECT_EQ(s.sequence_start_binary_frame, 60u);
  EXPECT_EQ(s.phase, Phase::kNotF) << "slot 11 is a ~F slot";
  EXPECT_EQ(validate(s), WireError::kOk);
}

// The usb backend's path: every status the board sends becomes a device
// report; the projector's history of them maps each exposure (slot k = the
// camera's trigger k) to the pattern and command the board showed then.
TEST(BoardSequencer, StatusesMapEveryExposureToWhatTheBoardShowed) {
  BoardSequencer board(kPer);
  ShownHistoryBuilder projector(16);
  const ExposureMapConfig map;
  auto forward = [&](uint32_t link, BoardMode mode, int64_t seq, uint64_t now) {
    const BoardCommand c = command(link, mode, seq);
    Quad fid, init;
    for (int i = 0; i < 4; ++i) {
      fid[i] = Vec2(c.fiducial_corners[2 * i], c.fiducial_corners[2 * i + 1]);
      init[i] = Vec2(c.init_rect[2 * i], c.init_rect[2 * i + 1]);
    }
    projector.onForwarded(mode, seq, fid, init);
    board.onCommand(c, now);
  };
  auto report = [&](uint64_t now) {
    const BoardStatus s = statusAt(board, now);
    ASSERT_EQ(validate(s), WireError::kOk);
    const ShownHistoryBuilder::Outcome o = projector.onReport(reportOfStatus(s, 1000000 + static_cast<int64_t>(now)));
    ASSERT_TRUE(o == ShownHistoryBuilder::Outcome::kAdded || o == ShownHistoryBuilder::Outcome::kSameState)
        << toString(o);
  };
  report(0);
  forward(1, BoardMode::kInit, kStartupSeq, 2);  // in effect from slot 1
  for (uint64_t f = 3; f <= 30; f += 3) report(f);
  forward(2, BoardMode::kTrack, 4, 31);          // slot 6 (F)
  for (uint64_t f = 33; f <= 42; f += 3) report(f);
  forward(3, BoardMode::kHold, 5, 43);
  forward(4, BoardMode::kTrack, 6, 44);          // slot 8
  for (uint64_t f = 45; f <= 60; f += 3) report(f);
  const ShownHistory& h = projector.history();
  EXPECT_EQ(projector.dropped(), 0);
  struct Want {
    int64_t slot;
    FramePattern pattern;
    int64_t seq;
  };
  const Want want[] = {{0, FramePattern::kBlank, kStartupSeq}, {1, FramePattern::kWhite, kStartupSeq},
                       {2, FramePattern::kBlack, kStartupSeq}, {3, FramePattern::kAruco, kStartupSeq},
                       {4, FramePattern::kArucoInv, kStartupSeq}, {5, FramePattern::kWhite, kStartupSeq},
                       {6, FramePattern::kF, 4}, {7, FramePattern::kNotF, 4},
                       {8, FramePattern::kF, 6}, {9, FramePattern::kNotF, 6}};
  for (const Want& w : want) {
    const MapResult m = mapExposure(h, Exposure{w.slot, std::nullopt}, map);
    ASSERT_EQ(m.status, MapStatus::kShown) << "slot " << w.slot;
    EXPECT_EQ(m.pattern, w.pattern) << "slot " << w.slot;
    EXPECT_EQ(m.entry.cmd_seq, w.seq) << "slot " << w.slot;
  }
  const MapResult init = mapExposure(h, Exposure{3, std::nullopt}, map);
  EXPECT_EQ(init.entry.init_rect[0], Vec2(300, 200)) << "INIT's rectangle, from the forwarded command";
  const MapResult track = mapExposure(h, Exposure{9, std::nullopt}, map);
  EXPECT_EQ(track.entry.fiducial[2], Vec2(60, 60));
  EXPECT_EQ(mapExposure(h, Exposure{11, std::nullopt}, map).status, MapStatus::kNotYet)
      << "binary frame 66 is not reported yet";
}

}  // namespace
}  // namespace stickies::device
