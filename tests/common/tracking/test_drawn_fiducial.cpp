#include <gtest/gtest.h>

#include <limits>

#include "geometry/homography.h"
#include "tracking/drawn_fiducial.h"

using namespace stickies;

namespace {
// A camera -> projector homography like the rig's: ~2.2 projector px per
// camera px, a shift and a little perspective.
Mat3 rigHpc() {
  Mat3 h;
  h << 2.2, 0.05, -300.0, -0.03, 2.15, -250.0, 1e-5, -2e-5, 1.0;
  return h;
}
Quad drawnAt(const Quad& cam) { return applyH(rigHpc(), cam); }
}  // namespace

TEST(DrawnFiducial, AFiducialDrawnSomewhereNewStartsWhereItIsSeen) {
  DrawnFiducial d;
  d.setHomography(rigHpc());
  const Quad last = rectQuad(300, 220, 60, 60);
  // Re-placed 30 camera px to the right in one step (a controller back from a stall).
  const Quad now = rectQuad(330, 224, 60, 60);
  const Quad s = d.start(drawnAt(now), last, drawnAt(last));
  EXPECT_LT(maxCornerDistance(s, now), 1e-6);
  // The tracked pose 0.5 px off where H_pc puts it: the start keeps that offset.
  const Quad off = rectQuad(300.5, 220, 60, 60);
  EXPECT_LT(maxCornerDistance(d.start(drawnAt(now), off, drawnAt(last)), rectQuad(330.5, 224, 60, 60)), 1e-3);
  // A control step with the sheet (2 px): the last pose is kept.
  const Quad near = rectQuad(302, 221, 60, 60);
  EXPECT_EQ(maxCornerDistance(d.start(drawnAt(near), last, drawnAt(last)), last), 0.0);
  // Drawn where it was, whatever the last pose told (a garbage fiducial is not replaced).
  const Quad garbage = rectQuad(5000, 5000, 60, 60);
  EXPECT_EQ(maxCornerDistance(d.start(drawnAt(last), garbage, drawnAt(last)), garbage), 0.0);
}

TEST(DrawnFiducial, WithoutAHomographyOrWithGarbageTheLastPoseIsKept) {
  DrawnFiducial d;
  const Quad last = rectQuad(300, 220, 60, 60);
  const Quad far = rectQuad(400, 300, 60, 60);
  EXPECT_FALSE(d.known());
  EXPECT_EQ(maxCornerDistance(d.start(drawnAt(far), last, drawnAt(last)), last), 0.0);
  EXPECT_FALSE(d.asDrawn(far, drawnAt(far), 3.0));
  Mat3 singular = Mat3::Zero();
  d.setHomography(singular);
  EXPECT_FALSE(d.known());
  d.setHomography(rigHpc());
  Quad nan = drawnAt(far);
  nan[1].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(maxCornerDistance(d.start(nan, last, drawnAt(last)), last), 0.0);
  // Projector corners of a frame that reported none (all zero): no pose.
  const Quad zero{Vec2(0, 0), Vec2(0, 0), Vec2(0, 0), Vec2(0, 0)};
  EXPECT_FALSE(d.expected(zero).has_value());
  EXPECT_EQ(maxCornerDistance(d.start(zero, last, drawnAt(last)), last), 0.0);
  // Where the last pose was drawn is not known (a resume): the last pose.
  EXPECT_EQ(maxCornerDistance(d.start(drawnAt(far), last, std::nullopt), last), 0.0);
}

TEST(DrawnFiducial, AsDrawnTellsAFiducialWhereTheProjectorPutItFromAWrongLock) {
  DrawnFiducial d;
  d.setHomography(rigHpc());
  const Quad drawn_cam = rectQuad(300, 220, 60, 60);
  EXPECT_TRUE(d.asDrawn(rectQuad(300.5, 220.3, 60, 60), drawnAt(drawn_cam), DrawnFiducial::kAsDrawnPx));
  EXPECT_FALSE(d.asDrawn(rectQuad(320, 220, 60, 60), drawnAt(drawn_cam), DrawnFiducial::kAsDrawnPx));
}

TEST(DrawnFiducial, ATrustedFiducialTeachesTheHomography) {
  DrawnFiducial d;
  d.setHomography(rigHpc());
  // The sheet tilted: a new plane, a new H_pc, learnt from one trusted frame.
  Mat3 tilted = rigHpc();
  tilted(0, 1) = 0.3;
  tilted(2, 0) = 2e-4;
  const Quad cam = rectQuad(300, 220, 60, 60);
  d.trusted(cam, applyH(tilted, cam));
  const Quad moved = rectQuad(340, 230, 60, 60);
  const auto e = d.expected(applyH(tilted, moved));
  ASSERT_TRUE(e.has_value());
  EXPECT_LT(maxCornerDistance(*e, moved), 1e-6);
  // A degenerate pair teaches nothing.
  Quad line = cam;
  line[2] = line[1];
  line[3] = line[0];
  d.trusted(line, applyH(tilted, cam));
  EXPECT_LT(maxCornerDistance(*d.expected(applyH(tilted, moved)), moved), 1e-6);
}
