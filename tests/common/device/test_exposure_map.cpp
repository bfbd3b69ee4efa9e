// The capture side: which reported shown state an exposure saw, from its
// frame counter and / or time stamp (device/exposure_map.h).
#include <gtest/gtest.h>

#include "device/exposure_map.h"

namespace stickies::device {
namespace {

constexpr int kPer = 6;          // binary frames per slot
constexpr int64_t kT0 = 5000000;  // host time of binary frame 0, us
// 2400 binary frames/s: a binary frame every 416.67 us, a slot every 2.5 ms.
int64_t utimeOfSlot(int64_t slot) { return kT0 + slot * 2500; }

ShownEntry entry(BoardMode mode, int64_t seq, int64_t first_slot, int64_t start_slot, double x0 = 0) {
  ShownEntry e;
  e.mode = mode;
  e.cmd_seq = seq;
  e.first_binary_frame = first_slot * kPer;
  e.sequence_start_binary_frame = start_slot * kPer;
  const Quad q{Vec2(x0, 0), Vec2(x0 + 10, 0), Vec2(x0 + 10, 10), Vec2(x0, 10)};
  if (mode == BoardMode::kTrack) e.fiducial = q;
  if (mode == BoardMode::kInit) e.init_rect = q;
  return e;
}

/// BLANK from slot 0, INIT from slot 10 (sequence from 10), TRACK seq 20 from
/// slot 30 (F at slot 30), TRACK seq 21 from slot 32; reported up to slot 40.
ShownHistory history() {
  ShownHistory h;
  h.entries = {entry(BoardMode::kBlank, kStartupSeq, 0, 0), entry(BoardMode::kInit, kStartupSeq, 10, 10, 300),
               entry(BoardMode::kTrack, 20, 30, 30, 20), entry(BoardMode::kTrack, 21, 32, 30, 21)};
  h.known_to = 40 * kPer + 1;
  h.known_to_utime = utimeOfSlot(40);
  return h;
}

Exposure bySlot(int64_t s) { return Exposure{s, std::nullopt}; }

TEST(ExposureMap, EachSlotGetsTheStateShownThenWithItsPattern) {
  const ShownHistory h = history();
  const ExposureMapConfig c;
  MapResult m = mapExposure(h, bySlot(5), c);
  ASSERT_EQ(m.status, MapStatus::kShown);
  EXPECT_EQ(m.pattern, FramePattern::kBlank);
  const FramePattern init[] = {FramePattern::kWhite, FramePattern::kBlack, FramePattern::kAruco,
                               FramePattern::kArucoInv, FramePattern::kWhite};
  for (int i = 0; i < 5; ++i) {
    m = mapExposure(h, bySlot(10 + i), c);
    ASSERT_EQ(m.status, MapStatus::kShown);
    EXPECT_EQ(m.pattern, init[i]) << "slot " << 10 + i;
    EXPECT_EQ(m.entry.init_rect[0].x(), 300) << "the init rectangle, not a fiducial";
  }
  m = mapExposure(h, bySlot(31), c);
  EXPECT_EQ(m.pattern, FramePattern::kNotF);
  EXPECT_EQ(m.entry.cmd_seq, 20);
  m = mapExposure(h, bySlot(32), c);
  EXPECT_EQ(m.pattern, FramePattern::kF) << "the TRACK sequence goes on across commands";
  EXPECT_EQ(m.entry.cmd_seq, 21);
  EXPECT_EQ(m.entry.fiducial[0].x(), 21);
  m = mapExposure(h, bySlot(39), c);
  EXPECT_EQ(m.pattern, FramePattern::kNotF);
}

TEST(ExposureMap, TheTimeStampGivesTheSameSlots) {
  const ShownHistory h = history();
  const ExposureMapConfig c;
  for (int64_t s : {5, 12, 31, 32, 40}) {
    // mid-exposure 200 us after the trigger, +-300 us of clock jitter
    for (int64_t jitter : {-300, 0, 300}) {
      const std::optional<int64_t> t = slotAtTime(h, utimeOfSlot(s) + 200 + jitter, c);
      ASSERT_TRUE(t);
      EXPECT_EQ(*t, s);
      EXPECT_EQ(mapExposure(h, Exposure{std::nullopt, utimeOfSlot(s) + 200 + jitter}, c).slot, s);
    }
  }
}

// An unreported stretch (lost statuses) is unknown, never the older state.
TEST(ExposureMap, AnUnreportedStretchIsUnknown) {
  ShownHistory h = history();
  ShownEntry gap;
  gap.first_binary_frame = 34 * kPer;
  gap.unreported = true;
  h.entries.push_back(gap);
  h.entries.push_back(entry(BoardMode::kTrack, 22, 37, 30, 22));
  const ExposureMapConfig c;
  EXPECT_EQ(mapExposure(h, bySlot(33), c).entry.cmd_seq, 21);
  for (int64_t s : {34, 35, 36}) {
    const MapResult m = mapExposure(h, bySlot(s), c);
    EXPECT_EQ(m.status, MapStatus::kUnknown) << "slot " << s;
    EXPECT_EQ(m.reason, UnknownReason::kReportsLost);
  }
  EXPECT_EQ(mapExposure(h, bySlot(37), c).entry.cmd_seq, 22);
}

TEST(ExposureMap, ASlotNotReportedYetWaits) {
  const ShownHistory h = history();
  EXPECT_EQ(mapExposure(h, bySlot(40), {}).status, MapStatus::kShown);
  EXPECT_EQ(mapExposure(h, bySlot(41), {}).status, MapStatus::kNotYet) << "a command may have taken effect since";
}

TEST(ExposureMap, AnExposureWithNoMatchingShownStateIsUnknown) {
  ShownHistory h = history();
  h.entries.erase(h.entries.begin());  // the oldest state is no longer kept
  MapResult m = mapExposure(h, bySlot(5), {});
  EXPECT_EQ(m.status, MapStatus::kUnknown);
  EXPECT_EQ(m.reason, UnknownReason::kBeforeHistory);
  EXPECT_EQ(m.pattern, FramePattern::kUnknown);
  EXPECT_EQ(mapExposure(ShownHistory{}, bySlot(5), {}).reason, UnknownReason::kNoReport);
  EXPECT_EQ(mapExposure(history(), Exposure{}, {}).reason, UnknownReason::kNoCounterOrTime);
}

TEST(ExposureMap, AMissedTriggerIsCaughtByTheTimeStamp) {
  // The camera missed the trigger of slot 35: from then on its counter says
  // slot 35 for the exposure of slot 36, and so on.
  const ShownHistory h = history();
  const ExposureMapConfig c;
  EXPECT_EQ(mapExposure(h, Exposure{34, utimeOfSlot(34) + 200}, c).status, MapStatus::kShown);
  const MapResult m = mapExposure(h, Exposure{35, utimeOfSlot(36) + 200}, c);
  EXPECT_EQ(m.status, MapStatus::kUnknown);
  EXPECT_EQ(m.reason, UnknownReason::kCounterClockMismatch);
}

TEST(ExposureMap, AWrappingFrameCounterCountsOn) {
  // GigE Vision 1.x frame ids: 1..65535, then 1 again (0 is never sent);
  // id 1 = slot 0. The device has reported up to slot 65540.
  ShownHistory h;
  h.entries = {entry(BoardMode::kTrack, 7, 65530, 0)};
  h.known_to = 65540 * kPer + 1;
  h.known_to_utime = utimeOfSlot(65540);
  const ExposureMapConfig c;
  EXPECT_EQ(slotFromFrameId(65534, 0, h, c), 65533);
  EXPECT_EQ(slotFromFrameId(65535, 0, h, c), 65534);
  EXPECT_EQ(slotFromFrameId(1, 0, h, c), 65535) << "after the wrap the slots count on";
  EXPECT_EQ(slotFromFrameId(2, 0, h, c), 65536);
  EXPECT_EQ(slotFromFrameId(6, 0, h, c), 65540);
  EXPECT_EQ(slotFromFrameId(1, 100, h, c), 65635) << "offset: id 1 = slot 100, and again 65535 slots later";
  EXPECT_FALSE(slotFromFrameId(0, 0, h, c)) << "0 is not a frame id";
  EXPECT_FALSE(slotFromFrameId(70000, 0, h, c));
  EXPECT_FALSE(slotFromFrameId(1, 0, ShownHistory{}, c)) << "no report to anchor to";
  // Before the wrap, near the start of a run: id 3 = slot 2.
  ShownHistory early = h;
  early.known_to = 10 * kPer + 1;
  EXPECT_EQ(slotFromFrameId(3, 0, early, c), 2);
  // The slots across the wrap map as any other: F, ~F, F.
  for (uint64_t id : {65535u, 1u, 2u}) {
    const std::optional<int64_t> s = slotFromFrameId(id, 0, h, c);
    ASSERT_TRUE(s);
    EXPECT_EQ(mapExposure(h, bySlot(*s), c).pattern, (*s % 2 == 0) ? FramePattern::kF : FramePattern::kNotF);
  }
}

}  // namespace
}  // namespace stickies::device
