// The re-initialisation state machine (common/supervision/reinit_machine.h)
// on scripted frame reports: loop time is seq / 400 Hz, no wall clock.
#include <gtest/gtest.h>

#include "supervision/reinit_machine.h"

namespace stickies::supervision {
namespace {

constexpr double kFps = 400.0;
using Kind = FrameReport::Kind;

class ReinitTest : public ::testing::Test {
 protected:
  ReinitTest() : m_(config(), 1000) {}
  static ReinitConfig config() {
    ReinitConfig c;
    c.lost_after_frames = 8;
    c.attempt_timeout_s = 0.03;  // 12 frames
    c.fail_after_s = 0.5;        // 200 frames
    c.rect = rectQuad(100, 100, 200, 200);
    return c;
  }
  ReinitAction frame(Kind k, bool lost = false, int64_t templates = 7) {
    FrameReport f;
    f.seq = seq_;
    f.time_s = static_cast<double>(seq_) / kFps;
    ++seq_;
    f.kind = k;
    f.detector_lost = lost;
    f.suspect = lost;  // as the driver reports it: LOST is not a good frame
    f.templates_id = templates;
    f.projector_corners = rectQuad(300 + seq_ * 0.01, 200, 150, 150);
    return m_.onFrame(f);
  }
  /// Start-up init answered, then `n` tracked frames.
  void track(int n) {
    frame(Kind::kNeutral);
    m_.onTemplates(7, -1);
    ASSERT_EQ(m_.state(), ReinitState::kTracking);
    for (int i = 0; i < n; ++i) ASSERT_EQ(frame(Kind::kTracked).kind, ReinitAction::Kind::kNone);
  }
  ReinitMachine m_;
  int64_t seq_ = 0;
};

TEST_F(ReinitTest, StartupInitThenTracking) {
  EXPECT_EQ(m_.state(), ReinitState::kInit);
  EXPECT_EQ(m_.attempt(), 0);
  // The start-up init is the projector's own: no request, however long it takes (startup_fail_after_s = 0).
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(frame(Kind::kUntracked).kind, ReinitAction::Kind::kNone);
  m_.onTemplates(7, -1);
  EXPECT_EQ(m_.state(), ReinitState::kTracking);
  EXPECT_EQ(m_.templatesId(), 7);
  EXPECT_EQ(m_.recoveries(), 0);
}

TEST_F(ReinitTest, TakeoverStartsAReacquisitionAttemptWithItsOwnIds) {
  // A taker saw none of the owner's requests: it starts attempt 1 at once,
  // from INIT(0) as from TRACKING, and its answer ends it.
  frame(Kind::kNeutral);
  const ReinitAction a = m_.onTakeover(0.5, "host vision lost");
  ASSERT_EQ(a.kind, ReinitAction::Kind::kRequestInit);
  EXPECT_TRUE(a.reacquire);
  EXPECT_EQ(a.request_id, 1001);
  EXPECT_EQ(m_.attempt(), 1);
  EXPECT_EQ(m_.reason(), "host vision lost");
  m_.onTemplates(9, -1);  // the start-up init's answer no longer ends it
  EXPECT_EQ(m_.state(), ReinitState::kInit);
  m_.onTemplates(9, 1001);
  EXPECT_EQ(m_.state(), ReinitState::kTracking);
  EXPECT_EQ(m_.recoveries(), 1);
}

TEST_F(ReinitTest, UntrackedFramesMakeLostThenInitAtLastGoodQuad) {
  track(20);
  // The tracked fiducial quad is 150 px wide at (300 + seq/100, 200);
  // attempt 1 shows the configured 200 x 200 rectangle centred on the one of
  // lost_after_frames (8) good frames before the loss.
  const double cx = 300 + (seq_ - 7) * 0.01 + 75, cy = 275;
  const Quad last_good = rectQuad(cx - 100, cy - 100, 200, 200);
  for (int i = 0; i < 7; ++i) ASSERT_EQ(frame(Kind::kUntracked).kind, ReinitAction::Kind::kNone);
  // Neutral frames (skipped, dropped) neither count nor reset.
  ASSERT_EQ(frame(Kind::kNeutral).kind, ReinitAction::Kind::kNone);
  const ReinitAction a = frame(Kind::kUntracked);
  ASSERT_EQ(a.kind, ReinitAction::Kind::kRequestInit);
  EXPECT_EQ(m_.state(), ReinitState::kInit);
  EXPECT_EQ(m_.attempt(), 1);
  EXPECT_EQ(a.request_id, 1001);
  EXPECT_LT(cornerRms(a.rect, last_good), 1e-9) << "attempt 1 shows the init frames where the fiducial last was";
  EXPECT_EQ(checkQuad(a.rect), QuadStatus::kOk);
  EXPECT_EQ(m_.losses(), 1);
  EXPECT_NE(m_.reason().find("8 frames untracked"), std::string::npos) << m_.reason();
}

TEST(ReinitRect, MovedRectangleStaysInsideTheProjector) {
  ReinitConfig c;
  c.rect = rectQuad(100, 100, 320, 320);
  c.projector_width = 1024;
  c.projector_height = 768;
  ReinitMachine m(c, 0);
  FrameReport f;
  f.kind = FrameReport::Kind::kTracked;
  m.onFrame(f);
  m.onTemplates(1, -1);
  f.templates_id = 1;
  f.projector_corners = rectQuad(950, 700, 60, 60);  // near the bottom-right corner
  m.onFrame(f);
  const ReinitAction a = m.onUserRequest(1.0, "test");
  const Quad want = rectQuad(1024 - 320, 768 - 320, 320, 320);
  EXPECT_LT(cornerRms(a.rect, want), 1e-9);
}

TEST_F(ReinitTest, SuspectFramesDoNotMoveTheInitRectangle) {
  track(20);
  const double cx = 300 + (seq_ - 7) * 0.01 + 75, cy = 275;
  // Frames the detector doubts drag the fiducial away: they are not "good".
  for (int i = 0; i < 4; ++i) {
    FrameReport f;
    f.seq = seq_;
    f.time_s = seq_++ / kFps;
    f.kind = Kind::kTracked;
    f.suspect = true;
    f.templates_id = 7;
    f.projector_corners = rectQuad(600, 500, 150, 150);
    ASSERT_EQ(m_.onFrame(f).kind, ReinitAction::Kind::kNone);
  }
  const ReinitAction a = frame(Kind::kTracked, /*lost=*/true);
  ASSERT_EQ(a.kind, ReinitAction::Kind::kRequestInit);
  EXPECT_LT(cornerRms(a.rect, rectQuad(cx - 100, cy - 100, 200, 200)), 1e-9);
}

TEST_F(ReinitTest, TrackedFrameResetsTheUntrackedCount) {
  track(5);
  for (int round = 0; round < 10; ++round) {
    for (int i = 0; i < 7; ++i) ASSERT_EQ(frame(Kind::kUntracked).kind, ReinitAction::Kind::kNone);
    ASSERT_EQ(frame(Kind::kTracked).kind, ReinitAction::Kind::kNone);
  }
  EXPECT_EQ(m_.state(), ReinitState::kTracking);
}

TEST_F(ReinitTest, NeutralFramesOnlyIsAStall) {
  track(5);
  // A blank projector: every frame is skipped (neutral). 39 are tolerated, the 40th is a loss.
  for (int i = 0; i < 39; ++i) ASSERT_EQ(frame(Kind::kNeutral).kind, ReinitAction::Kind::kNone);
  const ReinitAction a = frame(Kind::kNeutral);
  EXPECT_EQ(a.kind, ReinitAction::Kind::kRequestInit);
  EXPECT_NE(m_.reason().find("no tracked frame for 40 frames"), std::string::npos) << m_.reason();
}

TEST_F(ReinitTest, DetectorLossIsImmediate) {
  track(5);
  const ReinitAction a = frame(Kind::kTracked, /*lost=*/true);
  EXPECT_EQ(a.kind, ReinitAction::Kind::kRequestInit);
  EXPECT_EQ(m_.reason(), "loss detector");
}

TEST_F(ReinitTest, DetectorLossOfOldTemplatesIsIgnored) {
  track(5);
  EXPECT_EQ(frame(Kind::kTracked, /*lost=*/true, /*templates=*/6).kind, ReinitAction::Kind::kNone);
  EXPECT_EQ(m_.state(), ReinitState::kTracking);
}

TEST_F(ReinitTest, AttemptsAlternateRectanglesAndGetNewIds) {
  track(5);
  ReinitAction a = frame(Kind::kTracked, true);
  const Quad last_good = a.rect;
  std::vector<ReinitAction> requests{a};
  for (int i = 0; i < 60; ++i) {
    a = frame(Kind::kUntracked);
    if (a.kind == ReinitAction::Kind::kRequestInit) requests.push_back(a);
  }
  // 60 frames = 0.15 s at 12 frames per attempt: attempts 2..6.
  ASSERT_EQ(requests.size(), 6u);
  for (size_t k = 0; k < requests.size(); ++k) {
    EXPECT_EQ(requests[k].request_id, 1001 + static_cast<int64_t>(k));
    const Quad& want = k % 2 == 0 ? last_good : config().rect;
    EXPECT_LT(cornerRms(requests[k].rect, want), 1e-9) << "attempt " << k + 1;
  }
  EXPECT_EQ(m_.attempt(), 6);
}

TEST_F(ReinitTest, LateReplyOfAnOldAttemptIsIgnored) {
  track(5);
  frame(Kind::kTracked, true);  // request 1001
  for (int i = 0; i < 12; ++i) frame(Kind::kUntracked);
  ASSERT_EQ(m_.requestId(), 1002);
  m_.onTemplates(8, 1001);  // the answer to attempt 1 comes late
  EXPECT_EQ(m_.state(), ReinitState::kInit);
  EXPECT_EQ(m_.ignoredReplies(), 1);
  m_.onTemplates(9, -1);  // nor does a start-up reply end a requested attempt
  EXPECT_EQ(m_.state(), ReinitState::kInit);
  m_.onTemplates(10, 1002);
  EXPECT_EQ(m_.state(), ReinitState::kTracking);
  EXPECT_EQ(m_.templatesId(), 10);
  EXPECT_EQ(m_.recoveries(), 1);
  // Frames tracked with the new templates keep it tracking.
  for (int i = 0; i < 20; ++i) ASSERT_EQ(frame(Kind::kTracked, false, 10).kind, ReinitAction::Kind::kNone);
}

TEST_F(ReinitTest, RepublishedTemplatesAreNotAReply) {
  track(5);
  m_.onTemplates(7, -1);
  EXPECT_EQ(m_.state(), ReinitState::kTracking);
  EXPECT_EQ(m_.ignoredReplies(), 0);
}

TEST_F(ReinitTest, RepeatedFailureEndsInFailed) {
  track(5);
  frame(Kind::kTracked, true);
  ReinitAction a;
  int frames = 0;
  while (a.kind != ReinitAction::Kind::kFailed && frames < 1000) {
    a = frame(Kind::kUntracked);
    ++frames;
  }
  ASSERT_EQ(a.kind, ReinitAction::Kind::kFailed);
  EXPECT_EQ(frames, 200) << "fail_after_s 0.5 s at 400 Hz";
  EXPECT_EQ(m_.state(), ReinitState::kFailed);
  EXPECT_NE(a.why.find("re-initialisation failed"), std::string::npos) << a.why;
  EXPECT_NE(a.why.find("loss detector"), std::string::npos) << a.why;
  // FAILED is final: no more requests, replies and users are ignored.
  EXPECT_EQ(frame(Kind::kUntracked).kind, ReinitAction::Kind::kNone);
  m_.onTemplates(11, m_.requestId());
  EXPECT_EQ(m_.state(), ReinitState::kFailed);
  EXPECT_EQ(m_.onUserRequest(10.0, "user").kind, ReinitAction::Kind::kNone);
}

TEST_F(ReinitTest, StartupTimeoutWhenConfigured) {
  ReinitConfig c = config();
  c.startup_fail_after_s = 0.1;
  ReinitMachine m(c, 0);
  ReinitAction a;
  for (int i = 0; i < 41 && a.kind == ReinitAction::Kind::kNone; ++i) {
    FrameReport f;
    f.seq = i;
    f.time_s = i / kFps;
    a = m.onFrame(f);
  }
  EXPECT_EQ(a.kind, ReinitAction::Kind::kFailed);
  EXPECT_NE(a.why.find("start-up"), std::string::npos) << a.why;
}

TEST_F(ReinitTest, UserRequestStartsAttemptOne) {
  track(5);
  const ReinitAction a = m_.onUserRequest(1.0, "user");
  ASSERT_EQ(a.kind, ReinitAction::Kind::kRequestInit);
  EXPECT_EQ(m_.attempt(), 1);
  EXPECT_EQ(m_.reason(), "requested by user");
}

// A loss asks for a re-acquisition of the same surface; a user's request
// asks for a new placement, in every attempt it takes; the next loss after
// that answer re-acquires again. reacquire: false turns it off.
TEST_F(ReinitTest, LossesReacquireUserRequestsDoNot) {
  track(10);
  ReinitAction a;
  for (int i = 0; i < 8 && a.kind == ReinitAction::Kind::kNone; ++i) a = frame(Kind::kUntracked);
  ASSERT_EQ(a.kind, ReinitAction::Kind::kRequestInit);
  EXPECT_TRUE(a.reacquire);
  ASSERT_EQ(m_.onTemplates(8, a.request_id).kind, ReinitAction::Kind::kNone);
  ASSERT_EQ(m_.state(), ReinitState::kTracking);
  a = m_.onUserRequest(static_cast<double>(seq_) / kFps, "user");
  ASSERT_EQ(a.kind, ReinitAction::Kind::kRequestInit);
  EXPECT_FALSE(a.reacquire);
  ReinitAction next;
  for (int i = 0; i < 40 && next.kind == ReinitAction::Kind::kNone; ++i) next = frame(Kind::kNeutral, false, 8);
  ASSERT_EQ(next.kind, ReinitAction::Kind::kRequestInit);  // the attempt timed out: attempt 2
  EXPECT_FALSE(next.reacquire);
  m_.onTemplates(9, next.request_id);
  ASSERT_EQ(m_.state(), ReinitState::kTracking);
  for (int i = 0; i < 10; ++i) frame(Kind::kTracked, false, 9);
  a = frame(Kind::kTracked, true, 9);  // the detector says LOST
  ASSERT_EQ(a.kind, ReinitAction::Kind::kRequestInit);
  EXPECT_TRUE(a.reacquire);

  ReinitConfig off = config();
  off.reacquire = false;
  ReinitMachine m(off, 1000);
  EXPECT_FALSE(m.onUserRequest(0.0, "user").reacquire);
  FrameReport f;
  f.seq = 1;
  f.time_s = 1.0 / kFps;
  f.kind = Kind::kTracked;
  f.detector_lost = f.suspect = true;
  f.templates_id = 7;
  m.onTemplates(7, m.requestId());
  EXPECT_FALSE(m.onFrame(f).reacquire);
}

}  // namespace
}  // namespace stickies::supervision
