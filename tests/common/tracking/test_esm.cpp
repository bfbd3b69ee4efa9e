// The ESM engine: convergence without interference, the SIMD kernel against
// its scalar reference, and what the result reports.
#include <gtest/gtest.h>

#include "synthetic.h"
#include "tracking/surface_tracker.h"

using namespace stickies;
using namespace stickies::testing;

namespace {
SurfaceTrackerConfig plainConfig(int iterations) {
  SurfaceTrackerConfig cfg;
  cfg.pixel_selection = false;
  cfg.gain = false;
  cfg.iterations = iterations;
  cfg.stop_step_px = 0.0;  // run every iteration
  return cfg;
}
}  // namespace

// Plain ESM, all-on image (no interference), start 4 px (sigma) off: every
// one of 20 seeded cases ends within 0.05 px RMS of the truth in 15 iterations.
TEST(Esm, PlainConvergesFrom4pxToBelow005px) {
  FrameRoi roi(640, 480);
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const TrackingCase c = makeCase(seed, {.sigma_f = 0.0, .noise_sigma = 0.5});
    const auto templates = makeTemplates(c.white, c.black, c.surface_truth, 112);
    ASSERT_TRUE(templates);
    SurfaceTracker tracker(plainConfig(15));
    ASSERT_TRUE(tracker.setTemplates(*templates));
    cv::RNG rng(seed);
    const Quad start = perturb(c.surface_truth, 4.0, rng);
    // A second all-on capture with its own noise, so the image is not the template.
    SceneSpec s;
    s.surface = s.fiducial = c.surface_truth;
    s.light = Light::kAllOn;
    s.noise_sigma = 0.5;
    s.noise_seed = 1000 + seed;
    const cv::Mat img = renderScene(c.texture, s);
    ASSERT_TRUE(roi.buildFull(img));
    const esm::Result r = tracker.track(roi, Polarity::kF, start, start);
    ASSERT_TRUE(r.ok()) << esm::toString(r.status);
    EXPECT_LT(cornerRms(r.corners, c.surface_truth), 0.05) << "seed " << seed;
    EXPECT_EQ(r.iterations, 15);
    EXPECT_LT(cornerRms(r.corners_by_iteration[0], start), 1e-9);
    EXPECT_GT(cornerRms(start, c.surface_truth), cornerRms(r.corners_by_iteration[3], c.surface_truth));
  }
}

TEST(Esm, StopsEarlyWhenConverged) {
  const TrackingCase c = makeCase(5, {.sigma_f = 0.0, .noise_sigma = 0.0});
  const auto templates = makeTemplates(c.white, c.black, c.surface_truth, 112);
  ASSERT_TRUE(templates);
  SurfaceTrackerConfig cfg = plainConfig(30);
  cfg.stop_step_px = 1e-3;
  SurfaceTracker tracker(cfg);
  ASSERT_TRUE(tracker.setTemplates(*templates));
  FrameRoi roi(640, 480);
  ASSERT_TRUE(roi.buildFull(c.white));
  cv::RNG rng(1);
  const esm::Result r = tracker.track(roi, Polarity::kF, perturb(c.surface_truth, 2.0, rng), c.surface_truth);
  EXPECT_EQ(r.status, esm::Status::kConverged);
  EXPECT_LT(r.iterations, 30);
  EXPECT_LT(r.step_px[r.iterations - 1], 1e-3);
  EXPECT_LT(r.residual_rms, 2.0);  // noiseless image against its own template
}

// The Highway kernel accumulates in float lanes; against the double scalar
// reference the normal equations agree to 1e-4 relative (Frobenius).
TEST(Esm, SimdNormalEquationsMatchScalar) {
  cv::RNG rng(99);
  for (int n : {1, 7, 16, 100, 1003, 5000}) {
    esm::TemplatePoints tp;
    esm::Scratch s;
    s.reserve(n);
    for (int i = 0; i < n; ++i) {
      tp.push(rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f), rng.uniform(0.f, 200.f), rng.uniform(-300.f, 300.f),
              rng.uniform(-300.f, 300.f));
      s.val[i] = rng.uniform(0.f, 200.f);
      s.gu[i] = rng.uniform(-300.f, 300.f);
      s.gv[i] = rng.uniform(-300.f, 300.f);
      s.valid[i] = rng.uniform(0.f, 1.f) < 0.8f ? 1.f : 0.f;
    }
    esm::NormalEquations a, b;
    const float share = (n % 2) ? 0.5f : 1.0f;  // ESM and forward-compositional Jacobians
    esm::accumulateNormalEquations(tp, s, 1.3f, share, a);
    esm::accumulateNormalEquationsScalar(tp, s, 1.3f, share, b);
    EXPECT_EQ(a.n, b.n);
    double num = 0, den = 0;
    for (int i = 0; i < 8; ++i) {
      for (int j = 0; j < 8; ++j) {
        num += (a.JtJ[i][j] - b.JtJ[i][j]) * (a.JtJ[i][j] - b.JtJ[i][j]);
        den += b.JtJ[i][j] * b.JtJ[i][j];
      }
      EXPECT_NEAR(a.Jtr[i], b.Jtr[i], 1e-4 * (std::abs(b.Jtr[i]) + std::sqrt(b.rtr * b.JtJ[i][i]) + 1.0));
    }
    EXPECT_LT(std::sqrt(num / den), 1e-4) << "n = " << n;
    EXPECT_NEAR(a.rtr, b.rtr, 1e-4 * b.rtr + 1e-3);
  }
}

#include "naive_esm.h"

// The benchmark's scalar reference is a real ESM: it converges like ours.
TEST(Esm, NaiveReferenceConverges) {
  const TrackingCase c = makeCase(6, {.sigma_f = 0.0, .noise_sigma = 0.5});
  const auto templates = makeTemplates(c.white, c.black, c.surface_truth, 112);
  ASSERT_TRUE(templates);
  cv::RNG rng(6);
  const Quad start = perturb(c.surface_truth, 3.0, rng);
  cv::Mat w(112, 112, CV_32FC1), valid(112, 112, CV_8UC1);
  const Quad out = naiveEsm(templates->iplus, c.white, start, 15, w, valid);
  EXPECT_LT(cornerRms(out, c.surface_truth), 0.05);
}
