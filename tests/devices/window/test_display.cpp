// common/display: which picture a refresh shows, what it looks like, and
// where it goes in a window.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "display/display_sequence.h"
#include "display/projector_picture.h"
#include "display/window_placement.h"
#include "geometry/homography.h"
#include "rig/content.h"

namespace stickies::display {
namespace {

using rig::PatternKind;

rig::ShownState trackState(const Quad& q) {
  rig::ShownState s;
  s.mode = rig::ProjectorMode::kTrack;
  s.fiducial = q;
  s.content_h = *homographyFrom4(unitSquare(), q);
  return s;
}

const Quad kQuad = {Vec2(300, 200), Vec2(700, 230), Vec2(680, 560), Vec2(320, 600)};

TEST(DisplaySequence, TrackShowsContentWithEveryNthRefreshAFiducialAlternating) {
  const rig::ShownState s = trackState(kQuad);
  for (int n = 0; n < 5; ++n) EXPECT_EQ(sequencePattern(s, n, 6), PatternKind::kContent) << n;
  EXPECT_EQ(sequencePattern(s, 5, 6), PatternKind::kF);
  EXPECT_EQ(sequencePattern(s, 6, 6), PatternKind::kContent);
  EXPECT_EQ(sequencePattern(s, 11, 6), PatternKind::kNotF);
  EXPECT_EQ(sequencePattern(s, 17, 6), PatternKind::kF);
  // 1: fiducial slots only; 0: content only.
  EXPECT_EQ(sequencePattern(s, 0, 1), PatternKind::kF);
  EXPECT_EQ(sequencePattern(s, 1, 1), PatternKind::kNotF);
  for (int n = 0; n < 20; ++n) EXPECT_EQ(sequencePattern(s, n, 0), PatternKind::kContent);
}

TEST(DisplaySequence, InitCyclesFromTheSlotItStartedIn) {
  rig::ShownState s;
  s.mode = rig::ProjectorMode::kInit;
  s.mode_since = fiducialSlotOf(9, 2);  // the mode changed at refresh 9: slot 4
  EXPECT_EQ(s.mode_since, 4);
  EXPECT_EQ(sequencePattern(s, 9, 2), PatternKind::kWhite);  // slot 4's fiducial refresh
  EXPECT_EQ(sequencePattern(s, 10, 2), PatternKind::kContent);
  EXPECT_EQ(sequencePattern(s, 11, 2), PatternKind::kBlack);
  EXPECT_EQ(sequencePattern(s, 13, 2), PatternKind::kAruco);
  EXPECT_EQ(sequencePattern(s, 15, 2), PatternKind::kArucoInv);
  EXPECT_EQ(sequencePattern(s, 17, 2), PatternKind::kWhite);
  s.mode = rig::ProjectorMode::kBlank;
  EXPECT_EQ(sequencePattern(s, 9, 2), PatternKind::kBlack);
}

TEST(ProjectorPicture, ContentIsTheWarpInTheUnitSquareConvention) {
  // The content's outer corners on (99.5, 99.5)-(355.5, 355.5): a shift by 100 px.
  const cv::Mat content = rig::makeTestCard({256, 256});
  PictureRenderer r({1024, 768}, content);
  const cv::Mat& img = r.draw(PatternKind::kContent, trackState(rectQuad(99.5, 99.5, 256, 256)));
  ASSERT_EQ(img.size(), cv::Size(1024, 768));
  EXPECT_EQ(cv::norm(img(cv::Rect(100, 100, 256, 256)), content, cv::NORM_INF), 0);
  cv::Mat outside = img.clone();
  outside(cv::Rect(100, 100, 256, 256)).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside), 0);
}

TEST(ProjectorPicture, FiducialsAreTheRigsPatternsAndTogetherFillTheQuad) {
  PictureRenderer r({1024, 768}, rig::makeTestCard({64, 64}));
  const rig::ShownState s = trackState(kQuad);
  cv::Mat want;
  rig::makeFiducial(want, {1024, 768}, kQuad, Polarity::kF);
  const cv::Mat f = r.draw(PatternKind::kF, s).clone();
  EXPECT_EQ(cv::norm(f, want, cv::NORM_INF), 0);
  const cv::Mat nf = r.draw(PatternKind::kNotF, s).clone();
  EXPECT_EQ(cv::countNonZero(f & nf), 0);  // complementary
  const double lit = cv::countNonZero(f | nf);
  const double area = signedArea(kQuad);
  EXPECT_NEAR(lit, area, 0.01 * area);
  // F and ~F light half each.
  EXPECT_NEAR(cv::countNonZero(f), area / 2, 0.02 * area);
}

