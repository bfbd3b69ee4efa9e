// Bad input gives an error result: no crash, no exception, no NaN pose.
#include <gtest/gtest.h>

#include <limits>

#include "synthetic.h"
#include "tracking/fiducial_tracker.h"
#include "tracking/initialiser.h"
#include "tracking/surface_tracker.h"

using namespace stickies;
using namespace stickies::testing;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void expectError(const esm::Result& r) {
  EXPECT_EQ(r.status, esm::Status::kInvalid);
  EXPECT_TRUE(r.pose.allFinite());
  EXPECT_EQ(r.iterations, 0);
}
}  // namespace

TEST(BadInput, FrameRoiRejectsBadImages) {
  FrameRoi roi(640, 480);
  EXPECT_FALSE(roi.buildFull(cv::Mat()));
  EXPECT_FALSE(roi.buildFull(cv::Mat::zeros(480, 640, CV_8UC3)));
  EXPECT_FALSE(roi.buildFull(cv::Mat::zeros(480, 640, CV_32FC1)));
  EXPECT_FALSE(roi.buildFull(cv::Mat::zeros(481, 640, CV_8UC1)));  // larger than preallocated
  Quad nan = rectQuad(10, 10, 100, 100);
  nan[1].y() = kNaN;
  EXPECT_FALSE(roi.build(cv::Mat::zeros(480, 640, CV_8UC1), {&nan}, 8));
  const Quad far = rectQuad(5000, 5000, 10, 10);
  EXPECT_FALSE(roi.build(cv::Mat::zeros(480, 640, CV_8UC1), {&far}, 8));
  EXPECT_TRUE(roi.empty());
}

TEST(BadInput, TrackersReturnErrorResults) {
  const TrackingCase c = makeCase(1);
  const auto templates = makeTemplates(c.white, c.black, c.surface_truth, 112);
  ASSERT_TRUE(templates);
  SurfaceTracker st;
  FiducialTracker ft;
  FrameRoi roi(640, 480);
  ASSERT_TRUE(roi.buildFull(c.lit));
  // Not ready yet.
  expectError(st.track(roi, Polarity::kF, c.surface_truth, c.surface_truth));
  expectError(ft.track(roi, Polarity::kF, c.surface_truth, c.surface_truth));
  ASSERT_TRUE(st.setTemplates(*templates));
  ASSERT_TRUE(ft.setTemplates(*templates));
  Quad nan = c.surface_truth;
  nan[2].x() = kNaN;
  const Quad degenerate = {Vec2(300, 200), Vec2(300, 200), Vec2(300, 200), Vec2(300, 200)};
  const Quad bow = {c.surface_truth[0], c.surface_truth[2], c.surface_truth[1], c.surface_truth[3]};
  const Quad outside = rectQuad(700, 500, 100, 100);
  for (const Quad& q : {nan, degenerate, bow, outside}) {
    expectError(st.track(roi, Polarity::kF, q, c.surface_truth));
    expectError(st.track(roi, Polarity::kF, c.surface_truth, q));
    expectError(ft.track(roi, Polarity::kF, q, c.surface_truth));
    expectError(ft.track(roi, Polarity::kF, c.surface_truth, q));
  }
  FrameRoi empty(640, 480);
  expectError(st.track(empty, Polarity::kF, c.surface_truth, c.surface_truth));
  // A blank image: the pose stays finite, whatever the status.
  FrameRoi blank(640, 480);
  const cv::Mat flat(480, 640, CV_8UC1, cv::Scalar(100));
  ASSERT_TRUE(blank.buildFull(flat));
  const esm::Result r = st.track(blank, Polarity::kF, c.surface_truth, c.surface_truth);
  EXPECT_TRUE(r.pose.allFinite());
  for (const Vec2& p : r.corners) EXPECT_TRUE(p.allFinite());
  // A textureless template on a textureless image: the system is singular,
  // the tracker says so and keeps the start.
  const auto flat_templates = makeTemplates(flat, flat, c.surface_truth, 112);
  ASSERT_TRUE(flat_templates);
  SurfaceTrackerConfig plain;
  plain.pixel_selection = plain.gain = false;
  SurfaceTracker flat_tracker(plain);
  ASSERT_TRUE(flat_tracker.setTemplates(*flat_templates));
  const esm::Result f = flat_tracker.track(blank, Polarity::kF, c.surface_truth, c.surface_truth);
  EXPECT_EQ(f.status, esm::Status::kDiverged);
  EXPECT_LT(cornerRms(f.corners, c.surface_truth), 1e-6);
  EXPECT_TRUE(f.pose.allFinite());
}

TEST(BadInput, TemplatesAndInitialiser) {
  const TrackingCase c = makeCase(2);
  Quad nan = c.surface_truth;
  nan[0].y() = kNaN;
  EXPECT_FALSE(makeTemplates(c.white, c.black, nan, 112));
  EXPECT_FALSE(makeTemplates(cv::Mat(), c.black, c.surface_truth, 112));
  EXPECT_FALSE(makeTemplates(c.white, cv::Mat::zeros(480, 640, CV_16UC1), c.surface_truth, 112));
  TrackingTemplates t;
  SurfaceTracker st;
  EXPECT_FALSE(st.setTemplates(t));
  InitFrames f{c.white, c.black, c.white, cv::Mat()};
  EXPECT_EQ(initialise(f, rectQuad(0, 0, 10, 10), InitConfig{}).failure, InitFailure::kBadInput);
  InitFrames g{c.white, c.black, c.white, c.black(cv::Rect(0, 0, 100, 100)).clone()};
  EXPECT_EQ(initialise(g, rectQuad(0, 0, 10, 10), InitConfig{}).failure, InitFailure::kBadInput);
  InitFrames h{c.white, c.black, c.white, c.black};
  EXPECT_EQ(initialise(h, {Vec2(0, 0), Vec2(0, 0), Vec2(0, 0), Vec2(0, 0)}, InitConfig{}).failure,
            InitFailure::kBadInput);
  InitConfig unknown;
  unknown.marker.dictionary = "DICT_NOPE";
  EXPECT_NE(initialise(h, rectQuad(0, 0, 10, 10), unknown).failure, InitFailure::kNone);
}
