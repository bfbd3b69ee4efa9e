// Initialisation while the sheet moves (tracking/init_motion.h): the four
// captures are rendered one frame apart with the sheet translating under a
// fixed marker (seeded textures and velocities, exact ground truth). Without
// the motion measurement the templates describe the sheet points under the
// marker at WHITE, two frames early, and a tracker locks ~2 frames of motion
// off the placement with a low residual: the wrong lock. With it the lock is
// on the placement; what cannot be measured fails the attempt.
#include <gtest/gtest.h>

#include <cmath>

#include "synthetic.h"
#include "tracking/frame_roi.h"
#include "tracking/init_motion.h"
#include "tracking/initialiser.h"
#include "tracking/surface_tracker.h"

using namespace stickies;
using namespace stickies::testing;

namespace {

Quad shifted(const Quad& q, const Vec2& d) {
  Quad out = q;
  for (Vec2& c : out) c += d;
  return out;
}

struct MovingInit {
  InitFrames frames;
  Quad marker{};
  Quad sheet_at_aruco{};  ///< the texture's quad at t2
  cv::Mat texture;
};

// positions[k]: the sheet's offset at capture k (WHITE, BLACK, ARUCO, ARUCO_INV).
MovingInit renderMoving(uint64_t seed, const std::array<Vec2, 4>& positions, uint64_t texture_seed = 0) {
  MovingInit m;
  m.texture = proceduralTexture(256, texture_seed ? texture_seed : seed);
  const Quad sheet = rectQuad(220, 140, 200, 200);  // the texture's central half; the sheet is twice that
  m.marker = rectQuad(255, 175, 130, 130);
  SceneSpec s;
  s.fiducial = m.marker;
  s.ambient = 50.0;
  s.noise_sigma = 1.0;
  cv::Mat* out[4] = {&m.frames.white, &m.frames.black, &m.frames.aruco, &m.frames.aruco_inv};
  for (int k = 0; k < 4; ++k) {
    s.surface = shifted(sheet, positions[static_cast<size_t>(k)]);
    s.light = k == 1 ? Light::kOff : Light::kAllOn;
    s.aruco = k >= 2;
    s.aruco_inverted = k == 3;
    s.noise_seed = seed * 10 + static_cast<uint64_t>(k);
    *out[k] = renderScene(m.texture, s);
  }
  m.sheet_at_aruco = shifted(sheet, positions[2]);
  return m;
}

std::array<Vec2, 4> steady(const Vec2& v) { return {Vec2(0, 0), v, 2.0 * v, 3.0 * v}; }

// Where a tracker with `templates` locks on a WHITE capture of the sheet as it
// was at the ARUCO capture, starting at the marker (camera px). The
// placement is the init's corners on that capture: the distance from them
// is the lock's bias.
Quad lockOnPlacement(const TrackingTemplates& templates, const MovingInit& m) {
  SceneSpec s;
  s.surface = m.sheet_at_aruco;
  s.fiducial = m.marker;
  s.ambient = 50.0;
  s.noise_sigma = 0.0;
  const cv::Mat white = renderScene(m.texture, s);
  SurfaceTrackerConfig tc;
  tc.pixel_selection = false;
  tc.iterations = 30;
  SurfaceTracker t(tc);
  EXPECT_TRUE(t.setTemplates(templates));
  FrameRoi roi(white.cols, white.rows);
  EXPECT_TRUE(roi.buildFull(white));
  const esm::Result r = t.track(roi, Polarity::kF, m.marker, m.marker);
  EXPECT_TRUE(r.ok());
  return r.corners;
}

Vec2 velocity(cv::RNG& rng, double speed) {
  const double a = rng.uniform(0.0, 2 * M_PI);
  return speed * Vec2(std::cos(a), std::sin(a));
}

}  // namespace

// The motion WHITE -> ARUCO is measured to 0.3 px (corner RMS) at 1-6 px per
// frame (the 4 Hz circle moves ~6 px per frame on this rig), in any direction.
TEST(InitMotion, MeasuresSteadyMotion) {
  cv::RNG rng(7);
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const Vec2 v = velocity(rng, 1.0 + 5.0 * (seed - 1) / 7.0);
    const MovingInit m = renderMoving(seed, steady(v));
    const InitMotion r = measureInitMotion(m.frames.white, m.frames.black, m.frames.aruco, m.frames.aruco_inv,
                                           m.marker);
    ASSERT_TRUE(r.ok()) << "seed " << seed << ": " << toString(r.failure) << " (correlation " << r.correlation
                        << ", inconsistency " << r.inconsistency_px << ")";
    EXPECT_FALSE(r.still);
    // The sheet points under the marker at t2 were 2 frames of motion back at t0, 1 at t1.
    EXPECT_LT(cornerRms(r.white_corners, shifted(m.marker, -2.0 * v)), 0.3) << "seed " << seed;
    EXPECT_LT(cornerRms(r.black_corners, shifted(m.marker, -1.0 * v)), 0.3) << "seed " << seed;
    EXPECT_NEAR(r.motion_px, 2.0 * v.norm(), 0.3) << "seed " << seed;
    EXPECT_LT(r.inconsistency_px, 1.0) << "seed " << seed;  // measured 0.11-0.78
  }
}

