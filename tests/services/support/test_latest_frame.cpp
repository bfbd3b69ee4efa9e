// LatestFrame (services/support/latest_frame.h): a tracker on the bulk URL
// handles only the newest frame of each drain; every older one is handed
// back to be answered, none is lost or handled twice.
#include <gtest/gtest.h>

#include <vector>

#include "support/latest_frame.h"

namespace stickies::support {
namespace {

frame_t frameOf(int64_t seq, size_t bytes) {
  frame_t f{};
  f.seq = seq;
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

TEST(LatestFrame, ASteadyStreamReusesTheHeldBuffer) {
  LatestFrame latest([](const frame_t&, int64_t) {});
  const LatestFrame::Handler none = [](const frame_t&, int64_t) {};
  latest.put(frameOf(1, 5000), 0);
  const uint8_t* first = nullptr;
  latest.take([&](const frame_t& f, int64_t) { first = f.data.data(); });
  for (int64_t s = 2; s < 50; ++s) {
    latest.put(frameOf(s, 4000 + static_cast<size_t>(s)), 0);  // no larger than the first
    const uint8_t* p = nullptr;
    latest.take([&](const frame_t& f, int64_t) { p = f.data.data(); });
    EXPECT_EQ(p, first) << "frame " << s << " reallocated the held buffer";
  }
  EXPECT_FALSE(latest.take(none));
  EXPECT_EQ(latest.maxBurst(), 1);
}

}  // namespace
}  // namespace stickies::support
