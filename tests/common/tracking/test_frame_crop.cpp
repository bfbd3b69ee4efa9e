// CropChooser: the rectangle capture sends to trackers on another host.
#include <cmath>

#include <gtest/gtest.h>

#include "tracking/frame_crop.h"

namespace stickies {
namespace {

constexpr int kW = 640, kH = 480;

Quad square(double x, double y, double side) {
  return {Vec2(x, y), Vec2(x + side, y), Vec2(x + side, y + side), Vec2(x, y + side)};
}

bool inside(const Quad& q, const CropRect& r, int margin) {
  for (const Vec2& p : q)
    if (p.x() - margin < r.x || p.y() - margin < r.y || p.x() + margin > r.x + r.width - 1 ||
        p.y() + margin > r.y + r.height - 1)
      return false;
  return true;
}

TEST(FrameCrop, FullFrameBeforeAnythingIsTracked) {
  CropChooser c(CropSettings{});
  const CropRect r = c.choose(0, kW, kH);
  EXPECT_TRUE(r.full);
  EXPECT_EQ(r.x, 0);
  EXPECT_EQ(r.y, 0);
  EXPECT_EQ(r.width, kW);
  EXPECT_EQ(r.height, kH);
  c.onSurface(3, false, square(100, 100, 50));  // not tracked: still nothing to crop around
  EXPECT_TRUE(c.choose(4, kW, kH).full);
}

TEST(FrameCrop, CoversTheQuadsPlusTheMargin) {
  CropSettings s;
  s.margin_px = 30;
  CropChooser c(s);
  const Quad surface = square(200.3, 150.7, 120), fiducial = square(230, 180, 60);
  c.onSurface(10, true, surface);
  c.onFiducial(10, true, fiducial);
  const CropRect r = c.choose(11, kW, kH);
  EXPECT_FALSE(r.full);
  EXPECT_TRUE(inside(surface, r, s.margin_px));
  EXPECT_TRUE(inside(fiducial, r, s.margin_px));
  // Not much more than the box plus margins: 120 + 2 * 30 + rounding.
  EXPECT_LE(r.width, 120 + 2 * 30 + 3);
  EXPECT_LE(r.height, 120 + 2 * 30 + 3);
  EXPECT_LT(r.bytes(), int64_t{kW} * kH / 5);
}

TEST(FrameCrop, TheFiducialWidensTheBox) {
  CropChooser c(CropSettings{});
  c.onSurface(5, true, square(300, 200, 50));
  c.onFiducial(5, true, square(400, 200, 20));  // outside the surface (a wrong pose still gets its pixels)
  const CropRect r = c.choose(6, kW, kH);
  EXPECT_TRUE(inside(square(400, 200, 20), r, CropSettings{}.margin_px));
}

TEST(FrameCrop, ClippedToTheImage) {
  CropChooser c(CropSettings{});
  c.onSurface(1, true, square(-20, 440, 60));  // past the left and bottom edges
  const CropRect r = c.choose(2, kW, kH);
  EXPECT_FALSE(r.full);
  EXPECT_EQ(r.x, 0);
  EXPECT_GE(r.y, 0);
  EXPECT_EQ(r.y + r.height, kH);
  EXPECT_LE(r.x + r.width, kW);
}

TEST(FrameCrop, QuadsOutsideTheImageGiveTheFullFrame) {
  CropChooser c(CropSettings{});
  c.onSurface(1, true, square(2000, 2000, 50));
  EXPECT_TRUE(c.choose(2, kW, kH).full);
}

TEST(FrameCrop, StaleQuadsGiveTheFullFrame) {
  CropSettings s;
  s.max_age_frames = 4;
  CropChooser c(s);
  c.onSurface(10, true, square(100, 100, 50));
  EXPECT_FALSE(c.choose(14, kW, kH).full);
  EXPECT_TRUE(c.choose(15, kW, kH).full);
}

TEST(FrameCrop, NonFiniteCornersAreIgnored) {
  CropChooser c(CropSettings{});
  Quad bad = square(100, 100, 50);
  bad[2] = Vec2(std::nan(""), 3);
  c.onSurface(1, true, bad);
  EXPECT_TRUE(c.choose(2, kW, kH).full);
  c.onSurface(2, true, square(100, 100, 50));
  c.onSurface(3, true, bad);  // the last good one stays
  const CropRect r = c.choose(4, kW, kH);
  EXPECT_FALSE(r.full);
  EXPECT_TRUE(inside(square(100, 100, 50), r, CropSettings{}.margin_px));
}

TEST(FrameCrop, InitRequestGivesFullFramesUntilTrackedInALaterFrame) {
  CropChooser c(CropSettings{});
  c.onSurface(20, true, square(100, 100, 50));
  c.onInitRequest(25);
  EXPECT_TRUE(c.choose(26, kW, kH).full);
  c.onSurface(24, true, square(100, 100, 50));  // an answer to a frame from before the request
  EXPECT_TRUE(c.choose(27, kW, kH).full);
  c.onSurface(26, true, square(120, 100, 50));
  const CropRect r = c.choose(28, kW, kH);
  EXPECT_FALSE(r.full);
  EXPECT_TRUE(inside(square(120, 100, 50), r, CropSettings{}.margin_px));
}

TEST(FrameCrop, RequestedFullFrames) {
  CropChooser c(CropSettings{});
  c.onSurface(1, true, square(100, 100, 50));
  c.requestFull(2);
  EXPECT_TRUE(c.choose(2, kW, kH).full);
  EXPECT_TRUE(c.choose(3, kW, kH).full);
  EXPECT_FALSE(c.choose(4, kW, kH).full);
}

TEST(FrameCrop, ACropTheSizeOfTheImageIsMarkedFull) {
  CropChooser c(CropSettings{});
  c.onSurface(1, true, square(0, 0, kW));
  const CropRect r = c.choose(2, kW, kH);
  EXPECT_TRUE(r.full);
  EXPECT_EQ(r.bytes(), int64_t{kW} * kH);
}

TEST(FrameCrop, FollowsTheMotionPredictedFromTheLastTwoAnswers) {
  CropSettings s;
  s.margin_px = 28;
  CropChooser c(s);
  // 3 px per frame to the right; answers arrive 4 frames late.
  for (int64_t seq = 10; seq <= 20; ++seq) c.onSurface(seq, true, square(100 + 3.0 * static_cast<double>(seq), 200, 100));
  EXPECT_EQ(c.predictionErrorPx(), 0.0);  // no crop chosen yet: nothing predicted to be wrong about
  const int margin = c.marginPx();
  EXPECT_EQ(margin, 28);
  const CropRect r = c.choose(24, kW, kH);
  ASSERT_FALSE(r.full);
  // The surface tracker starts from a pose of frames 20 (the last answer) to
  // 23 (it kept up), the fiducial tracker from frame 24's.
  for (int64_t seq = 20; seq <= 24; ++seq) EXPECT_TRUE(inside(square(100 + 3.0 * static_cast<double>(seq), 200, 100), r, margin));
  // ...and no wider than those plus the margin: the motion from 20 to 24 is 12 px.
  EXPECT_LE(r.width, 100 + 12 + 2 * margin + 3);
  EXPECT_FALSE(inside(square(100 + 3.0 * 19, 200, 100), r, margin));
  EXPECT_FALSE(inside(square(100 + 3.0 * 25, 200, 100), r, margin));
}

TEST(FrameCrop, APredictionErrorWidensTheMarginAndDecays) {
  CropSettings s;
  s.margin_px = 28;
  s.max_extra_px = 32;
  CropChooser c(s);
  c.onSurface(1, true, square(100, 100, 50));
  c.onSurface(2, true, square(100, 100, 50));
  EXPECT_EQ(c.marginPx(), 28);
  c.choose(3, kW, kH);                         // predicts frame 3 where frame 2 was
  c.onSurface(3, true, square(105, 100, 50));  // 5 px off that
  EXPECT_NEAR(c.predictionErrorPx(), 5.0, 1e-9);
  EXPECT_EQ(c.marginPx(), 28 + 10);
  EXPECT_TRUE(inside(square(105, 100, 50), c.choose(4, kW, kH), 28 + 10));
  c.onSurface(4, true, square(110, 100, 50));  // as predicted at 5 px per frame
  for (int64_t seq = 5; seq < 40; ++seq) {
    c.choose(seq, kW, kH);
    c.onSurface(seq, true, square(105 + 5.0 * static_cast<double>(seq - 3), 100, 50));
  }
  EXPECT_LT(c.predictionErrorPx(), 0.2);  // predicted again: the error decays by 10 % per answer
  EXPECT_EQ(c.marginPx(), 29);
  c.choose(40, kW, kH);
  c.onSurface(40, true, square(1000, 100, 50));  // a jump: the extra margin is capped
  EXPECT_EQ(c.marginPx(), 28 + 32);
}

TEST(FrameCrop, TheErrorIsThatOfTheCropsPredictionForLateAnswers) {
  CropSettings s;
  s.margin_px = 28;
  CropChooser c(s);
  // Answers 3 frames late; the sheet accelerates by 0.5 px per frame per frame.
  auto x = [](int64_t seq) { return 100 + 0.25 * static_cast<double>(seq * seq); };
  for (int64_t seq = 0; seq < 3; ++seq) c.onSurface(seq, true, square(x(seq), 100, 50));
  for (int64_t seq = 3; seq < 40; ++seq) {
    const CropRect r = c.choose(seq + 3, kW, kH);
    EXPECT_TRUE(inside(square(x(seq + 2), 100, 50), r, 24)) << "frame " << seq + 3;  // the tracker's own ROI
    c.onSurface(seq, true, square(x(seq), 100, 50));
  }
  // Extrapolated over 3 to 4 frames the error is a few px, not the 0.5 px of one frame.
  EXPECT_GT(c.predictionErrorPx(), 1.5);
  EXPECT_GT(c.marginPx(), 28 + 2);
}

TEST(FrameCrop, AFiducialOffItsPredictionWidensTheMarginToo) {
  CropSettings s;
  s.margin_px = 25;
  CropChooser c(s);
  for (int64_t seq = 1; seq <= 3; ++seq) {
    c.onSurface(seq, true, square(200, 200, 100));
    c.onFiducial(seq, true, square(200, 200, 100));
  }
  c.choose(5, kW, kH);  // predicts the fiducial of frame 4 (the trackers start from it)
  EXPECT_EQ(c.marginPx(), 25);
  c.onFiducial(4, true, square(206, 200, 100));  // the command sped up: 6 px off the still prediction
  EXPECT_NEAR(c.predictionErrorPx(), 6.0, 1e-9);
  EXPECT_EQ(c.marginPx(), 25 + 12);
  c.onSurface(4, true, square(200, 200, 100));  // a surface as predicted keeps the error (decayed)
  EXPECT_NEAR(c.predictionErrorPx(), 5.4, 1e-9);
}

TEST(FrameCrop, AMissedCropGivesOneWholeFrameThenWiderCrops) {
  CropChooser c(CropSettings{});
  c.onSurface(1, true, square(100, 100, 50));
  EXPECT_FALSE(c.choose(2, kW, kH).full);
  const int before = c.marginPx();
  c.onMissed(2);
  EXPECT_TRUE(c.choose(3, kW, kH).full);
  const CropRect r = c.choose(4, kW, kH);
  EXPECT_FALSE(r.full);  // one whole frame, not a switch to whole frames
  EXPECT_GT(c.marginPx(), before);
  EXPECT_TRUE(inside(square(100, 100, 50), r, c.marginPx()));
}

TEST(FrameCrop, NoVelocityAcrossAReinitialisation) {
  CropChooser c(CropSettings{});
  c.onSurface(10, true, square(100, 100, 50));
  c.onSurface(11, true, square(110, 100, 50));
  c.onInitRequest(12);
  c.onSurface(20, true, square(300, 200, 50));  // tracked again after the init frames
  c.onSurface(21, true, square(300, 200, 50));
  const CropRect r = c.choose(22, kW, kH);
  ASSERT_FALSE(r.full);
  EXPECT_TRUE(inside(square(300, 200, 50), r, CropSettings{}.margin_px));
  EXPECT_LE(r.width, 50 + 2 * CropSettings{}.margin_px + 3);  // not stretched by a velocity from before
}

TEST(FrameCrop, TheFiducialIsPredictedToo) {
  CropSettings s;
  CropChooser c(s);
  for (int64_t seq = 1; seq <= 5; ++seq) {
    c.onSurface(seq, true, square(200, 200, 60));
    c.onFiducial(seq, true, square(300 + 4.0 * static_cast<double>(seq), 200, 20));  // outside the surface, moving
  }
  const CropRect r = c.choose(9, kW, kH);
  EXPECT_TRUE(inside(square(300 + 4.0 * 5, 200, 20), r, s.margin_px));  // the last answer
  EXPECT_TRUE(inside(square(300 + 4.0 * 8, 200, 20), r, s.margin_px));  // predicted for seq - 1
  EXPECT_FALSE(inside(square(300 + 4.0 * 9, 200, 20), r, s.margin_px));  // no tracker starts from frame 9's fiducial
}

}  // namespace
}  // namespace stickies
