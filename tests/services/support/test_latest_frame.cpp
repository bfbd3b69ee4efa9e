// LatestFrame (services/support/latest_frame.h): a tracker on the bulk URL
// handles the newest frames of each drain (those exposed within
// keep_within_us of the newest, oldest first); every older one is handed
// back to be answered, none is lost or handled twice.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "support/latest_frame.h"

namespace stickies::support {
namespace {

frame_t frameOf(int64_t seq, size_t bytes) {
  frame_t f{};
  f.seq = seq;
  f.exposure_utime = 1'000'000 + seq * 2500;  // 400 fps
  f.transport = frame_t::TRANSPORT_INLINE;
  f.data_size = static_cast<int32_t>(bytes);
  f.data.assign(bytes, static_cast<uint8_t>(seq));
  return f;
}

TEST(LatestFrame, KeepsTheNewestAndHandsBackTheOthers) {
  std::vector<int64_t> superseded, handled;
  LatestFrame latest([&](const frame_t& f, int64_t) { superseded.push_back(f.seq); });
  const LatestFrame::Handler handle = [&](const frame_t& f, int64_t rt) {
    handled.push_back(f.seq);
    EXPECT_EQ(rt, 1000 + f.seq);
    EXPECT_EQ(f.data.size(), 100u);
    EXPECT_EQ(f.data[0], static_cast<uint8_t>(f.seq));
  };
  EXPECT_FALSE(latest.take(handle));
  latest.put(frameOf(1, 100), 1001);
  EXPECT_TRUE(latest.take(handle));
  EXPECT_FALSE(latest.take(handle));  // once
  for (int64_t s = 2; s <= 5; ++s) latest.put(frameOf(s, 100), 1000 + s);  // a tracker 4 frames behind
  EXPECT_TRUE(latest.take(handle));
  EXPECT_EQ(handled, (std::vector<int64_t>{1, 5}));
  EXPECT_EQ(superseded, (std::vector<int64_t>{2, 3, 4}));
  EXPECT_EQ(latest.superseded(), 3u);
  EXPECT_EQ(latest.maxBurst(), 4);
}

// A tracker one or two frames behind (its first frame after an
// initialisation took longer) handles them all, in order; one behind by more
// than keep_within_us jumps: the older ones are answered as superseded.
TEST(LatestFrame, FramesWithinTheKeptSpanAreHandledInOrder) {
  std::vector<int64_t> superseded, handled;
  LatestFrame latest([&](const frame_t& f, int64_t) { superseded.push_back(f.seq); }, 5000);  // 2 frame periods
  const LatestFrame::Handler handle = [&](const frame_t& f, int64_t) { handled.push_back(f.seq); };
  for (int64_t s = 1; s <= 3; ++s) latest.put(frameOf(s, 100), 0);  // 2 frames behind: 1 is 5 ms before 3
  while (latest.take(handle)) {
  }
  EXPECT_EQ(handled, (std::vector<int64_t>{1, 2, 3}));
  EXPECT_TRUE(superseded.empty());
  for (int64_t s = 4; s <= 9; ++s) latest.put(frameOf(s, 100), 0);  // 5 behind: only 7, 8, 9 are within 5 ms of 9
  while (latest.take(handle)) {
  }
  EXPECT_EQ(handled, (std::vector<int64_t>{1, 2, 3, 7, 8, 9}));
  EXPECT_EQ(superseded, (std::vector<int64_t>{4, 5, 6}));
  EXPECT_EQ(latest.superseded(), 3u);
}

// A span longer than the slots: the oldest of a full set goes first.
TEST(LatestFrame, AFullSetSupersedesItsOldest) {
  std::vector<int64_t> superseded, handled;
  LatestFrame latest([&](const frame_t& f, int64_t) { superseded.push_back(f.seq); }, 1'000'000);
  const auto n = static_cast<int64_t>(LatestFrame::kCapacity);
  for (int64_t s = 1; s <= n + 2; ++s) latest.put(frameOf(s, 100), 0);
  EXPECT_EQ(latest.kept(), LatestFrame::kCapacity);
  while (latest.take([&](const frame_t& f, int64_t) { handled.push_back(f.seq); })) {
  }
  EXPECT_EQ(superseded, (std::vector<int64_t>{1, 2}));
  std::vector<int64_t> want;
  for (int64_t s = 3; s <= n + 2; ++s) want.push_back(s);
  EXPECT_EQ(handled, want);
}

TEST(LatestFrame, ASteadyStreamReusesTheSlotsBuffers) {
  LatestFrame latest([](const frame_t&, int64_t) {}, 5000);
  const LatestFrame::Handler none = [](const frame_t&, int64_t) {};
  std::set<const uint8_t*> buffers;
  for (int64_t s = 1; s < 80; ++s) {
    const bool first_round = s <= static_cast<int64_t>(LatestFrame::kCapacity);
    latest.put(frameOf(s, first_round ? 5000 : 4000 + static_cast<size_t>(s % 50)), 0);  // none larger than the first ones
    const uint8_t* p = nullptr;
    latest.take([&](const frame_t& f, int64_t) { p = f.data.data(); });
    buffers.insert(p);
  }
  EXPECT_LE(buffers.size(), LatestFrame::kCapacity) << "a slot reallocated its buffer";
  EXPECT_FALSE(latest.take(none));
  EXPECT_EQ(latest.maxBurst(), 1);
}

// reserve() at the first frame sizes every slot: the frames kept later
// (none larger) are copied into those buffers, none is allocated then. While
// frames are kept it changes nothing.
TEST(LatestFrame, ReserveSizesEverySlotBeforeAnyIsKept) {
  LatestFrame latest([](const frame_t&, int64_t) {}, 1'000'000);
  latest.reserve(5000);
  std::set<const uint8_t*> reserved, used;
  for (size_t i = 0; i < LatestFrame::kCapacity; ++i) {
    latest.put(frameOf(static_cast<int64_t>(i), 1), 0);
  }
  while (latest.take([&](const frame_t& f, int64_t) { reserved.insert(f.data.data()); })) {
  }
  EXPECT_EQ(reserved.size(), LatestFrame::kCapacity);
  latest.put(frameOf(100, 5000), 0);
  latest.reserve(9000);  // a frame is kept: no-op, its pixels stay
  for (int64_t s = 101; s < 140; ++s) latest.put(frameOf(s, 3000 + static_cast<size_t>(s)), 0);
  bool first = true;
  while (latest.take([&](const frame_t& f, int64_t) {
    used.insert(f.data.data());
    if (first) {
      EXPECT_EQ(f.data.size(), 3000u + 132);  // the oldest of the last 8 kept
    }
    first = false;
  })) {
  }
  for (const uint8_t* p : used) EXPECT_TRUE(reserved.count(p)) << "a slot reallocated its buffer";
}

}  // namespace
}  // namespace stickies::support
