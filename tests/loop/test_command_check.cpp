// projector::checkCommand (services/projector/command_check.h): what the
// projector refuses to show, and why.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "command_check.h"
#include "geometry/homography.h"
#include "support/convert.h"

namespace stickies::projector {
namespace {

// "why" contains "what" (no gmock dependency).
::testing::AssertionResult Contains(const std::string& why, const std::string& what) {
  if (why.find(what) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << why << "' does not contain '" << what << "'";
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

const CommandLimits kLimits{};  // 1024 x 768, no margin, 100 px^2

Quad goodQuad() { return rectQuad(351.5, 223.5, 320.0, 320.0); }

projector_cmd_t trackCmd(const Quad& q) {
  projector_cmd_t c{};
  c.seq = 42;
  c.mode = projector_cmd_t::MODE_TRACK;
  c.request_id = -1;
  svc::fromQuad(q, c.fiducial_corners);
  svc::fromQuad(q, c.goal_corners);
  svc::fromQuad(goodQuad(), c.init_rect);
  const auto h = homographyFrom4(unitSquare(), q);
  svc::fromMat3(h ? *h : Mat3::Identity(), c.content_h);
  return c;
}

projector_cmd_t trackCmd() {
  // A perspective quad, not only a rectangle.
  return trackCmd(Quad{Vec2(300.0, 200.0), Vec2(700.0, 230.0), Vec2(680.0, 560.0), Vec2(320.0, 520.0)});
}

projector_cmd_t initCmd(const Quad& r) {
  projector_cmd_t c{};
  c.seq = -2;
  c.mode = projector_cmd_t::MODE_INIT;
  c.request_id = 7;
  svc::fromQuad(r, c.init_rect);
  svc::fromMat3(Mat3::Identity(), c.content_h);
  return c;
}

std::string check(const projector_cmd_t& c) { return checkCommand(c, kLimits); }

TEST(CommandCheck, GoodCommandsAccepted) {
  EXPECT_EQ(check(trackCmd()), "");
  EXPECT_EQ(check(trackCmd(goodQuad())), "");
  EXPECT_EQ(check(initCmd(goodQuad())), "");
  projector_cmd_t blank{};
  blank.mode = projector_cmd_t::MODE_BLANK;
  EXPECT_EQ(check(blank), "");
  projector_cmd_t hold{};
  hold.mode = projector_cmd_t::MODE_HOLD;
  EXPECT_EQ(check(hold), "");
  // Pixel centres: the image spans [0, 1023] x [0, 767].
  EXPECT_EQ(check(trackCmd(rectQuad(0.0, 0.0, 1023.0, 767.0))), "");
  EXPECT_NE(check(trackCmd(rectQuad(0.0, 0.0, 1024.0, 767.0))), "");
}

TEST(CommandCheck, BlankAndHoldIgnoreTheirGeometry) {
  // Neither draws anything, so garbage in the unused fields is not a reason.
  for (int8_t mode : {projector_cmd_t::MODE_BLANK, projector_cmd_t::MODE_HOLD}) {
    projector_cmd_t c{};
    c.mode = mode;
    c.fiducial_corners[0][0] = kNaN;
    c.init_rect[2][1] = kInf;
    c.content_h[0][0] = kNaN;
    EXPECT_EQ(check(c), "") << "mode " << int(mode);
  }
}

TEST(CommandCheck, NonFiniteCornersRejected) {
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int corner = 0; corner < 4; ++corner)
      for (int axis = 0; axis < 2; ++axis) {
        projector_cmd_t c = trackCmd();
        c.fiducial_corners[corner][axis] = bad;
        const std::string why = check(c);
        EXPECT_TRUE(Contains(why, "fiducial corners not finite")) << bad << " at corner " << corner << "/" << axis;
      }
    projector_cmd_t i = initCmd(goodQuad());
    i.init_rect[1][0] = bad;
    EXPECT_TRUE(Contains(check(i), "init rectangle not finite")) << bad;
  }
}

TEST(CommandCheck, DegenerateCornersRejected) {
  // All four corners on one point; a sliver of 10 x 5 px (50 px^2 < 100); collinear.
  const Quad point{Vec2(500, 400), Vec2(500, 400), Vec2(500, 400), Vec2(500, 400)};
  const Quad sliver = rectQuad(500.0, 400.0, 10.0, 5.0);
  const Quad line{Vec2(100, 100), Vec2(200, 200), Vec2(300, 300), Vec2(400, 400)};
  for (const Quad& q : {point, sliver, line}) {
    const std::string why = check(trackCmd(q));
    EXPECT_TRUE(Contains(why, "fiducial corners degenerate")) << q[0].transpose() << " .. " << q[2].transpose();
  }
  EXPECT_TRUE(Contains(check(initCmd(sliver)), "init rectangle degenerate"));
}

TEST(CommandCheck, NonConvexRejected) {
  const Quad g = goodQuad();
  // Bow tie (TR and BR swapped) and a dart (one corner pushed inside).
  const Quad bowtie{g[0], g[2], g[1], g[3]};
  Quad dart = g;
  dart[2] = Vec2(420.0, 300.0);
  for (const Quad& q : {bowtie, dart}) {
    projector_cmd_t c = trackCmd(g);
    svc::fromQuad(q, c.fiducial_corners);  // content_h still of g: the corners must be refused first
    const std::string why = check(c);
    EXPECT_TRUE(Contains(why, "fiducial corners degenerate"))
        << q[0].transpose() << " | " << q[1].transpose() << " | " << q[2].transpose() << " | " << q[3].transpose();
  }
  EXPECT_TRUE(Contains(check(initCmd(bowtie)), "init rectangle degenerate"));
}

// The corner order is TL, TR, BR, BL (clockwise in image coordinates,
// common/geometry/quad.h). A counter-clockwise quad, with the content
// homography that agrees with it, would show the sticky mirrored.
TEST(CommandCheck, WrongOrderRejected) {
  const Quad g = goodQuad();
  const Quad ccw{g[0], g[3], g[2], g[1]};  // TL, BL, BR, TR: mirrored about the diagonal
  EXPECT_TRUE(Contains(check(trackCmd(ccw)), "fiducial corners in the wrong order"));
  EXPECT_TRUE(Contains(check(initCmd(ccw)), "init rectangle in the wrong order"));
}

TEST(CommandCheck, OutsideTheImageRejected) {
  const Quad shifts[] = {rectQuad(-1.0, 100.0, 200.0, 200.0), rectQuad(900.0, 100.0, 200.0, 200.0),
                         rectQuad(100.0, -0.5, 200.0, 200.0), rectQuad(100.0, 600.0, 200.0, 200.0),
                         rectQuad(-5000.0, -5000.0, 20000.0, 20000.0)};
  for (const Quad& q : shifts) {
    const std::string why = check(trackCmd(q));
    EXPECT_TRUE(Contains(why, "fiducial corners outside the projector image")) << q[0].transpose();
  }
  EXPECT_TRUE(Contains(check(initCmd(rectQuad(900.0, 100.0, 200.0, 200.0))), "init rectangle outside"));
  // The margin allows a little.
  CommandLimits wide = kLimits;
  wide.margin_px = 10.0;
  EXPECT_EQ(checkCommand(trackCmd(rectQuad(-5.0, 100.0, 200.0, 200.0)), wide), "");
  // Other projector sizes.
  CommandLimits small = kLimits;
  small.width_px = 640;
  small.height_px = 480;
  EXPECT_TRUE(Contains(checkCommand(trackCmd(goodQuad()), small), "outside"));
}

TEST(CommandCheck, ContentHomographyNotFiniteOrSingularRejected) {
  projector_cmd_t zero = trackCmd();
  for (auto& r : zero.content_h)
    for (double& v : r) v = 0.0;
  EXPECT_EQ(check(zero), "content homography not finite or singular");

  projector_cmd_t rank2 = trackCmd();
  for (int c = 0; c < 3; ++c) rank2.content_h[2][c] = rank2.content_h[0][c] * 2.0;
  EXPECT_EQ(check(rank2), "content homography not finite or singular");

  for (double bad : {kNaN, kInf}) {
    projector_cmd_t c = trackCmd();
    c.content_h[1][2] = bad;
    EXPECT_EQ(check(c), "content homography not finite or singular") << bad;
  }
}

TEST(CommandCheck, ContentHomographyDisagreeingWithTheCornersRejected) {
  // Identity: the content would be a 1 px square at the origin.
  projector_cmd_t id = trackCmd();
  svc::fromMat3(Mat3::Identity(), id.content_h);
  EXPECT_EQ(check(id), "content homography disagrees with the corners");

  // One corner moved by 1 px (the tolerance is 0.5 px) ...
  const projector_cmd_t good = trackCmd();
  for (int corner = 0; corner < 4; ++corner) {
    projector_cmd_t c = good;
    c.fiducial_corners[corner][0] += 1.0;
    EXPECT_EQ(check(c), "content homography disagrees with the corners") << "corner " << corner;
  }
  // ... but 0.1 px is rounding.
  projector_cmd_t close = good;
  close.fiducial_corners[2][1] += 0.1;
  EXPECT_EQ(check(close), "");

  // The homography of the corners in another order (rotated content).
  Quad q = svc::toQuad(good.fiducial_corners);
  const Quad rotated{q[1], q[2], q[3], q[0]};
  projector_cmd_t rot = good;
  svc::fromMat3(*homographyFrom4(unitSquare(), rotated), rot.content_h);
  EXPECT_EQ(check(rot), "content homography disagrees with the corners");

  // A scaled homography is the same projective map: accepted.
  projector_cmd_t scaled = good;
  for (auto& r : scaled.content_h)
    for (double& v : r) v *= -3.0;
  EXPECT_EQ(check(scaled), "");
}

TEST(CommandCheck, UnknownModeRejected) {
  for (int8_t mode : {int8_t{5}, int8_t{7}, int8_t{-1}, int8_t{127}}) {
    projector_cmd_t c = trackCmd();
    c.mode = mode;
    EXPECT_EQ(check(c), "unknown mode " + std::to_string(mode));
  }
}

}  // namespace
}  // namespace stickies::projector
