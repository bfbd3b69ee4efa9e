// Wrong-lock check (tracking/lock_check.h): the decision on scripted NCC
// sequences, and the NCC itself on seeded synthetic captures: a correct
// lock under heavy motion blur and a fast start stays above the threshold,
// a lock on another sheet or on a blank frame does not.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "synthetic.h"
#include "tracking/lock_check.h"
#include "tracking/surface_tracker.h"

using namespace stickies;
using namespace stickies::testing;

TEST(LockCheck, WrongAfterConsecutiveDoubtfulFrames) {
  LockCheck c({.min_ncc = 0.5, .frames = 3});
  EXPECT_EQ(c.update(0.97), LockVerdict::kTrusted);
  EXPECT_EQ(c.update(0.2), LockVerdict::kDoubtful);
  EXPECT_EQ(c.update(0.3), LockVerdict::kDoubtful);
  EXPECT_EQ(c.update(0.9), LockVerdict::kTrusted);  // one good frame ends the run
  EXPECT_EQ(c.consecutiveDoubtful(), 0);
  EXPECT_EQ(c.update(0.1), LockVerdict::kDoubtful);
  EXPECT_EQ(c.update(NAN), LockVerdict::kDoubtful);  // untracked: neutral
  EXPECT_EQ(c.update(0.4), LockVerdict::kDoubtful);
  EXPECT_EQ(c.update(0.49), LockVerdict::kWrong);
  EXPECT_EQ(c.update(0.99), LockVerdict::kWrong);  // sticky
  c.reset();
  EXPECT_EQ(c.verdict(), LockVerdict::kTrusted);
  EXPECT_EQ(c.update(0.99), LockVerdict::kTrusted);
}

TEST(LockCheck, ZeroThresholdIsOff) {
  LockCheck c({.min_ncc = 0.0, .frames = 1});
  for (int i = 0; i < 10; ++i) EXPECT_EQ(c.update(-1.0), LockVerdict::kTrusted);
}

namespace {

struct Lock {
  bool ok = false;
  double ncc = NAN, err_px = NAN;
};

// Tracks the templates of case `c` on `image` from `start` (15 iterations,
// the fiducial mask at the start estimate).
Lock track(const TrackingCase& c, const TrackingTemplates& t, const cv::Mat& image, const Quad& start) {
  SurfaceTrackerConfig cfg;
  cfg.iterations = 15;
  SurfaceTracker tracker(cfg);
  EXPECT_TRUE(tracker.setTemplates(t));
  FrameRoi roi(image.cols, image.rows);
  EXPECT_TRUE(roi.buildFull(image));
  const esm::Result r = tracker.track(roi, c.polarity, start, c.fiducial_truth);
  return {r.ok(), tracker.lastNcc(), cornerRms(r.corners, c.surface_truth)};
}

cv::Mat smear(const cv::Mat& img, int length_px) {
  cv::Mat k = cv::Mat::zeros(1, length_px, CV_32F) + 1.0f / length_px, out;
  cv::filter2D(img, out, -1, k);
  return out;
}

}  // namespace

// False positives: 30 seeded cases, starts 2 px (sigma) off, the live frame
// sharp or smeared over 8 px (an exposure-long motion blur larger than the
// 4 Hz circle's ~6 px per frame). Measured lowest NCC 0.996 sharp, 0.984
// smeared; the bound is the threshold, min_ncc 0.8.
TEST(LockCheck, CorrectLocksUnderBlurAndFastStartsAreTrusted) {
  const LockCheckConfig cfg;
  double lowest_sharp = 1.0, lowest_blur = 1.0;
  for (int seed = 1; seed <= 30; ++seed) {
    const TrackingCase c = makeCase(seed, {.sigma_f = 2.0});
    const auto t = makeTemplates(c.white, c.black, c.surface_truth, 112);
    ASSERT_TRUE(t);
    cv::RNG rng(seed + 900);
    const Quad start = perturb(c.surface_truth, 2.0, rng);
    const Lock sharp = track(c, *t, c.lit, start);
    const Lock blurred = track(c, *t, smear(c.lit, 8), start);
    ASSERT_TRUE(sharp.ok && blurred.ok) << "seed " << seed;
    if (sharp.err_px < 1.0) lowest_sharp = std::min(lowest_sharp, sharp.ncc);
    if (blurred.err_px < 3.0) lowest_blur = std::min(lowest_blur, blurred.ncc);
    EXPECT_GE(sharp.ncc, cfg.min_ncc) << "seed " << seed;
    EXPECT_GE(blurred.ncc, cfg.min_ncc) << "seed " << seed;
  }
  std::printf("lowest lock NCC of a correct lock: sharp %.3f, smeared 8 px %.3f\n", lowest_sharp, lowest_blur);
  EXPECT_GT(lowest_sharp, 0.9);
}

// Wrong locks: the templates of one sheet on the captures of another (a
// tracker resumed onto the wrong thing), and on a frame without a sheet.
// Measured on the 12 seeds: -0.18 to 0.62 where ESM converged (once it did not).
TEST(LockCheck, LocksOnAnotherSheetOrNothingAreDoubtful) {
  const LockCheckConfig cfg;
  int doubtful = 0, cases = 0;
  for (int seed = 1; seed <= 12; ++seed) {
    const TrackingCase c = makeCase(seed, {.sigma_f = 2.0});
    const TrackingCase other = makeCase(seed + 100, {.sigma_f = 2.0});
    const auto t = makeTemplates(c.white, c.black, c.surface_truth, 112);
    ASSERT_TRUE(t);
    const Lock l = track(c, *t, other.lit, c.surface_truth);
    ++cases;
    // Not converging is a failure the loop already counts; converging must not look right.
    doubtful += !l.ok || std::isnan(l.ncc) || l.ncc < cfg.min_ncc;
    EXPECT_TRUE(!l.ok || l.ncc < cfg.min_ncc) << "seed " << seed << ": ncc " << l.ncc;
  }
  EXPECT_EQ(doubtful, cases);
  const TrackingCase c = makeCase(1, {.sigma_f = 2.0});
  const auto t = makeTemplates(c.white, c.black, c.surface_truth, 112);
  ASSERT_TRUE(t);
  const cv::Mat blank(c.lit.size(), CV_8UC1, cv::Scalar(90));
  const Lock l = track(c, *t, blank, c.surface_truth);
  EXPECT_TRUE(!l.ok || !(l.ncc >= cfg.min_ncc)) << "ncc " << l.ncc;
}
