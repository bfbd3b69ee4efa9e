// ClockOffsetEstimator: the offset of a peer's clock from round trips, with
// injected offsets and delays (no clock, no network).
#include <gtest/gtest.h>

#include <cstdlib>

#include "supervision/clock_offset.h"

namespace stickies {
namespace {

/// One exchange at true time `t` (this host's clock), the peer `offset` us
/// ahead, `out` us on the way there, `turn` us in the peer, `back` on the way back.
ClockExchange exchange(int64_t t, int64_t offset, int64_t out, int64_t turn, int64_t back) {
  ClockExchange e;
  e.t1 = t;
  e.t2 = t + out + offset;
  e.t3 = e.t2 + turn;
  e.t4 = t + out + turn + back;
  return e;
}

TEST(ClockOffset, SymmetricDelaysGiveTheOffsetExactly) {
  for (const int64_t offset : {int64_t{0}, int64_t{250000}, int64_t{-3600000000}}) {
    ClockOffsetEstimator est;
    EXPECT_FALSE(est.estimate().valid);
    ASSERT_TRUE(est.add(exchange(1000000, offset, 300, 50, 300)));
    const ClockOffsetEstimate r = est.estimate();
    ASSERT_TRUE(r.valid);
    EXPECT_EQ(r.offset_us, offset);
    EXPECT_EQ(r.delay_us, 600);
    EXPECT_EQ(r.error_bound_us, 300);
    EXPECT_EQ(r.samples, 1);
  }
}

TEST(ClockOffset, AsymmetricDelaysStayWithinHalfTheRoundTrip) {
  const int64_t offset = 123456;
  ClockOffsetEstimator est;
  ASSERT_TRUE(est.add(exchange(0, offset, 900, 20, 100)));  // slow out, fast back
  const ClockOffsetEstimate r = est.estimate();
  EXPECT_EQ(r.offset_us, offset + (900 - 100) / 2);  // what no round trip can tell apart
  EXPECT_LE(std::llabs(r.offset_us - offset), r.error_bound_us);
}

TEST(ClockOffset, TheLeastDelayedExchangeOfTheWindowWins) {
  const int64_t offset = -5000;
  ClockOffsetEstimator est(8);
  // Queueing delays, one way or the other, on every exchange but one.
  const int64_t queue_out[] = {4000, 0, 2500, 7000, 0, 1200, 3000};
  const int64_t queue_back[] = {0, 3000, 800, 0, 6000, 0, 2000};
  for (int i = 0; i < 7; ++i) ASSERT_TRUE(est.add(exchange(i * 200000, offset, 200 + queue_out[i], 30, 200 + queue_back[i])));
  ASSERT_TRUE(est.add(exchange(8 * 200000, offset, 210, 30, 190)));  // the quiet one
  const ClockOffsetEstimate r = est.estimate();
  EXPECT_EQ(r.delay_us, 400);
  EXPECT_EQ(r.offset_us, offset + 10);
  EXPECT_LE(std::llabs(r.offset_us - offset), r.error_bound_us);
  EXPECT_EQ(r.samples, 8);
  // Out of the window after 8 more, noisier exchanges: the estimate follows them.
  for (int i = 0; i < 8; ++i) ASSERT_TRUE(est.add(exchange((10 + i) * 200000, offset, 1200, 30, 200)));
  EXPECT_EQ(est.estimate().delay_us, 1400);
  EXPECT_EQ(est.estimate().offset_us, offset + 500);
}

TEST(ClockOffset, ImpossibleExchangesAreIgnored) {
  ClockOffsetEstimator est;
  ClockExchange back_in_time = exchange(1000, 0, 100, 10, 100);
  back_in_time.t4 = 500;  // received before it was sent
  EXPECT_FALSE(est.add(back_in_time));
  ClockExchange answered_first = exchange(1000, 0, 100, 10, 100);
  answered_first.t3 = answered_first.t2 - 1;
  EXPECT_FALSE(est.add(answered_first));
  ClockExchange too_short = exchange(1000, 0, 100, 10, 100);
  too_short.t3 = too_short.t2 + 1000;  // the peer took longer than the whole round trip
  EXPECT_FALSE(est.add(too_short));
  EXPECT_FALSE(est.estimate().valid);
}

}  // namespace
}  // namespace stickies
