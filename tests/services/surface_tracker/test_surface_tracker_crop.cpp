// The surface tracker on inline frames that carry only a region of interest
// (capture's crops for trackers on another host): tracked when the crop holds
// the quads plus the tracker's margin, a counted drop when it does not.
#include <gtest/gtest.h>

#include "surface_tracker_harness.h"

namespace stickies::surface_tracker::test {
namespace {

/// `f` with only the rectangle `r` of its pixels, as capture sends it.
frame_t cropped(const frame_t& f, const cv::Rect& r) {
  frame_t c = f;
  c.roi_x = static_cast<int16_t>(r.x);
  c.roi_y = static_cast<int16_t>(r.y);
  c.roi_width = static_cast<int16_t>(r.width);
  c.roi_height = static_cast<int16_t>(r.height);
  c.data.clear();
  for (int y = r.y; y < r.y + r.height; ++y) {
    const uint8_t* row = f.data.data() + static_cast<size_t>(y) * f.width;
    c.data.insert(c.data.end(), row + r.x, row + r.x + r.width);
  }
  c.data_size = static_cast<int32_t>(c.data.size());
  return c;
}

Tracker noWait() {
  SurfaceTrackerConfig c = Tracker::config();
  c.wait_fiducial_ms = 0;
  return Tracker(c);
}

TEST(SurfaceTrackerCrop, TracksInACropAroundTheQuads) {
  Scene scene;  // the sheet at x 230..410, y 150..330 of 640 x 480
  Tracker t = noWait();
  ASSERT_TRUE(t.init(scene, 10));
  t.frame(cropped(scene.fiducialFrame(14, 13), cv::Rect(190, 110, 260, 260)));
  ASSERT_EQ(t.last().status, kTracked) << t.last().detail;
  EXPECT_LT(cornerRms(support::toQuad(t.last().corners), scene.surface), 1.0);
  EXPECT_EQ(t.logic.framesOutsideCrop(), 0u);
}

TEST(SurfaceTrackerCrop, AQuadOutsideTheCropIsACountedDrop) {
  Scene scene;
  Tracker t = noWait();
  ASSERT_TRUE(t.init(scene, 10));
  t.frame(scene.fiducialFrame(14, 13));
  ASSERT_EQ(t.last().status, kTracked) << t.last().detail;
  const Quad before = t.logic.chain().surface();
  // A crop that holds the sheet but not the tracker's margin around it, then one elsewhere.
  t.frame(cropped(scene.fiducialFrame(15, 14), cv::Rect(232, 152, 176, 176)));
  EXPECT_EQ(t.last().status, kDropped) << t.last().detail;
  t.frame(cropped(scene.fiducialFrame(16, 15), cv::Rect(0, 0, 100, 100)));
  EXPECT_EQ(t.last().status, kDropped) << t.last().detail;
  EXPECT_EQ(t.last().seq, 16);
  EXPECT_EQ(t.logic.framesOutsideCrop(), 2u);
  // The chain is kept: the next whole frame tracks from it.
  EXPECT_EQ(t.logic.chain().surface(), before);
  t.frame(scene.fiducialFrame(17, 16));
  EXPECT_EQ(t.last().status, kTracked) << t.last().detail;
}

}  // namespace
}  // namespace stickies::surface_tracker::test