TEST(ProjectorPicture, NothingButBlackOutsideItsMode) {
  PictureRenderer r({320, 240}, rig::makeTestCard({64, 64}));
  rig::ShownState blank;  // kBlank
  for (PatternKind k : {PatternKind::kContent, PatternKind::kF, PatternKind::kNotF, PatternKind::kBlack})
    EXPECT_EQ(cv::countNonZero(r.draw(k, blank)), 0) << rig::toString(k);
  EXPECT_EQ(cv::countNonZero(r.drawAverage(blank)), 0);
  EXPECT_EQ(cv::countNonZero(r.draw(PatternKind::kWhite, blank)), 320 * 240);
}

TEST(ProjectorPicture, InitAverageIsTheMeanOfTheFourInitFrames) {
  PictureRenderer r({1024, 768}, rig::makeTestCard({64, 64}));
  rig::ShownState s;
  s.mode = rig::ProjectorMode::kInit;
  s.init_rect = rectQuad(351.5, 223.5, 320, 320);
  const cv::Mat& avg = r.drawAverage(s);
  // Outside: WHITE only, 1/4 of the fiducial share 1/6; inside the marker
  // and its inverse add up to one more lit frame: 1/2 of it.
  EXPECT_NEAR(avg.at<uint8_t>(10, 10), 255.0 / 6 / 4, 0.6);
  EXPECT_NEAR(avg.at<uint8_t>(383, 511), 255.0 / 6 / 2, 0.6);
}

TEST(WindowPlacement, FitsUniformlyAndCentres) {
  Placement p = fitPlacement({1024, 768}, {1920, 1080});
  EXPECT_DOUBLE_EQ(p.scale, 1.40625);
  EXPECT_EQ(p.rect, cv::Rect(240, 0, 1440, 1080));
  p = fitPlacement({1024, 768}, {1280, 960});
  EXPECT_EQ(p.rect, cv::Rect(0, 0, 1280, 960));
  p = fitPlacement({1024, 768}, {1920, 1080}, 1.0);  // never enlarge
  EXPECT_EQ(p.rect, cv::Rect(448, 156, 1024, 768));
}

TEST(WindowPlacement, PixelEdgesMapToPixelEdges) {
  const Placement p = fitPlacement({100, 50}, {200, 100});  // scale 2, no offset
  EXPECT_TRUE(toWindow(p, Vec2(-0.5, -0.5)).isApprox(Vec2(-0.5, -0.5)));
  EXPECT_TRUE(toWindow(p, Vec2(0, 0)).isApprox(Vec2(0.5, 0.5)));
  EXPECT_TRUE(toWindow(p, Vec2(99.5, 49.5)).isApprox(Vec2(199.5, 99.5)));
  const Placement q = fitPlacement({100, 50}, {200, 200});  // scale 2, 50 px bars above and below
  EXPECT_TRUE(toWindow(q, Vec2(0, 0)).isApprox(Vec2(0.5, 50.5)));
}

TEST(WindowPlacement, NearestNeighbourKeepsBinaryPatternsBinaryAndBlackAround) {
  cv::Mat proj(50, 100, CV_8UC1, cv::Scalar(0));
  proj(cv::Rect(10, 10, 1, 1)).setTo(255);
  const Placement p = fitPlacement(proj.size(), {200, 200});
  cv::Mat win;
  placeInto(proj, p, {200, 200}, win);
  ASSERT_EQ(win.size(), cv::Size(200, 200));
  EXPECT_EQ(cv::countNonZero(win), 4);  // one projector pixel = 2 x 2 window pixels
  EXPECT_EQ(win.at<uint8_t>(50 + 20, 20), 255);
  EXPECT_EQ(win.at<uint8_t>(50 + 21, 21), 255);
  // A fractional scale stays binary.
  cv::Mat f;
  rig::makeFiducial(f, {1024, 768}, kQuad, Polarity::kF);
  placeInto(f, fitPlacement(f.size(), {1920, 1080}), {1920, 1080}, win);
  EXPECT_EQ(cv::countNonZero((win > 0) & (win < 255)), 0);
}

}  // namespace
}  // namespace stickies::display
