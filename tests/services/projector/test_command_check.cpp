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
  support::fromQuad(q, c.fiducial_corners);
  support::fromQuad(q, c.goal_corners);
  support::fromQuad(goodQuad(), c.init_rect);
  const auto h = homographyFrom4(unitSquare(), q);
  support::fromMat3(h ? *h : Mat3::Identity(), c.content_h);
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
  support::fromQuad(r, c.init_rect);
  support::fromMat3(Mat3::Identity(), c.content_h);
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
    support::fromQuad(q, c.fiducial_corners);  // content_h still of g: the corners must be refused first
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
  support::fromMat3(Mat3::Identity(), id.content_h);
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
  Quad q = support::toQuad(good.fiducial_corners);
  const Quad rotated{q[1], q[2], q[3], q[0]};
  projector_cmd_t rot = good;
  support::fromMat3(*homographyFrom4(unitSquare(), rotated), rot.content_h);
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


// ---- CommandGate: conditioning, corner speed, request ids, counts ----

namespace gate {

projector_cmd_t at(int64_t seq, const Quad& q) {
  projector_cmd_t c = trackCmd(q);
  c.seq = seq;
  return c;
}

Quad shifted(const Quad& q, double dx, double dy) {
  Quad r = q;
  for (auto& p : r) p += Vec2(dx, dy);
  return r;
}

// Accepts (and applies) or returns why not.
std::string offer(CommandGate& g, const projector_cmd_t& c) {
  std::string why = g.check(c);
  if (why.empty()) g.applied(c);
  return why;
}

}  // namespace gate

TEST(CommandGate, IllConditionedContentHomographyRejected) {
  CommandGate g(kLimits);
  // The perspective quad of trackCmd() and a 4:3 rectangle are well conditioned.
  EXPECT_LT(contentCondition(trackCmd()), 3.0);
  EXPECT_NEAR(contentCondition(trackCmd(rectQuad(0.0, 0.0, 400.0, 300.0))), 4.0 / 3.0, 1e-9);
  // A 400 x 5 px strip (area 2000 px^2, convex, inside): condition 80.
  const Quad strip = rectQuad(300.0, 300.0, 400.0, 5.0);
  EXPECT_NEAR(contentCondition(trackCmd(strip)), 80.0, 1e-6);
  EXPECT_TRUE(Contains(g.check(trackCmd(strip)), "ill-conditioned"));
  // A quad nearly collapsed to a triangle (bottom edge 4 px of a 400 px top).
  const Quad tri{Vec2(300, 300), Vec2(700, 300), Vec2(502, 500), Vec2(498, 500)};
  EXPECT_GT(contentCondition(trackCmd(tri)), kLimits.max_condition);
  EXPECT_TRUE(Contains(g.check(trackCmd(tri)), "ill-conditioned"));
  EXPECT_EQ(g.rejected(Reject::kConditioning), 2);
  EXPECT_EQ(g.rejectedTotal(), 2);
  // Off: 0.
  CommandLimits off = kLimits;
  off.max_condition = 0;
  EXPECT_EQ(checkCommand(trackCmd(strip), off), "");
}

TEST(CommandGate, CornerSpeedLimited) {
  CommandLimits l = kLimits;
  l.max_corner_step_px = 40.0;
  CommandGate g(l);
  const Quad q = goodQuad();
  EXPECT_EQ(gate::offer(g, gate::at(10, q)), "");  // the first TRACK may be anywhere
  EXPECT_EQ(gate::offer(g, gate::at(11, gate::shifted(q, 30.0, 0.0))), "");
  // 50 px in one frame: too fast; the reference stays at the last accepted command.
  EXPECT_TRUE(Contains(g.check(gate::at(12, gate::shifted(q, 80.0, 0.0))), "px per frame"));
  EXPECT_EQ(g.rejected(Reject::kSpeed), 1);
  // The same 50 px over two frames is 25 px per frame.
  EXPECT_EQ(gate::offer(g, gate::at(13, gate::shifted(q, 80.0, 0.0))), "");
  // One corner alone moving 41 px (the quad stays convex).
  Quad one = gate::shifted(q, 80.0, 0.0);
  one[2] += Vec2(41.0, 0.0);
  EXPECT_TRUE(Contains(g.check(gate::at(14, one)), "px per frame"));
  // A seq gap counts at most max_step_frames frames.
  const Quad far = rectQuad(520.0, 223.5, 320.0, 320.0);  // 168.5 px right of q
  projector_cmd_t late = gate::at(1013, far);
  l.max_step_frames = 4;  // 168.5 / 4 = 42 > 40
  CommandGate g4(l);
  EXPECT_EQ(gate::offer(g4, gate::at(10, q)), "");
  EXPECT_TRUE(Contains(g4.check(late), "px per frame"));
  l.max_step_frames = 5;  // 168.5 / 5 = 33.7
  CommandGate g5(l);
  EXPECT_EQ(gate::offer(g5, gate::at(10, q)), "");
  EXPECT_EQ(g5.check(late), "");
  EXPECT_NEAR(g5.maxStepSeen(), 168.5 / 5.0, 1e-9);
}

