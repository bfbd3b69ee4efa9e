// Initialisation: the marker is found under perspective, ambient light and
// noise, its corners are ordered like the user rectangle, and a missing
// marker is a clean failure.
#include <gtest/gtest.h>

#include "synthetic.h"
#include "tracking/initialiser.h"

using namespace stickies;
using namespace stickies::testing;

namespace {
InitFrames renderInit(const cv::Mat& texture, const Quad& surface, const Quad& marker, double ambient, double noise,
                      uint64_t seed) {
  SceneSpec s;
  s.surface = surface;
  s.fiducial = marker;
  s.ambient = ambient;
  s.noise_sigma = noise;
  InitFrames f;
  s.noise_seed = seed + 1;
  s.light = Light::kAllOn;
  f.white = renderScene(texture, s);
  s.noise_seed = seed + 2;
  s.light = Light::kOff;
  f.black = renderScene(texture, s);
  s.noise_seed = seed + 3;
  s.aruco = true;
  f.aruco = renderScene(texture, s);
  s.noise_seed = seed + 4;
  s.aruco_inverted = true;
  f.aruco_inv = renderScene(texture, s);
  return f;
}
}  // namespace

TEST(Initialiser, FindsMarkerUnderPerspectiveAmbientAndNoise) {
  const Quad rect = rectQuad(412, 284, 200, 200);  // projector px
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    cv::RNG rng(seed);
    const cv::Mat tex = proceduralTexture(256, seed);
    const Quad surface = randomSurfaceQuad(rng, 320, 240, 160, 20.0);  // strong perspective jitter
    const Quad marker = randomSurfaceQuad(rng, 320 + rng.uniform(-5., 5.), 240, 130, 12.0);
    const double ambient = 30.0 + 10.0 * seed;
    const InitFrames f = renderInit(tex, surface, marker, ambient, 2.0, seed * 10);
    const InitResult r = initialise(f, rect, InitConfig{});
    ASSERT_TRUE(r.ok()) << "seed " << seed << ": " << toString(r.failure);
    // Corner order follows the rectangle: corner i of the marker is rect[i].
    EXPECT_LT(cornerRms(r.surface_corners, marker), 1.0) << "seed " << seed;
    const Quad mapped = applyH(r.H_pc, r.surface_corners);
    EXPECT_LT(cornerRms(mapped, rect), 1e-6);
    EXPECT_TRUE(r.templates.valid());
    EXPECT_GT(r.templates.iplus_mean, r.templates.iminus_mean);
  }
}

TEST(Initialiser, RotatedCameraKeepsCornerOrder) {
  // The camera sees the marker upside down: corner 0 still maps to rect[0].
  const Quad rect = rectQuad(100, 100, 300, 300);
  const cv::Mat tex = proceduralTexture(256, 4);
  const Quad upright = rectQuad(255, 175, 130, 130);
  const Quad rotated = {upright[2], upright[3], upright[0], upright[1]};
  const InitFrames f = renderInit(tex, upright, rotated, 60, 1.0, 77);
  const InitResult r = initialise(f, rect, InitConfig{});
  ASSERT_TRUE(r.ok()) << toString(r.failure);
  EXPECT_LT(cornerRms(r.surface_corners, rotated), 1.0);
}

TEST(Initialiser, FailsCleanlyWithoutMarker) {
  const cv::Mat tex = proceduralTexture(256, 2);
  const Quad q = rectQuad(255, 175, 130, 130);
  InitFrames f = renderInit(tex, q, q, 60, 1.0, 5);
  f.aruco = f.white.clone();
  f.aruco_inv = f.black.clone();
  EXPECT_EQ(initialise(f, rectQuad(0, 0, 100, 100), InitConfig{}).failure, InitFailure::kNoMarker);
  // Projector off for all four: nothing to threshold.
  InitFrames dark = f;
  dark.white = f.black.clone();
  dark.aruco = f.black.clone();
  dark.aruco_inv = f.black.clone();
  EXPECT_EQ(initialise(dark, rectQuad(0, 0, 100, 100), InitConfig{}).failure, InitFailure::kLowContrast);
  // Wrong marker id: not this marker.
  InitFrames ok = renderInit(tex, q, q, 60, 1.0, 6);
  InitConfig other;
  other.marker.marker_id = 7;
  EXPECT_EQ(initialise(ok, rectQuad(0, 0, 100, 100), other).failure, InitFailure::kNoMarker);
}
