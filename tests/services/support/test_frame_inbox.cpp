// FrameInbox (services/support/frame_inbox.h): the capacity given is the
// window of frames kept, and an inline crop lands in a black full-size image
// whose buffer is allocated once: every slot's at the first inline frame.
#include <gtest/gtest.h>

#include "support/frame_inbox.h"

namespace stickies::support {
namespace {

frame_t inlineFrame(int64_t seq, int w, int h, int rx, int ry, int rw, int rh, uint8_t value) {
  frame_t f{};
  f.seq = seq;
  f.width = w;
  f.height = h;
  f.transport = frame_t::TRANSPORT_INLINE;
  f.roi_x = static_cast<int16_t>(rx);
  f.roi_y = static_cast<int16_t>(ry);
  f.roi_width = static_cast<int16_t>(rw);
  f.roi_height = static_cast<int16_t>(rh);
  f.data_size = rw * rh;
  f.data.assign(static_cast<size_t>(rw * rh), value);
  return f;
}

TEST(FrameInbox, KeepsTheWindowItWasGiven) {
  FrameInbox inbox(64, 48, 32);
  EXPECT_EQ(inbox.capacity(), 32);
  for (int64_t s = 0; s < 40; ++s) ASSERT_TRUE(inbox.add(inlineFrame(s, 64, 48, 0, 0, 64, 48, 1), 0));
  EXPECT_EQ(inbox.find(7), nullptr);  // 40 - 32 frames ago
  ASSERT_NE(inbox.find(8), nullptr);
  ASSERT_NE(inbox.find(39), nullptr);
  EXPECT_EQ(inbox.latest()->seq, 39);
  FrameInbox small(64, 48);  // the default window
  for (int64_t s = 0; s < 40; ++s) small.add(inlineFrame(s, 64, 48, 0, 0, 64, 48, 1), 0);
  EXPECT_EQ(small.find(31), nullptr);
  EXPECT_NE(small.find(32), nullptr);
}

TEST(FrameInbox, ACropAfterAWholeFrameIsBlackOutsideTheCrop) {
  FrameInbox inbox(64, 48, 2);
  ASSERT_TRUE(inbox.add(inlineFrame(0, 64, 48, 0, 0, 64, 48, 200), 0));
  ASSERT_TRUE(inbox.add(inlineFrame(2, 64, 48, 10, 5, 20, 10, 77), 0));  // same slot as 0
  cv::Mat px = inbox.acquire(2);
  ASSERT_FALSE(px.empty());
  EXPECT_EQ(px.cols, 64);
  EXPECT_EQ(px.rows, 48);
  EXPECT_EQ(px.at<uint8_t>(5, 10), 77);
  EXPECT_EQ(px.at<uint8_t>(14, 29), 77);
  EXPECT_EQ(px.at<uint8_t>(0, 0), 0);     // not the old whole frame's 200
  EXPECT_EQ(px.at<uint8_t>(15, 30), 0);
  EXPECT_TRUE(inbox.release(2));
  EXPECT_TRUE(inbox.covers(2, 10, 5, 20, 10));
  EXPECT_FALSE(inbox.covers(2, 9, 5, 20, 10));
}

// The first frame makes the buffers of all slots; frames of that size make
// none, and a larger one later grows its own slot only.
TEST(FrameInbox, TheFirstInlineFrameAllocatesEverySlot) {
  FrameInbox inbox(128, 96, 4);
  EXPECT_EQ(inbox.bufferBytes(), 0u);
  ASSERT_TRUE(inbox.add(inlineFrame(0, 64, 48, 0, 0, 64, 48, 1), 0));
  EXPECT_EQ(inbox.bufferBytes(), 4u * 64 * 48);
  for (int64_t s = 1; s < 9; ++s) ASSERT_TRUE(inbox.add(inlineFrame(s, 64, 48, 8, 8, 16, 16, static_cast<uint8_t>(s)), 0));
  EXPECT_EQ(inbox.bufferBytes(), 4u * 64 * 48);
  ASSERT_TRUE(inbox.add(inlineFrame(9, 80, 60, 0, 0, 80, 60, 9), 0));  // slot 1 grows
  EXPECT_EQ(inbox.bufferBytes(), 3u * 64 * 48 + 80u * 60);
  for (int64_t s = 6; s < 10; ++s) {
    cv::Mat px = inbox.acquire(s);
    ASSERT_FALSE(px.empty()) << s;
    EXPECT_EQ(px.at<uint8_t>(10, 10), static_cast<uint8_t>(s)) << s;
    EXPECT_TRUE(inbox.release(s));
  }
  EXPECT_EQ(inbox.acquire(9).cols, 80);
}

TEST(FrameInbox, AFrameLargerThanTheMaximumIsRefused) {
  FrameInbox inbox(64, 48, 4);
  EXPECT_FALSE(inbox.add(inlineFrame(0, 65, 48, 0, 0, 65, 48, 1), 0));
  EXPECT_EQ(inbox.malformed(), 1u);
  EXPECT_EQ(inbox.find(0), nullptr);
}

}  // namespace
}  // namespace stickies::support