TEST(CommandGate, JumpsAllowedAfterInitBlankAndForTheCurrentRequest) {
  CommandGate g(kLimits);  // 40 px per frame
  const Quad q = goodQuad(), far = rectQuad(600.0, 300.0, 320.0, 320.0);
  EXPECT_EQ(gate::offer(g, gate::at(10, q)), "");
  EXPECT_NE(g.check(gate::at(11, far)), "");  // 248.5 px in one frame
  // An INIT shown (the projector's own, from a mode_t request): the next TRACK starts afresh.
  g.noteRequest(7);
  EXPECT_EQ(gate::offer(g, initCmd(goodQuad())), "");
  EXPECT_EQ(gate::offer(g, gate::at(12, far)), "");
  // A BLANK (the watchdog, SAFE) likewise.
  EXPECT_NE(g.check(gate::at(13, q)), "");
  projector_cmd_t blank{};
  blank.mode = projector_cmd_t::MODE_BLANK;
  blank.request_id = -1;
  EXPECT_EQ(gate::offer(g, blank), "");
  EXPECT_EQ(gate::offer(g, gate::at(14, q)), "");
  // The controller's first TRACK after re-initialisation carries the current request id.
  projector_cmd_t answer = gate::at(15, far);
  answer.request_id = 7;
  EXPECT_EQ(gate::offer(g, answer), "");
  projector_cmd_t old = gate::at(16, q);
  old.request_id = 6;  // an older request does not open the gate
  EXPECT_TRUE(Contains(g.check(old), "px per frame"));
  // HOLD keeps the reference.
  projector_cmd_t hold{};
  hold.mode = projector_cmd_t::MODE_HOLD;
  hold.seq = 17;
  EXPECT_EQ(gate::offer(g, hold), "");
  EXPECT_TRUE(Contains(g.check(gate::at(17, q)), "px per frame"));
}

TEST(CommandGate, ModeChangesNeedTheCurrentRequestId) {
  CommandGate g(kLimits);
  projector_cmd_t init = initCmd(goodQuad());
  init.request_id = -1;
  EXPECT_TRUE(Contains(g.check(init), "request id"));  // no request seen yet
  g.noteRequest(1000);
  g.noteRequest(999);  // ids only grow
  EXPECT_EQ(g.currentRequest(), 1000);
  init.request_id = 999;
  EXPECT_TRUE(Contains(g.check(init), "request id"));
  init.request_id = 1000;
  EXPECT_EQ(g.check(init), "");
  // TEST is not a mode the projector service shows at all (a board test pattern).
  projector_cmd_t test{};
  test.mode = projector_cmd_t::MODE_TEST;
  test.request_id = 1000;
  EXPECT_TRUE(Contains(g.check(test), "unknown mode"));
  // BLANK is the safe state: always accepted.
  projector_cmd_t blank{};
  blank.mode = projector_cmd_t::MODE_BLANK;
  blank.request_id = 3;
  EXPECT_EQ(g.check(blank), "");
  EXPECT_EQ(g.rejected(Reject::kRequest), 2);
  EXPECT_EQ(g.rejected(Reject::kGeometry), 1);
}

TEST(CommandGate, CountsByReason) {
  CommandGate g(kLimits);
  projector_cmd_t nan = trackCmd();
  nan.fiducial_corners[0][0] = kNaN;
  EXPECT_NE(g.check(nan), "");
  EXPECT_NE(g.check(trackCmd(rectQuad(300.0, 300.0, 400.0, 5.0))), "");
  EXPECT_EQ(gate::offer(g, gate::at(1, goodQuad())), "");
  EXPECT_NE(g.check(gate::at(2, rectQuad(600.0, 300.0, 320.0, 320.0))), "");
  projector_cmd_t init = initCmd(goodQuad());
  EXPECT_NE(g.check(init), "");
  EXPECT_EQ(g.rejected(Reject::kGeometry), 1);
  EXPECT_EQ(g.rejected(Reject::kConditioning), 1);
  EXPECT_EQ(g.rejected(Reject::kSpeed), 1);
  EXPECT_EQ(g.rejected(Reject::kRequest), 1);
  EXPECT_EQ(g.rejectedTotal(), 4);
  EXPECT_STREQ(rejectName(Reject::kSpeed), "speed");
}
}  // namespace
}  // namespace stickies::projector