// A still sheet keeps the marker corners for both templates, exactly as
// before the motion measurement existed.
TEST(InitMotion, StillSheetKeepsTheMarkerCorners) {
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const MovingInit m = renderMoving(seed, steady(Vec2(0, 0)));
    const InitMotion r = measureInitMotion(m.frames.white, m.frames.black, m.frames.aruco, m.frames.aruco_inv,
                                           m.marker);
    ASSERT_TRUE(r.ok()) << toString(r.failure);
    EXPECT_TRUE(r.still) << "seed " << seed << ": motion " << r.motion_px << " px";
    EXPECT_EQ(cornerRms(r.white_corners, m.marker), 0.0);
    EXPECT_EQ(cornerRms(r.black_corners, m.marker), 0.0);
  }
}

// The deliberately biased template: initialised under 4 px/frame, without
// the measurement the tracker locks ~2 frames of motion (7-9 px) off the
// init's corners; with it, within 0.3 px of them (camera px, corner RMS;
// noise 1 DN, seeds 1-6; measured 0.04-0.25 px). The corners themselves
// (found on the motion-compensated captures, edges refined) are 0.70 px
// RMS off the rendered marker here, as on a still sheet (< 1 px bound of
// test_initialiser.cpp).
TEST(InitMotion, BiasedTemplatesAreCorrected) {
  cv::RNG rng(11);
  const Quad rect = rectQuad(412, 284, 200, 200);
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const Vec2 v = velocity(rng, 4.0);
    const MovingInit m = renderMoving(seed, steady(v));
    InitConfig off;
    off.motion.enabled = false;
    const InitResult biased = initialise(m.frames, rect, off);
    const InitResult fixed = initialise(m.frames, rect, InitConfig{});
    ASSERT_TRUE(biased.ok()) << "seed " << seed << ": " << toString(biased.failure);
    ASSERT_TRUE(fixed.ok()) << "seed " << seed << ": " << toString(fixed.failure);
    EXPECT_LT(cornerRms(fixed.surface_corners, m.marker), 1.0);
    EXPECT_TRUE(fixed.edges_refined) << "seed " << seed;
    const double bias_off = cornerRms(lockOnPlacement(biased.templates, m), biased.surface_corners);
    const Quad lock = lockOnPlacement(fixed.templates, m);
    EXPECT_GT(bias_off, 1.5 * v.norm()) << "seed " << seed << ": the uncorrected templates should be off";
    EXPECT_LT(cornerRms(lock, fixed.surface_corners), 0.3) << "seed " << seed << " (uncorrected: " << bias_off << ")";
    EXPECT_LT(cornerRms(lock, m.marker), 1.0) << "seed " << seed;
    EXPECT_NEAR(fixed.motion.motion_px, 2.0 * v.norm(), 0.3);
  }
}

// Motion that is not steady across the captures (the sheet stops between
// ARUCO and ARUCO_INV: a jerk, a hand catching it) cannot be corrected from
// two frames: the attempt fails instead of giving templates of unknown bias.
TEST(InitMotion, UnsteadyMotionFailsTheAttempt) {
  const Vec2 v(4.0, 1.0);
  const MovingInit m = renderMoving(3, {Vec2(0, 0), v, 2.0 * v, 2.0 * v});
  const InitMotion r = measureInitMotion(m.frames.white, m.frames.black, m.frames.aruco, m.frames.aruco_inv,
                                         m.marker);
  EXPECT_EQ(r.failure, InitMotionFailure::kInconsistent) << toString(r.failure);
  EXPECT_GT(r.inconsistency_px, 1.5);
  const InitResult init = initialise(m.frames, rectQuad(412, 284, 200, 200), InitConfig{});
  EXPECT_EQ(init.failure, InitFailure::kMoving) << toString(init.failure);
}

// Another sheet in WHITE than under the marker (swapped between the
// captures): nothing to match, no templates.
TEST(InitMotion, AnotherSheetInWhiteFails) {
  MovingInit m = renderMoving(4, steady(Vec2(2, 0)));
  const MovingInit other = renderMoving(4, steady(Vec2(2, 0)), 99);
  m.frames.white = other.frames.white;
  const InitMotion r = measureInitMotion(m.frames.white, m.frames.black, m.frames.aruco, m.frames.aruco_inv,
                                         m.marker);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.failure == InitMotionFailure::kNoMatch || r.failure == InitMotionFailure::kInconsistent ||
              r.failure == InitMotionFailure::kDiverged)
      << toString(r.failure);
}

TEST(InitMotion, BadInputIsAResult) {
  const MovingInit m = renderMoving(1, steady(Vec2(0, 0)));
  cv::Mat small(10, 10, CV_8UC1, cv::Scalar(0));
  EXPECT_EQ(measureInitMotion(small, m.frames.black, m.frames.aruco, m.frames.aruco_inv, m.marker).failure,
            InitMotionFailure::kBadInput);
  Quad nan = m.marker;
  nan[0].x() = NAN;
  EXPECT_EQ(measureInitMotion(m.frames.white, m.frames.black, m.frames.aruco, m.frames.aruco_inv, nan).failure,
            InitMotionFailure::kBadInput);
  // A dark capture pair: no lit pixels to see the sheet through.
  cv::Mat dark(m.frames.white.size(), CV_8UC1, cv::Scalar(20));
  EXPECT_EQ(measureInitMotion(m.frames.white, m.frames.black, dark, dark, m.marker).failure,
            InitMotionFailure::kFewPixels);
}
