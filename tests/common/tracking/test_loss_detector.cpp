#include <gtest/gtest.h>

#include <limits>

#include "tracking/loss_detector.h"

using namespace stickies;

namespace {
esm::Result good(const Quad& q, double residual = 5.0) {
  esm::Result r;
  r.status = esm::Status::kMaxIterations;
  r.corners = q;
  r.residual_rms = residual;
  return r;
}
}  // namespace

TEST(LossDetector, ImmediateAndPersistentLoss) {
  LossConfig cfg;
  cfg.frames = 3;
  const Quad q = rectQuad(200, 200, 120, 120);
  {
    LossDetector d(cfg);
    EXPECT_EQ(d.update(good(q), good(q)), TrackingState::kTracking);
    Quad nan = q;
    nan[0].x() = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(d.update(good(nan), good(q)), TrackingState::kLost);
    EXPECT_EQ(d.reason(), LossReason::kNotFinite);
    EXPECT_EQ(d.update(good(q), good(q)), TrackingState::kLost);  // sticky until reset
    d.reset();
    EXPECT_EQ(d.update(good(q), good(q)), TrackingState::kTracking);
  }
  {
    LossDetector d(cfg);
    EXPECT_EQ(d.update(good(rectQuad(600, 200, 120, 120)), good(q)), TrackingState::kLost);
    EXPECT_EQ(d.reason(), LossReason::kOutsideImage);
  }
  {
    LossDetector d(cfg);
    EXPECT_EQ(d.update(good(q, 100.0), good(q)), TrackingState::kSuspect);
    EXPECT_EQ(d.update(good(q, 100.0), good(q)), TrackingState::kSuspect);
    EXPECT_EQ(d.update(good(q), good(q)), TrackingState::kTracking);  // a good frame clears it
    const Quad far = rectQuad(240, 200, 120, 120);
    d.update(good(q), good(far));
    d.update(good(q), good(far));
    EXPECT_EQ(d.update(good(q), good(far)), TrackingState::kLost);
    EXPECT_EQ(d.reason(), LossReason::kDisagreement);
  }
  {
    LossDetector d(cfg);
    esm::Result div = good(q);
    div.status = esm::Status::kDiverged;
    d.update(div, good(q));
    d.update(div, good(q));
    EXPECT_EQ(d.update(div, good(q)), TrackingState::kLost);
    EXPECT_EQ(d.reason(), LossReason::kDiverged);
  }
}
