// tracking/surface_chain.h: what the surface tracker's next frame starts
// from, as the service and stickies-replay chain it.
#include <gtest/gtest.h>

#include <cmath>

#include "tracking/surface_chain.h"

namespace stickies {
namespace {

TEST(SurfaceChain, StartPutsTheFiducialOnTheSurface) {
  SurfaceChain c;
  const Quad q = rectQuad(10, 20, 100, 100);
  c.start(7, q);
  EXPECT_EQ(c.surface(), q);
  EXPECT_EQ(c.fiducialPose(), q);
  EXPECT_EQ(c.fiducialSeq(), 7);
  EXPECT_EQ(c.trackedSeq(), -1);
  EXPECT_FALSE(c.waitsForFiducial(8));  // nothing tracked yet
}

TEST(SurfaceChain, TrackedFramesWaitForTheirFiducial) {
  SurfaceChain c;
  c.start(7, rectQuad(10, 20, 100, 100));
  const Quad s = rectQuad(12, 20, 100, 100);
  c.tracked(8, s);
  EXPECT_EQ(c.surface(), s);
  EXPECT_TRUE(c.waitsForFiducial(9));
  EXPECT_FALSE(c.waitsForFiducial(10));  // 9 was not tracked here
  EXPECT_TRUE(c.fiducial(8, s));
  EXPECT_FALSE(c.waitsForFiducial(9));
}

TEST(SurfaceChain, OnlyNewerFiniteFiducialsAreTaken) {
  SurfaceChain c;
  const Quad start = rectQuad(10, 20, 100, 100), f = rectQuad(11, 21, 100, 100);
  c.start(7, start);
  EXPECT_FALSE(c.fiducial(7, f));  // not newer than the start
  Quad nan = f;
  nan[3].y() = std::nan("");
  EXPECT_FALSE(c.fiducial(9, nan));
  EXPECT_EQ(c.fiducialPose(), start);
  EXPECT_TRUE(c.fiducial(9, f));
  EXPECT_FALSE(c.fiducial(8, start));
  EXPECT_FALSE(c.fiducial(9, start));
  EXPECT_EQ(c.fiducialPose(), f);
  EXPECT_EQ(c.fiducialSeq(), 9);
}

TEST(SurfaceChain, ResumeGivesTheFiducialItsOwnPose) {
  SurfaceChain c;
  c.tracked(3, rectQuad(0, 0, 50, 50));
  const Quad s = rectQuad(10, 20, 100, 100), f = rectQuad(14, 22, 100, 100);
  c.start(40, s, f);
  EXPECT_EQ(c.surface(), s);
  EXPECT_EQ(c.fiducialPose(), f);
  EXPECT_EQ(c.fiducialSeq(), 40);
  EXPECT_EQ(c.trackedSeq(), -1);
}

}  // namespace
}  // namespace stickies
