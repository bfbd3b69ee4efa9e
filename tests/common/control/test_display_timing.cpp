// The learnt display timing (control/display_timing.h) against a simulated
// projector: the command answering exposure s is drawn from s + L on, each
// command has its own corners, times are injected (2500 us per frame).
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "control/display_timing.h"

using namespace stickies;
using namespace stickies::control;

namespace {

constexpr int64_t kPeriodUs = 2500;

Quad cornersOf(int64_t seq) {
  const double x = 100.0 + 0.25 * static_cast<double>(seq);
  return {Vec2(x, 100), Vec2(x + 50, 100), Vec2(x + 50, 150), Vec2(x, 150)};
}

/// The projector: the latest command j with j + latency <= e is drawn at exposure e.
struct Plant {
  std::vector<double> effect;  ///< by seq, when it takes effect (frames)
  Quad drawnAt(int64_t e) const {
    int64_t best = -1;
    for (size_t j = 0; j < effect.size(); ++j)
      if (effect[j] <= static_cast<double>(e) + 1e-9) best = static_cast<int64_t>(j);
    return best >= 0 ? cornersOf(best) : cornersOf(-1000);
  }
};

/// Runs exposures [from, to): each heard (unless `dropped`), then answered
/// with a command that takes effect `latency` frames later.
void run(DisplayTiming& t, Plant& p, int64_t from, int64_t to, double latency, int drop_every = 0) {
  for (int64_t e = from; e < to; ++e) {
    p.effect.push_back(static_cast<double>(e) + latency);
    if (drop_every > 0 && e % drop_every == 0) continue;  // the frame never reached the controller
    t.exposed(e, e * kPeriodUs, p.drawnAt(e));
    t.commanded(e, cornersOf(e));
  }
}

TEST(DisplayTiming, LearnsTheDelayFromTheFirstExposureEachCommandIsDrawnAt) {
  DisplayTiming t(1.0, 200.0);
  EXPECT_DOUBLE_EQ(t.delayFrames(), 1.0) << "the initial delay until one is measured";
  Plant p;
  run(t, p, 0, 60, 1.5);
  EXPECT_EQ(t.samples(), DisplayTiming::kSamples);
  EXPECT_DOUBLE_EQ(t.delayFrames(), 1.5);
  EXPECT_DOUBLE_EQ(t.periodUs(), 2500.0);
  // Made 300 us after its exposure: on time, shown from 1.5, the middle of its frame at 2.0.
  EXPECT_DOUBLE_EQ(t.horizonFrames(59 * kPeriodUs, 59 * kPeriodUs + 300), 2.0);
}

TEST(DisplayTiming, AFractionalDelayIsTheMeanOfTheQuantisedSamples) {
  DisplayTiming t(1.0, 0.0);
  Plant p;
  // Effect at 1.25 and 1.75 alternately: first drawn 2 frames later each time, the mean says 1.5.
  for (int64_t e = 0; e < 64; ++e) {
    p.effect.push_back(static_cast<double>(e) + (e % 2 ? 1.75 : 1.25));
    t.exposed(e, e * kPeriodUs, p.drawnAt(e));
    t.commanded(e, cornersOf(e));
  }
  EXPECT_DOUBLE_EQ(t.delayFrames(), 1.5);
  // 0.9 and 2.9 frames alternately: each 2.9 is overtaken by the next 0.9
  // and never drawn, so only the drawn ones are measured.
  DisplayTiming u(1.0, 0.0);
  Plant q;
  for (int64_t e = 0; e < 64; ++e) {
    q.effect.push_back(static_cast<double>(e) + (e % 2 ? 2.9 : 0.9));
    u.exposed(e, e * kPeriodUs, q.drawnAt(e));
    u.commanded(e, cornersOf(e));
  }
  EXPECT_EQ(u.samples(), DisplayTiming::kSamples);
  EXPECT_DOUBLE_EQ(u.delayFrames(), 0.5);
}

TEST(DisplayTiming, FollowsALatencyStepWithinItsSampleWindow) {
  DisplayTiming t(1.5, 200.0);
  Plant p;
  run(t, p, 0, 100, 1.5);
  EXPECT_DOUBLE_EQ(t.delayFrames(), 1.5);
  run(t, p, 100, 100 + DisplayTiming::kSamples + 4, 2.5);
  EXPECT_DOUBLE_EQ(t.delayFrames(), 2.5);
  EXPECT_DOUBLE_EQ(t.horizonFrames(0, 300), 3.0);
}

TEST(DisplayTiming, ALateCommandIsPredictedToTheSlotItWillHit) {
  DisplayTiming t(1.5, 200.0);
  Plant p;
  run(t, p, 0, 40, 1.5);
  // Made 5000 us (2 frames) after its exposure, + 200 us on the way: it cannot be shown before 2.08.
  EXPECT_DOUBLE_EQ(t.horizonFrames(39 * kPeriodUs, 39 * kPeriodUs + 5000), 2.08 + 0.5);
  // Before the period is known the age term is left out.
  DisplayTiming fresh(1.5, 200.0);
  EXPECT_DOUBLE_EQ(fresh.horizonFrames(0, 1'000'000), 2.0);
}

TEST(DisplayTiming, DroppedFramesLeaveGapsNotErrors) {
  DisplayTiming t(1.0, 0.0);
  Plant p;
  run(t, p, 0, 200, 1.5, /*drop_every=*/5);
  EXPECT_DOUBLE_EQ(t.delayFrames(), 1.5) << "a sample only across two consecutive exposures";
  EXPECT_DOUBLE_EQ(t.periodUs(), 2500.0) << "the period per seq, not per frame heard";
}

TEST(DisplayTiming, AFrameHeardLateOrTwiceIsIgnored) {
  DisplayTiming t(1.0, 0.0);
  Plant p;
  run(t, p, 0, 40, 1.5);
  const int samples = t.samples();
  const double period = t.periodUs();
  t.exposed(35, 35 * kPeriodUs + 99'999, cornersOf(33));  // late, with a misleading time and drawing
  t.exposed(39, 0, cornersOf(0));                          // the newest again
  EXPECT_EQ(t.samples(), samples);
  EXPECT_DOUBLE_EQ(t.periodUs(), period);
  EXPECT_DOUBLE_EQ(t.delayFrames(), 1.5);
  run(t, p, 40, 60, 1.5);
  EXPECT_DOUBLE_EQ(t.delayFrames(), 1.5);
}

TEST(DisplayTiming, ARestartedCountIsLearntFromNotIgnored) {
  DisplayTiming t(1.0, 0.0);
  Plant p;
  run(t, p, 0, 100, 1.5);
  ASSERT_DOUBLE_EQ(t.delayFrames(), 1.5);
  // The capture restarted: its seqs count from 0 again, through a slower projector.
  t.restartSeq();
  Plant restarted;
  run(t, restarted, 0, DisplayTiming::kSamples + 4, 2.5);
  EXPECT_DOUBLE_EQ(t.delayFrames(), 2.5) << "the new count's exposures were heard";
  EXPECT_DOUBLE_EQ(t.periodUs(), 2500.0);
  // Without restartSeq() the same frames are late ones: nothing learnt.
  DisplayTiming u(1.0, 0.0);
  Plant q, r;
  run(u, q, 0, 100, 1.5);
  run(u, r, 0, DisplayTiming::kSamples + 4, 2.5);
  EXPECT_DOUBLE_EQ(u.delayFrames(), 1.5);
}

TEST(DisplayTiming, APeriodIsTheMedianSoAMissingTimeOrAStallDoesNotSpoilIt) {
  DisplayTiming t(1.5, 0.0);
  t.exposed(0, 0, cornersOf(0));  // no time: ignored for the period (a first step of 1.7e15 us did this)
  for (int64_t e = 1; e < 30; ++e) {
    const int64_t stall = e == 20 ? 40'000 : 0;  // exposure 20 made 16 frames late
    t.exposed(e, 1'700'000'000'000'000 + e * kPeriodUs + stall, cornersOf(e));
  }
  EXPECT_DOUBLE_EQ(t.periodUs(), 2500.0);
  EXPECT_DOUBLE_EQ(t.horizonFrames(0, 1'000'000), 2.0) << "an exposure without a time: no age term";
}

TEST(DisplayTiming, RepeatedCornersGiveNoSample) {
  // A still sheet: every command the same corners, so which one is drawn is unknown.
  DisplayTiming t(1.0, 0.0);
  for (int64_t e = 0; e < 50; ++e) {
    t.exposed(e, e * kPeriodUs, cornersOf(0));
    t.commanded(e, cornersOf(0));
  }
  EXPECT_EQ(t.samples(), 0);
  EXPECT_DOUBLE_EQ(t.delayFrames(), 1.0);
}

TEST(DisplayTiming, RejectsBadSettings) {
  EXPECT_THROW(DisplayTiming(-0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(DisplayTiming(1.5, -1.0), std::invalid_argument);
}

}  // namespace
