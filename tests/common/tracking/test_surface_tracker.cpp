// The paper's point: with the fiducial lit on the texture, plain ESM is
// pulled off by the pattern's edges, while pixel selection + gain tracks.
// Same seeded cases for both methods.
#include <gtest/gtest.h>

#include "synthetic.h"
#include "tracking/surface_tracker.h"

using namespace stickies;
using namespace stickies::testing;

namespace {
struct Tally {
  int converged = 0, trials = 0;
};

// sigma_f = sigma_s = 2 px; the mask is placed at the start estimate (the
// loop's fiducial was on the surface in the previous frame). Converged:
// final RMS < 1 px after 15 iterations (the paper's criterion).
Tally run(bool proposed, int cases) {
  Tally t;
  FrameRoi roi(640, 480);
  for (int seed = 1; seed <= cases; ++seed) {
    const TrackingCase c = makeCase(seed, {.sigma_f = 2.0});
    const auto templates = makeTemplates(c.white, c.black, c.surface_truth, 112);
    SurfaceTrackerConfig cfg;
    cfg.pixel_selection = proposed;
    cfg.gain = proposed;
    cfg.iterations = 15;
    SurfaceTracker tracker(cfg);
    if (!templates || !tracker.setTemplates(*templates)) continue;
    cv::RNG rng(seed + 500);
    const Quad start = perturb(c.surface_truth, 2.0, rng);
    roi.buildFull(c.lit);
    const esm::Result r = tracker.track(roi, c.polarity, start, start);
    ++t.trials;
    if (r.ok() && cornerRms(r.corners, c.surface_truth) < 1.0) ++t.converged;
  }
  return t;
}
}  // namespace

TEST(SurfaceTracker, ProposedConvergesWhereBaselineDoesNot) {
  const int cases = 30;
  const Tally proposed = run(true, cases);
  const Tally baseline = run(false, cases);
  ASSERT_EQ(proposed.trials, cases);
  ASSERT_EQ(baseline.trials, cases);
  // Measured: proposed 30/30, baseline well below half (see the test output).
  std::printf("converged: proposed %d/%d, baseline %d/%d\n", proposed.converged, cases, baseline.converged, cases);
  EXPECT_GE(proposed.converged, 27);
  EXPECT_LE(baseline.converged, proposed.converged - 10);
}

TEST(SurfaceTracker, SelectsOnlyErodedLitCells) {
  const TrackingCase c = makeCase(3, {.sigma_f = 0.0});
  const auto templates = makeTemplates(c.white, c.black, c.surface_truth, 112);
  ASSERT_TRUE(templates);
  SurfaceTracker tracker;
  ASSERT_TRUE(tracker.setTemplates(*templates));
  FrameRoi roi(640, 480);
  ASSERT_TRUE(roi.buildFull(c.lit));
  const FiducialLayout layout;
  for (Polarity p : {Polarity::kF, Polarity::kNotF}) {
    tracker.track(roi, p, c.surface_truth, c.surface_truth);
    const auto& sel = tracker.selected();
    // Half the area is lit; erosion by 4 of 112 px takes about half of that.
    EXPECT_GT(sel.count, 112 * 112 * 0.20);
    EXPECT_LT(sel.count, 112 * 112 * 0.50);
    for (int i = 0; i < sel.count; ++i) {
      const double s = 0.5 * (sel.u[i] + 1), t = 0.5 * (sel.v[i] + 1);
      ASSERT_TRUE(layout.litEroded(s, t, p, 3.9 / 112, 3.9 / 112));
    }
  }
}
