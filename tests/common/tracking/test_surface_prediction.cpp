// The starts of a re-acquisition near the prediction (tracking/surface_prediction.h).
#include <gtest/gtest.h>

#include <cmath>

#include "tracking/surface_prediction.h"

namespace stickies {
namespace {

Quad at(double x, double y) { return {Vec2(x, y), Vec2(x + 100, y), Vec2(x + 100, y + 100), Vec2(x, y + 100)}; }

TEST(SurfacePrediction, NothingWithoutAPose) { EXPECT_TRUE(SurfacePrediction{}.starts(10).empty()); }

TEST(SurfacePrediction, OnePoseIsTheOnlyStart) {
  SurfacePrediction p;
  p.tracked(5, at(10, 20));
  const auto s = p.starts(40);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_LT(maxCornerDistance(s[0], at(10, 20)), 1e-12);
}

TEST(SurfacePrediction, ConstantVelocityOverTheHistory) {
  SurfacePrediction p;
  for (int k = 0; k < 20; ++k) p.tracked(100 + k, at(10 + 3.0 * k, 20 - 1.0 * k));  // 3, -1 px per frame
  // Newest: frame 119 at (67, 1); 10 frames on: (97, -9); half way (82, -4).
  const auto s = p.starts(129);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_LT(maxCornerDistance(s[0], at(97, -9)), 1e-9);
  EXPECT_LT(maxCornerDistance(s[1], at(82, -4)), 1e-9);
  EXPECT_LT(maxCornerDistance(s[2], at(67, 1)), 1e-9);
  // Capped at max_frames ahead; a frame at or before the newest: no extrapolation.
  EXPECT_LT(maxCornerDistance(p.starts(1000, 20)[0], at(127, -19)), 1e-9);
  EXPECT_EQ(p.starts(119).size(), 1u);
}

TEST(SurfacePrediction, OldRepeatedAndNonFinitePosesAreIgnored) {
  SurfacePrediction p;
  p.tracked(10, at(0, 0));
  p.tracked(12, at(4, 0));
  p.tracked(12, at(400, 0));  // repeated
  p.tracked(11, at(400, 0));  // older
  Quad nan = at(8, 0);
  nan[1] = Vec2(NAN, 0);
  p.tracked(13, nan);
  EXPECT_EQ(p.poses(), 2);
  EXPECT_LT(maxCornerDistance(p.starts(14)[0], at(8, 0)), 1e-9);  // 2 px per frame from 12
  p.reset();
  EXPECT_TRUE(p.starts(14).empty());
}

TEST(SurfacePrediction, APoseFromBeforeAGapGivesNoVelocity) {
  // The last pose before a loss and the first found after it, 40 frames
  // apart (more than the window): a jump, not a speed.
  SurfacePrediction p;
  p.tracked(100, at(0, 0));
  p.tracked(140, at(80, 0));
  EXPECT_FALSE(p.hasVelocity());
  ASSERT_EQ(p.starts(150).size(), 1u);
  EXPECT_LT(maxCornerDistance(p.starts(150)[0], at(80, 0)), 1e-12);
  p.tracked(144, at(88, 0));  // found again 4 frames later: 2 px per frame
  EXPECT_TRUE(p.hasVelocity());
  EXPECT_LT(maxCornerDistance(p.starts(150)[0], at(100, 0)), 1e-9);
}

}  // namespace
}  // namespace stickies
