// CropChooser: the rectangle capture sends to trackers on another host.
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
  EXPECT_TRUE(inside(square(400, 200, 20), r, 40));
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
  EXPECT_TRUE(inside(square(100, 100, 50), r, 40));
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
  EXPECT_TRUE(inside(square(120, 100, 50), r, 40));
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

}  // namespace
}  // namespace stickies
