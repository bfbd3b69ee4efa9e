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

TEST(LossDetector, AFiducialDrawnOffTheSheetIsNoLoss) {
  // A stalled controller leaves the fiducial where it was drawn while the
  // sheet moves on: both trackers hold, the fiducial is where it was drawn.
  LossConfig cfg;
  cfg.frames = 3;
  const Quad fid = rectQuad(200, 200, 120, 120);
  LossDetector d(cfg);
  for (int i = 1; i <= 10; ++i) {
    const Quad sheet = rectQuad(200 + 4.0 * i, 200, 120, 120);  // 40 px away at the end
    EXPECT_EQ(d.update(good(sheet), good(fid), /*fiducial_as_drawn=*/true), TrackingState::kTracking) << i;
  }
  EXPECT_EQ(d.drawnOffSheet(), 7);  // frames 4..10 disagree by more than 12 px
  // The same disagreement with the fiducial not where it was drawn is a loss.
  const Quad far = rectQuad(240, 200, 120, 120);
  d.update(good(far), good(fid));
  d.update(good(far), good(fid));
  EXPECT_EQ(d.update(good(far), good(fid)), TrackingState::kLost);
  EXPECT_EQ(d.reason(), LossReason::kDisagreement);
}

TEST(LossDetector, TheDrawnFiducialExcusesOnlyADisagreement) {
  LossConfig cfg;
  cfg.frames = 2;
  const Quad q = rectQuad(200, 200, 120, 120);
  LossDetector d(cfg);
  d.update(good(q, 100.0), good(q), true);
  EXPECT_EQ(d.update(good(q, 100.0), good(q), true), TrackingState::kLost);
  EXPECT_EQ(d.reason(), LossReason::kResidual);
}
