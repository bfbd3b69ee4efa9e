// Re-acquisition of the first initialisation's surface in a WHITE capture
// (tracking/reacquire.h), on seeded synthetic scenes with exact ground
// truth: the sheet moved, turned and changed scale since the reference;
// another sheet, or none, must not be taken for it.
#include <gtest/gtest.h>

#include <cmath>

#include "synthetic.h"
#include "tracking/reacquire.h"
#include "tracking/templates.h"

namespace stickies {
namespace {

using testing::Light;
using testing::SceneSpec;

Quad square(double cx, double cy, double side, double angle_deg) {
  return testing::rotatedSquare(cx, cy, side, angle_deg);
}

struct Reference {
  cv::Mat texture;
  TrackingTemplates templates;
  ReacquireReference ref;
};

/// The first initialisation: the sheet at rest, the surface quad at `where`.
Reference firstInit(uint64_t texture_seed, const Quad& where) {
  Reference r;
  r.texture = testing::proceduralTexture(512, texture_seed);
  SceneSpec s;
  s.surface = s.fiducial = where;
  s.light = Light::kAllOn;
  const cv::Mat white = testing::renderScene(r.texture, s);
  s.light = Light::kOff;
  s.noise_seed = 2;
  const cv::Mat black = testing::renderScene(r.texture, s);
  auto t = makeTemplates(white, black, where, 112);
  EXPECT_TRUE(t.has_value());
  if (t) r.templates = *t;
  auto ref = makeReacquireReference(r.templates);
  EXPECT_TRUE(ref.has_value());
  if (ref) r.ref = *ref;
  return r;
}

cv::Mat whiteCapture(const cv::Mat& texture, const Quad& where, uint64_t noise_seed) {
  SceneSpec s;
  s.surface = s.fiducial = where;
  s.light = Light::kAllOn;
  s.noise_seed = noise_seed;
  return testing::renderScene(texture, s);
}

TEST(Reacquire, FindsTheSheetWhereverItMoved) {
  // Tolerance: 0.5 px per corner after ESM on a 130-px quad with 1 DN noise
  // (the trackers' own accuracy is ~0.1 px; the bound leaves room for the
  // texture's smoothness).
  const Quad home = square(320, 240, 130, 0);
  const Reference r = firstInit(7, home);
  ASSERT_TRUE(r.ref.valid());
  struct Move {
    double cx, cy, side, angle;
  };
  for (const Move m : {Move{320, 240, 130, 0}, Move{400, 200, 130, 0}, Move{250, 300, 120, 12},
                       Move{380, 260, 150, -20}, Move{200, 180, 110, 30}}) {
    const Quad now = square(m.cx, m.cy, m.side, m.angle);
    const ReacquireResult res = reacquire(r.ref, r.templates, whiteCapture(r.texture, now, 11));
    ASSERT_TRUE(res.ok()) << toString(res.failure) << " at (" << m.cx << ", " << m.cy << ") angle " << m.angle
                          << ": " << res.matches << " matches, " << res.inliers << " inliers, ncc " << res.ncc;
    EXPECT_LT(maxCornerDistance(res.corners, now), 0.5) << "at (" << m.cx << ", " << m.cy << ") angle " << m.angle;
    EXPECT_GT(res.ncc, 0.9);
  }
}

TEST(Reacquire, AnotherSheetOrNoneIsNotTakenForIt) {
  const Quad home = square(320, 240, 130, 0);
  const Reference r = firstInit(7, home);
  ASSERT_TRUE(r.ref.valid());
  // Another texture where the sheet was.
  const cv::Mat other = testing::proceduralTexture(512, 99);
  EXPECT_FALSE(reacquire(r.ref, r.templates, whiteCapture(other, home, 11)).ok());
  // No sheet: a uniform wall with read noise.
  cv::Mat wall(480, 640, CV_8UC1, cv::Scalar(70));
  cv::Mat noise(wall.size(), CV_8UC1);
  cv::randn(noise, 0, 2);
  wall += noise;
  const ReacquireResult none = reacquire(r.ref, r.templates, wall);
  EXPECT_FALSE(none.ok());
  EXPECT_NE(none.failure, ReacquireFailure::kNone);
}

TEST(Reacquire, BadInputIsAResult) {
  const Quad home = square(320, 240, 130, 0);
  const Reference r = firstInit(7, home);
  EXPECT_EQ(reacquire(r.ref, r.templates, cv::Mat()).failure, ReacquireFailure::kBadInput);
  EXPECT_EQ(reacquire(ReacquireReference{}, r.templates, whiteCapture(r.texture, home, 3)).failure,
            ReacquireFailure::kBadInput);
  cv::Mat colour(480, 640, CV_8UC3, cv::Scalar::all(100));
  EXPECT_EQ(reacquire(r.ref, r.templates, colour).failure, ReacquireFailure::kBadInput);
  EXPECT_FALSE(makeReacquireReference(TrackingTemplates{}).has_value());
  TrackingTemplates flat = r.templates;  // a surface without corners to match
  flat.iplus.setTo(120.0f);
  EXPECT_FALSE(makeReacquireReference(flat).has_value());
}

TEST(Reacquire, NccOfImages) {
  cv::Mat a(16, 16, CV_32FC1), b;
  cv::randu(a, 0, 255);
  EXPECT_NEAR(normalisedCrossCorrelation(a, a), 1.0, 1e-6);
  b = 3.0 * a + 20.0;  // gain and bias do not matter
  EXPECT_NEAR(normalisedCrossCorrelation(a, b), 1.0, 1e-6);
  b = -a;
  EXPECT_NEAR(normalisedCrossCorrelation(a, b), -1.0, 1e-6);
  EXPECT_EQ(normalisedCrossCorrelation(a, cv::Mat(16, 16, CV_32FC1, cv::Scalar(5))), 0.0);  // flat
  EXPECT_EQ(normalisedCrossCorrelation(a, cv::Mat(8, 8, CV_32FC1, cv::Scalar(5))), 0.0);    // sizes differ
}

}  // namespace
}  // namespace stickies
