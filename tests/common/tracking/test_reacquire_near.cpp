// Re-acquisition near a prediction (tracking/reacquire_near.h) on seeded
// synthetic scenes with exact ground truth: the sheet moved up to ~50 px
// and turned since the predicted pose; another sheet, or none, where it is
// predicted must not be taken for it.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "synthetic.h"
#include "tracking/reacquire_near.h"
#include "tracking/templates.h"

namespace stickies {
namespace {

using testing::Light;
using testing::SceneSpec;

Quad square(double cx, double cy, double side, double angle_deg) {
  return testing::rotatedSquare(cx, cy, side, angle_deg);
}

cv::Mat capture(const cv::Mat& texture, const Quad& where, Light light, uint64_t noise_seed) {
  SceneSpec s;
  s.surface = s.fiducial = where;
  s.light = light;
  s.noise_seed = noise_seed;
  return testing::renderScene(texture, s);
}

struct Scene {
  cv::Mat texture;
  TrackingTemplates templates;
};

Scene firstInit(uint64_t texture_seed, const Quad& where) {
  Scene r;
  r.texture = testing::proceduralTexture(512, texture_seed);
  auto t = makeTemplates(capture(r.texture, where, Light::kAllOn, 1), capture(r.texture, where, Light::kOff, 2),
                         where, 112);
  EXPECT_TRUE(t.has_value());
  if (t) r.templates = *t;
  return r;
}

TEST(ReacquireNear, FindsTheSheetFarFromThePrediction) {
  // The prediction is off by up to 50 px and 10 degrees (a sheet on the
  // 4 Hz circle, 20-30 ms after the last tracked pose). 0.5 px per corner,
  // as the global search's test.
  const Quad home = square(320, 240, 130, 0);
  const Scene s = firstInit(7, home);
  struct Move {
    double dx, dy, dside, angle;
  };
  for (const Move m : {Move{0, 0, 0, 0}, Move{30, 0, 0, 0}, Move{-25, 35, 0, 5}, Move{40, 30, 10, -10},
                       Move{-50, 0, -10, 8}}) {
    const Quad now = square(320 + m.dx, 240 + m.dy, 130 + m.dside, m.angle);
    const cv::Mat white = capture(s.texture, now, Light::kAllOn, 11);
    const ReacquireResult r = reacquireNear(s.templates, white, {home});
    ASSERT_TRUE(r.ok()) << toString(r.failure) << " for a move of (" << m.dx << ", " << m.dy << ") ncc " << r.ncc;
    EXPECT_LT(maxCornerDistance(r.corners, now), 0.5) << "for a move of (" << m.dx << ", " << m.dy << ")";
    EXPECT_GT(r.ncc, 0.9);
  }
  // 56 px away and turned 15 degrees (the sheet must stay inside the crop: 96 px around the start).
  const Quad far = square(370, 265, 135, 15);
  const ReacquireResult r = reacquireNear(s.templates, capture(s.texture, far, Light::kAllOn, 11), {home});
  ASSERT_TRUE(r.ok()) << toString(r.failure) << " ncc " << r.ncc;
  EXPECT_LT(maxCornerDistance(r.corners, far), 0.5);
}

TEST(ReacquireNear, TheBestOfSeveralStartsWins) {
  // A wrong start (the sheet's velocity extrapolated the wrong way) next to
  // a good one (the last pose).
  const Quad home = square(320, 240, 130, 0), now = square(335, 245, 130, 3);
  const Scene s = firstInit(7, home);
  const ReacquireResult r =
      reacquireNear(s.templates, capture(s.texture, now, Light::kAllOn, 11), {square(520, 400, 130, 0), home});
  ASSERT_TRUE(r.ok()) << toString(r.failure);
  EXPECT_LT(maxCornerDistance(r.corners, now), 0.5);
}

TEST(ReacquireNear, AnotherSheetOrNoneIsNotTakenForIt) {
  const Quad home = square(320, 240, 130, 0);
  const Scene s = firstInit(7, home);
  const cv::Mat other = testing::proceduralTexture(512, 99);
  EXPECT_FALSE(reacquireNear(s.templates, capture(other, home, Light::kAllOn, 11), {home}).ok());
  cv::Mat wall(480, 640, CV_8UC1, cv::Scalar(70));
  cv::Mat noise(wall.size(), CV_8UC1);
  cv::randn(noise, 0, 2);
  wall += noise;
  EXPECT_FALSE(reacquireNear(s.templates, wall, {home}).ok());
  // The view is dark where the sheet was (it left).
  EXPECT_FALSE(reacquireNear(s.templates, cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)), {home}).ok());
}

TEST(ReacquireNear, BadInputIsAResult) {
  const Quad home = square(320, 240, 130, 0);
  const Scene s = firstInit(7, home);
  const cv::Mat white = capture(s.texture, home, Light::kAllOn, 3);
  EXPECT_EQ(reacquireNear(s.templates, white, {}).failure, ReacquireFailure::kBadInput);
  EXPECT_EQ(reacquireNear(TrackingTemplates{}, white, {home}).failure, ReacquireFailure::kBadInput);
  EXPECT_EQ(reacquireNear(s.templates, cv::Mat(), {home}).failure, ReacquireFailure::kBadInput);
  Quad nan = home;
  nan[2] = Vec2(NAN, 3);
  EXPECT_EQ(reacquireNear(s.templates, white, {nan}).failure, ReacquireFailure::kBadInput);
  // A start far outside the image: nothing to crop.
  EXPECT_FALSE(reacquireNear(s.templates, white, {square(5000, 5000, 130, 0)}).ok());
}

TEST(ReacquireNear, TheWarmUpFindsItsScene) { EXPECT_TRUE(warmUpReacquisition()); }

}  // namespace
}  // namespace stickies
