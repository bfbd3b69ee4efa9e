// SurfacePairing (services/support/surface_pairing.h): the fiducial tracker
// looks at a surface answer when its frame is here or cannot come any more;
// every answer is handed out once, in order.
#include <gtest/gtest.h>

#include <vector>

#include "support/surface_pairing.h"

namespace stickies::support {
namespace {

surface_t answer(int64_t seq) {
  surface_t s{};
  s.seq = seq;
  return s;
}

/// The pairing and the seqs it handed out since the last take().
struct Harness {
  std::vector<int64_t> looked;
  SurfacePairing p;
  explicit Harness(size_t capacity = SurfacePairing::kDefaultCapacity,
                   int64_t max_wait_us = SurfacePairing::kDefaultMaxWaitUs)
      : p([this](const surface_t& s) { looked.push_back(s.seq); }, capacity, max_wait_us) {}
  std::vector<int64_t> take() {
    std::vector<int64_t> out;
    out.swap(looked);
    return out;
  }
};

TEST(SurfacePairing, AnAnswerWhoseFrameIsHereIsLookedAtNow) {
  Harness h;
  SurfacePairing& p = h.p;
  p.onSurface(answer(5), 5, 0);
  EXPECT_EQ(h.take(), (std::vector<int64_t>{5}));
  p.onSurface(answer(3), 5, 0);  // older than the newest frame: here, or gone for good
  EXPECT_EQ(h.take(), (std::vector<int64_t>{3}));
  EXPECT_EQ(p.waited(), 0u);
}

TEST(SurfacePairing, ABurstOfAnswersBeforeTheirFramesWaitsForThem) {
  // The old rule held one answer: the second of a burst dropped the first.
  Harness h;
  SurfacePairing& p = h.p;
  for (int64_t s = 10; s <= 13; ++s) p.onSurface(answer(s), 9, 0);
  EXPECT_TRUE(h.take().empty());
  EXPECT_EQ(p.waiting(), 4u);
  p.onFrame(10);
  EXPECT_EQ(h.take(), (std::vector<int64_t>{10}));
  p.onFrame(11);
  p.onFrame(12);
  EXPECT_EQ(h.take(), (std::vector<int64_t>{11, 12}));
  p.onFrame(13);
  EXPECT_EQ(h.take(), (std::vector<int64_t>{13}));
  EXPECT_EQ(p.waiting(), 0u);
  EXPECT_EQ(p.waited(), 4u);
  EXPECT_EQ(p.gaveUp(), 0u);
}

TEST(SurfacePairing, ALostFrameIsGivenUpWhenANewerOneComes) {
  Harness h;
  SurfacePairing& p = h.p;
  p.onSurface(answer(20), 19, 0);
  p.onSurface(answer(21), 19, 0);
  p.onFrame(21);  // frame 20 never came: frames of one channel arrive in order
  EXPECT_EQ(h.take(), (std::vector<int64_t>{20, 21}));
}

TEST(SurfacePairing, AnswersKeepTheirOrderBehindAWaitingOne) {
  Harness h;
  SurfacePairing& p = h.p;
  p.onSurface(answer(31), 30, 0);  // waits
  p.onSurface(answer(30), 30, 0);  // its frame is here, but it stays behind 31
  EXPECT_TRUE(h.take().empty());
  p.onFrame(31);
  EXPECT_EQ(h.take(), (std::vector<int64_t>{31, 30}));
}

TEST(SurfacePairing, CapacityAndTimeBoundTheWait) {
  Harness h(2, 1000);
  SurfacePairing& p = h.p;
  p.onSurface(answer(1), -1, 0);
  p.onSurface(answer(2), -1, 0);
  p.onSurface(answer(3), -1, 500);  // a third: the oldest is looked at now
  EXPECT_EQ(h.take(), (std::vector<int64_t>{1}));
  p.tick(1000);  // 2 waited 1000 us: not longer than the limit
  EXPECT_TRUE(h.take().empty());
  p.tick(1001);
  EXPECT_EQ(h.take(), (std::vector<int64_t>{2}));
  p.tick(1501);
  EXPECT_EQ(h.take(), (std::vector<int64_t>{3}));
  EXPECT_EQ(p.gaveUp(), 3u);
  EXPECT_EQ(p.waiting(), 0u);
}

}  // namespace
}  // namespace stickies::support
