// Fiducial tracking on the I- normalised image, and the low-ambient fallback.
#include <gtest/gtest.h>

#include "synthetic.h"
#include "tracking/fiducial_tracker.h"

using namespace stickies;
using namespace stickies::testing;

namespace {
// The surface is known exactly; the fiducial is sigma_f = 2 px off it and
// tracking starts from the surface corners. Counts finals below 0.5 px RMS.
int convergedCount(const CaseOptions& opt, int cases, bool expect_low_ambient,
                   LowAmbientMode mode = LowAmbientMode::kDivideByIPlus) {
  int ok = 0;
  FrameRoi roi(640, 480);
  for (int seed = 1; seed <= cases; ++seed) {
    const TrackingCase c = makeCase(seed, opt);
    const auto templates = makeTemplates(c.white, c.black, c.surface_truth, 112);
    if (!templates) continue;
    FiducialTrackerConfig cfg;
    cfg.iterations = 15;
    cfg.low_ambient_mode = mode;
    FiducialTracker tracker(cfg);
    if (!tracker.setTemplates(*templates)) continue;
    EXPECT_EQ(tracker.lowAmbient(), expect_low_ambient);
    roi.buildFull(c.lit);
    const esm::Result r = tracker.track(roi, c.polarity, c.surface_truth, c.surface_truth);
    if (r.ok() && cornerRms(r.corners, c.fiducial_truth) < 0.5) ++ok;
  }
  return ok;
}
}  // namespace

TEST(FiducialTracker, ConvergesOnNormalisedImage) {
  const int ok = convergedCount({.sigma_f = 2.0}, 20, false);
  EXPECT_GE(ok, 19) << ok << "/20";
}

TEST(FiducialTracker, LowAmbientFallbackDividesByIPlus) {
  // Unlit white paper at 8 (< 16): division by I- is unreliable.
  const int ok = convergedCount({.sigma_f = 2.0, .ambient = 8.0, .projector = 140.0}, 20, true);
  EXPECT_GE(ok, 19) << ok << "/20";
}

TEST(FiducialTracker, PaperLowAmbientFallbackIsWeaker) {
  // The paper's gain-adapted raw image: the texture does not cancel. Measured
  // 3/20 on these cases; asserted: clearly worse than the I+ division.
  const CaseOptions dark{.sigma_f = 2.0, .ambient = 8.0, .projector = 140.0};
  const int paper = convergedCount(dark, 20, true, LowAmbientMode::kGainAdapted);
  const int ours = convergedCount(dark, 20, true, LowAmbientMode::kDivideByIPlus);
  std::printf("low ambient, converged < 0.5 px: paper %d/20, divide by I+ %d/20\n", paper, ours);
  EXPECT_GE(ours, paper + 5);
}
