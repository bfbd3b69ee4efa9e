// The surface tracker's decisions (services/surface_tracker/surface_tracker_logic.h)
// on seeded synthetic frames, without LCM or a clock: init sets, templates,
// tracking and its chain, the wait for the fiducial, frames of commands older
// than the templates, re-initialisation requests, re-acquisition on WHITE,
// resume.
#include <gtest/gtest.h>

#include <cmath>

#include "surface_tracker_harness.h"

namespace stickies::surface_tracker::test {
namespace {

using testing::Light;

TEST(SurfaceTrackerLogic, FourConsecutiveInitFramesInitialise) {
  Scene scene;
  Tracker t;
  const auto frames = scene.initFrames(10);
  for (int i = 0; i < 3; ++i) {
    t.frame(frames[i]);
    EXPECT_EQ(t.last().status, kInitWaiting);
    EXPECT_EQ(t.last().templates_id, -1);
  }
  EXPECT_TRUE(t.out.sent.empty());
  t.frame(frames[3]);
  ASSERT_EQ(t.out.sent.size(), 1u);  // the templates, before the answer
  const templates_t& tm = t.out.sent[0];
  EXPECT_EQ(tm.id, 1001);
  EXPECT_EQ(tm.seq, 13);
  EXPECT_FALSE(tm.resume);
  EXPECT_FALSE(tm.reacquired);
  EXPECT_EQ(support::toQuad(tm.projector_rect), scene.rect);  // the rectangle of the ARUCO frame
  const surface_t& s = t.last();
  EXPECT_EQ(s.status, kInitOk);
  EXPECT_EQ(s.seq, 13);
  EXPECT_EQ(s.templates_id, 1001);
  EXPECT_LT(cornerRms(support::toQuad(s.corners), scene.surface), 1.0);
  EXPECT_TRUE(t.logic.initialised());
  // The chain starts at the detected corners, the fiducial drawn onto them.
  EXPECT_EQ(t.logic.chain().surface(), support::toQuad(s.corners));
  EXPECT_EQ(t.logic.chain().fiducialPose(), support::toQuad(s.corners));
  EXPECT_EQ(t.logic.chain().fiducialSeq(), 13);
  EXPECT_EQ(t.logic.status().state, int8_t{tracking_status_t::STATE_TRACKING});
}

TEST(SurfaceTrackerLogic, InitSetsOutOfOrderOrWithGapsRestart) {
  Scene scene;
  Tracker t;
  auto f = scene.initFrames(10);
  t.frame(f[0]);
  t.frame(f[2]);  // BLACK missing
  EXPECT_EQ(t.last().status, kInitWaiting);
  EXPECT_EQ(t.last().detail, "init set incomplete, waiting for WHITE");
  t.frame(f[3]);
  EXPECT_EQ(t.last().status, kInitWaiting);
  // In order but with a gap in the seqs.
  auto g = scene.initFrames(20);
  g[2].seq = 23, g[3].seq = 24;
  for (const auto& x : g) t.frame(x);
  EXPECT_FALSE(t.logic.initialised());
  // A frame that is no init pattern: waiting.
  t.frame(inlineFrame(30, kBlank, scene.render(Light::kOff), -1, scene.rect));
  EXPECT_EQ(t.last().detail, "waiting for init frames");
  EXPECT_TRUE(t.out.sent.empty());
  // Then a good set.
  EXPECT_TRUE(t.init(scene, 40));
}

TEST(SurfaceTrackerLogic, AFailedInitialisationIsAnsweredAndRetried) {
  Scene scene;
  Tracker t;
  auto f = scene.initFrames(10);
  f[2] = inlineFrame(12, kAruco, scene.render(Light::kAllOn), -1, scene.rect);  // no marker
  f[3] = inlineFrame(13, kArucoInv, scene.render(Light::kOff), -1, scene.rect);
  for (const auto& x : f) t.frame(x);
  EXPECT_EQ(t.last().status, kInitFailed);
  EXPECT_FALSE(t.logic.initialised());
  EXPECT_EQ(t.logic.status().init_attempts, 1);
  EXPECT_FALSE(t.logic.status().reason.empty());
  EXPECT_TRUE(t.init(scene, 14));
  EXPECT_EQ(t.logic.status().init_attempts, 0);
}

TEST(SurfaceTrackerLogic, TracksFiducialFramesAndChains) {
  Scene scene;
  Tracker t;
  ASSERT_TRUE(t.init(scene, 10));
  const int64_t id = t.logic.templatesId();
  t.frame(scene.fiducialFrame(14, 13));
  ASSERT_EQ(t.last().status, kTracked) << t.last().detail;
  EXPECT_EQ(t.last().templates_id, id);
  EXPECT_LT(cornerRms(support::toQuad(t.last().corners), scene.surface), 1.0);
  EXPECT_EQ(t.logic.chain().trackedSeq(), 14);
  EXPECT_EQ(t.logic.chain().surface(), support::toQuad(t.last().corners));
  // Frame 15 follows a tracked frame whose fiducial has not come: it waits ...
  const size_t n = t.out.surfaces.size();
  t.frame(scene.fiducialFrame(15, 14), 100);
  EXPECT_TRUE(t.logic.waiting());
  EXPECT_EQ(t.out.surfaces.size(), n);
  // ... for that fiducial, which enters the chain.
  t.fiducial(14, scene.surface, id, 200);
  EXPECT_FALSE(t.logic.waiting());
  ASSERT_EQ(t.out.surfaces.size(), n + 1);
  EXPECT_EQ(t.last().seq, 15);
  EXPECT_EQ(t.last().status, kTracked);
  EXPECT_EQ(t.logic.chain().fiducialSeq(), 14);
}

TEST(SurfaceTrackerLogic, TheFiducialWaitEndsAtItsDeadlineOrWithANewerFrame) {
  Scene scene;
  Tracker t;
  ASSERT_TRUE(t.init(scene, 10));
  t.frame(scene.fiducialFrame(14, 13), 0);
  t.frame(scene.fiducialFrame(15, 14), 1000);
  ASSERT_TRUE(t.logic.waiting());
  t.logic.tick(at(1000 + 999999));
  EXPECT_TRUE(t.logic.waiting());
  t.logic.tick(at(1000 + 1000000));  // 1000 ms
  EXPECT_FALSE(t.logic.waiting());
  EXPECT_EQ(t.last().seq, 15);
  EXPECT_EQ(t.logic.fiducialWaitsTimedOut(), 1);
  // A newer frame ends a wait at once: 16 waits, 17 answers 16 first.
  t.frame(scene.fiducialFrame(16, 15), 2000000);
  ASSERT_TRUE(t.logic.waiting());
  t.frame(scene.fiducialFrame(18, 16), 2000100);  // 17 lost: no wait for 18
  ASSERT_GE(t.out.surfaces.size(), 2u);
  EXPECT_EQ(t.out.surfaces[t.out.surfaces.size() - 2].seq, 16);
  EXPECT_EQ(t.last().seq, 18);
  EXPECT_EQ(t.logic.fiducialWaitsTimedOut(), 1);
}

TEST(SurfaceTrackerLogic, ASupersededFrameIsAnsweredDroppedAfterTheWaitingOne) {
  Scene scene;
  Tracker t;
  ASSERT_TRUE(t.init(scene, 10));
  t.frame(scene.fiducialFrame(14, 13), 0);
  t.frame(scene.fiducialFrame(15, 14), 1000);
  ASSERT_TRUE(t.logic.waiting());  // 15 waits for the fiducial of 14
  const size_t before = t.out.surfaces.size();
  t.logic.onFrameSuperseded(scene.fiducialFrame(16, 15), at(2000));
  // 15 is tracked first (a newer frame ends the wait), then 16 is a drop.
  ASSERT_EQ(t.out.surfaces.size(), before + 2);
  EXPECT_EQ(t.out.surfaces[before].seq, 15);
  EXPECT_EQ(t.out.surfaces[before].status, kTracked) << t.out.surfaces[before].detail;
  EXPECT_EQ(t.last().seq, 16);
  EXPECT_EQ(t.last().status, kDropped);
  EXPECT_FALSE(t.logic.waiting());
  // The chain goes on from 15 with the next frame handed over.
  t.frame(scene.fiducialFrame(17, 16), 3000);
  t.logic.tick(at(3000 + 2000000));
  EXPECT_EQ(t.last().seq, 17);
  EXPECT_EQ(t.last().status, kTracked) << t.last().detail;
}

TEST(SurfaceTrackerLogic, NoWaitWhenWaitFiducialIsZero) {
  Scene scene;
  SurfaceTrackerConfig c = Tracker::config();
  c.wait_fiducial_ms = 0;
  Tracker t(c);
  ASSERT_TRUE(t.init(scene, 10));
  t.frame(scene.fiducialFrame(14, 13));
  t.frame(scene.fiducialFrame(15, 14));
  EXPECT_FALSE(t.logic.waiting());
  EXPECT_EQ(t.last().seq, 15);
}

TEST(SurfaceTrackerLogic, FramesOfCommandsOlderThanTheTemplatesAreSkipped) {
  Scene scene;
  Tracker t;
  ASSERT_TRUE(t.init(scene, 10));  // templates of frame 13
  t.frame(scene.fiducialFrame(14, 12));
  EXPECT_EQ(t.last().status, kSkipped);
  EXPECT_EQ(t.last().detail, "fiducial of a command older than the templates");
  EXPECT_EQ(t.logic.chain().trackedSeq(), -1);  // nothing chained
  t.frame(scene.fiducialFrame(15, -1));  // no command known: tracked
  EXPECT_EQ(t.last().status, kTracked);
  t.frame(inlineFrame(16, kWhite, scene.render(Light::kAllOn), 15, scene.rect));
  EXPECT_EQ(t.last().status, kSkipped);
  EXPECT_EQ(t.last().detail, "not a fiducial frame");
}

TEST(SurfaceTrackerLogic, FiducialsEnterTheChainOnlyNewerFiniteAndOfTheseTemplates) {
  Scene scene;
  Tracker t;
  ASSERT_TRUE(t.init(scene, 10));
  const int64_t id = t.logic.templatesId();
  const Quad start = t.logic.chain().fiducialPose();
  const Quad moved = rectQuad(240, 150, 180, 180);
  t.fiducial(20, moved, id + 1);  // other templates
  EXPECT_EQ(t.logic.chain().fiducialPose(), start);
  Quad nan = moved;
  nan[1].x() = std::nan("");
  t.fiducial(20, nan, id);  // not finite
  EXPECT_EQ(t.logic.chain().fiducialPose(), start);
  t.fiducial(13, moved, id);  // not newer than the initialisation
  EXPECT_EQ(t.logic.chain().fiducialPose(), start);
  t.fiducial(20, moved, id);
  EXPECT_EQ(t.logic.chain().fiducialPose(), moved);
  t.fiducial(19, start, id);  // older
  t.fiducial(20, start, id);  // repeated
  EXPECT_EQ(t.logic.chain().fiducialPose(), moved);
}

TEST(SurfaceTrackerLogic, AFailedFrameKeepsTheChain) {
  Scene scene;
  Tracker t;
  ASSERT_TRUE(t.init(scene, 10));
  t.frame(scene.fiducialFrame(14, 13));
  ASSERT_EQ(t.last().status, kTracked);
  const Quad before = t.logic.chain().surface();
  // The fiducial of 14 reported far outside the camera image: frame 15 fails.
  t.fiducial(14, rectQuad(5000, 5000, 180, 180), t.logic.templatesId());
  t.frame(scene.fiducialFrame(15, 14));
  EXPECT_EQ(t.last().status, kFailed) << t.last().detail;
  EXPECT_EQ(t.last().iterations, 0);
  EXPECT_EQ(t.logic.chain().surface(), before);
  EXPECT_EQ(t.logic.chain().trackedSeq(), 14);
  // Initialised still, until the supervisor asks for a re-initialisation.
  EXPECT_TRUE(t.logic.initialised());
  EXPECT_TRUE(t.logic.takeStatusChange());  // INIT -> TRACKING
  EXPECT_FALSE(t.logic.takeStatusChange());
  t.logic.onMode(initRequest(1, false));
  EXPECT_FALSE(t.logic.initialised());
  t.frame(scene.fiducialFrame(16, 15));
  EXPECT_EQ(t.last().status, kInitWaiting);
  EXPECT_EQ(t.last().templates_id, -1);
  EXPECT_TRUE(t.logic.takeStatusChange());  // TRACKING -> INIT
  EXPECT_EQ(t.logic.status().state, int8_t{tracking_status_t::STATE_INIT});
}

// A lock on something that does not look like the template (here another
// sheet put where this one was) is answered untracked after
// tracking.lock.frames frames, until new templates: the supervisor then
// sees a loss (tracking/lock_check.h). The right sheet is never doubtful.
TEST(SurfaceTrackerLogic, AWrongLockIsAnsweredUntrackedUntilNewTemplates) {
  Scene scene;
  const Scene other(77);
  Tracker t;
  ASSERT_TRUE(t.init(scene, 10));
  for (int64_t seq = 14; seq < 20; ++seq) {
    t.frame(scene.fiducialFrame(seq, seq - 1));
    ASSERT_EQ(t.last().status, kTracked) << "frame " << seq << ": " << t.last().detail;
    t.fiducial(seq, scene.surface, t.logic.templatesId());
  }
  EXPECT_EQ(t.logic.doubtfulLockFrames(), 0);
  EXPECT_GT(t.logic.minLockNcc(), 0.95);
  int64_t first_wrong = -1;
  for (int64_t seq = 20; seq < 30; ++seq) {
    t.frame(other.fiducialFrame(seq, seq - 1));
    const bool wrong = t.last().status == kFailed && t.last().detail.find("wrong lock") != std::string::npos;
    if (wrong && first_wrong < 0) first_wrong = seq;
    if (first_wrong >= 0) {
      EXPECT_TRUE(wrong) << "frame " << seq << ": sticky, got " << t.last().detail;
    }
    t.fiducial(seq, scene.surface, t.logic.templatesId());
  }
  // Within the 3 frames of the rule (one more if ESM fails outright on the first).
  ASSERT_GE(first_wrong, 22);
  EXPECT_LE(first_wrong, 23);
  EXPECT_EQ(t.logic.wrongLocks(), 1);
  // The status says LOST at once, with these templates, so the supervisor
  // need not count untracked frames.
  EXPECT_EQ(t.logic.status().state, int8_t{tracking_status_t::STATE_LOST});
  EXPECT_EQ(t.logic.status().reason, "wrong lock");
  EXPECT_EQ(t.logic.status().templates_id, t.logic.templatesId());
  EXPECT_TRUE(t.logic.takeStatusChange());
  // Even the right sheet again stays untracked: the templates are not trusted.
  t.frame(scene.fiducialFrame(30, 29));
  EXPECT_EQ(t.last().status, kFailed);
  // New templates end it.
  t.logic.onMode(initRequest(1, false));
  ASSERT_TRUE(t.init(scene, 31));
  t.frame(scene.fiducialFrame(35, 34));
  EXPECT_EQ(t.last().status, kTracked) << t.last().detail;
  EXPECT_EQ(t.logic.status().state, int8_t{tracking_status_t::STATE_TRACKING});
}

TEST(SurfaceTrackerLogic, RepeatedAndOlderInitRequestsAreIgnored) {
  Scene scene;
  Tracker t;
  t.logic.onMode(initRequest(5, false));
  ASSERT_TRUE(t.init(scene, 10));
  t.logic.onMode(initRequest(5, false));  // a repeat
  EXPECT_TRUE(t.logic.initialised());
  t.logic.onMode(initRequest(4, false));  // older
  EXPECT_TRUE(t.logic.initialised());
  mode_t track{};
  track.mode = mode_t::MODE_TRACK;
  track.request_id = 9;
  t.logic.onMode(track);  // not an init request
  EXPECT_TRUE(t.logic.initialised());
  t.logic.onMode(initRequest(6, false));
  EXPECT_FALSE(t.logic.initialised());
}

TEST(SurfaceTrackerLogic, ReacquiresTheSheetOnTheFirstWhiteFrame) {
  Scene scene;
  Tracker t;
  ASSERT_TRUE(t.init(scene, 10));
  const int64_t first_id = t.logic.templatesId();
  t.frame(scene.fiducialFrame(14, 13));
  t.logic.onMode(initRequest(1, true));
  Scene moved = scene;
  moved.surface = rectQuad(260, 170, 180, 180);  // the sheet came back 30, 20 px away
  const auto f = moved.initFrames(30);
  t.frame(f[0]);
  ASSERT_EQ(t.out.sent.size(), 2u) << t.last().detail;
  const templates_t& tm = t.out.sent[1];
  EXPECT_TRUE(tm.reacquired);
  EXPECT_EQ(tm.seq, 30);
  EXPECT_EQ(tm.request_id, 1);
  EXPECT_EQ(tm.id, first_id + 1);
  EXPECT_EQ(t.last().status, kInitOk);
  EXPECT_EQ(t.last().detail, "re-acquired");
  EXPECT_LT(cornerRms(support::toQuad(t.last().corners), moved.surface), 2.0);
  EXPECT_TRUE(t.logic.initialised());
  EXPECT_EQ(t.logic.reacquired(), 1);
  // Tracking goes on from the next fiducial frame, from the found corners.
  EXPECT_EQ(t.logic.chain().surface(), support::toQuad(t.last().corners));
  t.frame(moved.fiducialFrame(31, 30));
  EXPECT_EQ(t.last().status, kTracked) << t.last().detail;
}

TEST(SurfaceTrackerLogic, AFailedReacquisitionFallsBackToTheFourFrames) {
  Scene scene;
  Tracker t;
  ASSERT_TRUE(t.init(scene, 10));
  t.logic.onMode(initRequest(1, true));
  // An empty WHITE: nothing found, so the set is collected.
  auto f = scene.initFrames(30);
  f[0] = inlineFrame(30, kWhite, cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)), -2, scene.rect);
  t.frame(f[0]);
  EXPECT_EQ(t.last().status, kInitWaiting);
  EXPECT_EQ(t.logic.reacquireMisses(), 1);
  EXPECT_EQ(t.out.sent.size(), 1u);
  // Found, but its fiducial would be drawn outside the projector (the last
  // trusted fiducial's H_pc puts the sheet beyond 1024 x 768): the four
  // frames, and a full initialisation.
  Tracker u;
  ASSERT_TRUE(u.init(scene, 10));
  u.fiducial(14, scene.surface, u.logic.templatesId(), 0, fiducial_t::TRACKING_OK, rectQuad(900, 600, 320, 320));
  u.logic.onMode(initRequest(1, true));
  for (const auto& x : scene.initFrames(30)) u.frame(x);
  EXPECT_EQ(u.logic.reacquireMisses(), 1);
  EXPECT_EQ(u.last().status, kInitOk);
  EXPECT_EQ(u.last().detail, "");
  ASSERT_EQ(u.out.sent.size(), 2u);
  EXPECT_FALSE(u.out.sent.back().reacquired);
  EXPECT_EQ(u.logic.reacquired(), 0);
}

// Every read of this clock is 10 ms after the one before: each search "takes" 10 ms.
int64_t g_slow_clock_us = 0;
int64_t slowClock() { return g_slow_clock_us += 10000; }

TEST(SurfaceTrackerLogic, AStaleFindIsSearchedAgainInTheNextWhiteFrames) {
  // Real time: a search longer than reacquire_fresh_ms found a pose the
  // sheet has left. It is searched again near that pose in the next WHITE
  // frames (no templates, no full initialisation meanwhile), at most three
  // times; then answered, and the first tracked frame starts where the
  // speed of the finds puts the sheet. The sheet moves 4 px per frame.
  Scene scene;
  SurfaceTrackerConfig c = Tracker::config();
  c.reacquire_fresh_ms = 5;
  RecordingOutput out;
  SurfaceTrackerLogic logic(c, out, 1000, &slowClock);
  for (const frame_t& f : scene.initFrames(10)) logic.onFrame(f, 0, Now{});
  ASSERT_EQ(out.surfaces.back().status, kInitOk);
  logic.onMode(initRequest(1, true));
  auto at = [&](int64_t seq) {
    Scene moved = scene;
    moved.surface = rectQuad(250 + 4.0 * static_cast<double>(seq - 30), 150, 180, 180);
    return moved;
  };
  for (int k = 0; k < 3; ++k) {
    const int64_t w = 30 + 4 * k;
    for (const frame_t& f : at(w).initFrames(w)) logic.onFrame(f, 0, Now{});
    EXPECT_EQ(out.sent.size(), 1u) << "templates after the WHITE frame " << w;
    EXPECT_EQ(logic.staleFinds(), k + 1);
    EXPECT_FALSE(logic.initialised());
  }
  logic.onFrame(at(42).initFrames(42)[0], 0, Now{});
  ASSERT_EQ(out.sent.size(), 2u);
  EXPECT_TRUE(out.sent[1].reacquired);
  EXPECT_EQ(out.surfaces.back().status, kInitOk);
  EXPECT_LT(cornerRms(support::toQuad(out.surfaces.back().corners), at(42).surface), 1.0);
  EXPECT_EQ(logic.reacquired(), 1);
  // Frame 48, the sheet 24 px on, the fiducial drawn where it was found:
  // tracked from the predicted pose.
  testing::SceneSpec spec;
  spec.surface = at(48).surface;
  spec.fiducial = at(42).surface;
  spec.light = Light::kFiducial;
  spec.polarity = Polarity::kF;
  spec.noise_seed = 48;
  logic.onFrame(inlineFrame(48, kF, testing::renderScene(scene.texture, spec), 43,
                            support::toQuad(out.sent[1].projector_rect)), 0, Now{});
  EXPECT_EQ(out.surfaces.back().status, kTracked) << out.surfaces.back().detail;
  EXPECT_LT(cornerRms(support::toQuad(out.surfaces.back().corners), at(48).surface), 1.0);
}

TEST(SurfaceTrackerLogic, AFrameAfterAGapStartsWhereTheSheetsSpeedPutsIt) {
  // A stalled capture: frames 20-33 never come while the sheet moves on at
  // 3 px per frame. Frame 34 starts where the speed tracked before puts the
  // sheet (45 px from the last tracked pose, outside ESM's basin).
  Scene scene;
  SurfaceTrackerConfig c = Tracker::config();
  c.wait_fiducial_ms = 0;
  Tracker t(c);
  ASSERT_TRUE(t.init(scene, 10));
  auto frameAt = [&](int64_t seq) {
    testing::SceneSpec spec;
    spec.surface = rectQuad(230 + 3.0 * static_cast<double>(seq - 14), 150, 180, 180);
    spec.fiducial = scene.surface;  // drawn where it was (the controller holds)
    spec.light = Light::kFiducial;
    spec.polarity = seq % 2 == 0 ? Polarity::kF : Polarity::kNotF;
    spec.noise_seed = static_cast<uint64_t>(seq);
    return std::make_pair(inlineFrame(seq, seq % 2 == 0 ? kF : kNotF, testing::renderScene(scene.texture, spec), 13,
                                      scene.rect), spec.surface);
  };
  for (int64_t seq = 14; seq < 20; ++seq) {
    const auto [f, truth] = frameAt(seq);
    t.frame(f);
    ASSERT_EQ(t.last().status, kTracked) << seq << ": " << t.last().detail;
    EXPECT_LT(cornerRms(support::toQuad(t.last().corners), truth), 1.0) << seq;
  }
  // From the last pose this frame locks 45 px off; the 1.4 px left is the
  // held fiducial, 60 px off the sheet by now, not the start.
  const auto [f, truth] = frameAt(34);
  t.frame(f);
  ASSERT_EQ(t.last().status, kTracked) << t.last().detail;
  EXPECT_LT(cornerRms(support::toQuad(t.last().corners), truth), 2.0);
}

TEST(SurfaceTrackerLogic, NoReacquisitionBeforeAFullInitialisation) {
  Scene scene;
  Tracker t;
  t.logic.onMode(initRequest(1, true));
  ASSERT_TRUE(t.init(scene, 10));
  EXPECT_EQ(t.logic.reacquireMisses(), 0);
  EXPECT_FALSE(t.out.sent.back().reacquired);
}

/// `sent` republished as the resume of a spare: the poses of frame `seq`, both at `at`.
templates_t resumeOf(templates_t sent, const Quad& at, int64_t seq) {
  sent.resume = true;
  sent.resume_seq = seq;
  support::fromQuad(at, sent.resume_surface_corners);
  support::fromQuad(at, sent.resume_fiducial_corners);
  return sent;
}

TEST(SurfaceTrackerLogic, ResumesFromRepublishedTemplates) {
  Scene scene;
  Tracker first;
  ASSERT_TRUE(first.init(scene, 10));
  const templates_t r = resumeOf(first.out.sent[0], scene.surface, 99);
  // Bad poses: refused.
  templates_t bad = r;
  bad.resume_fiducial_corners[0][0] = std::nan("");
  Tracker t;
  t.logic.onTemplates(bad);
  EXPECT_FALSE(t.logic.initialised());
  // Not a resume: ignored.
  templates_t plain = r;
  plain.resume = false;
  t.logic.onTemplates(plain);
  EXPECT_FALSE(t.logic.initialised());
  t.logic.onTemplates(r);
  ASSERT_TRUE(t.logic.initialised());
  EXPECT_EQ(t.logic.templatesId(), r.id);
  EXPECT_EQ(t.logic.chain().fiducialSeq(), 99);
  t.frame(scene.fiducialFrame(100, 99));
  EXPECT_EQ(t.last().status, kTracked) << t.last().detail;
  EXPECT_EQ(t.last().templates_id, r.id);
  // Once initialised, a resume changes nothing.
  templates_t other = r;
  other.id = 5;
  t.logic.onTemplates(other);
  EXPECT_EQ(t.logic.templatesId(), r.id);
}

TEST(SurfaceTrackerLogic, AResumeTheSheetMovedAwayFromIsReacquiredInTheFirstWhiteFrame) {
  // A promoted spare resumes at the poses of the last tracked frame, but
  // the sheet moved on 49 px while the loop was without it (the fiducial is
  // still drawn where it was). Tracking from there must not report the
  // sheet found for long (the lock check: at most tracking.lock.frames
  // frames), and the supervisor's re-acquisition then finds it near the
  // resume pose in the first WHITE frame: no marker frames, one attempt.
  Scene scene;
  Tracker first;
  ASSERT_TRUE(first.init(scene, 10));
  const templates_t r = resumeOf(first.out.sent[0], scene.surface, 99);
  Tracker t;
  t.logic.onTemplates(r);
  ASSERT_TRUE(t.logic.initialised());
  Scene moved = scene;
  moved.surface = rectQuad(275, 170, 180, 180);
  int tracked_far = 0;
  for (int64_t seq = 100; seq < 106; ++seq) {
    testing::SceneSpec spec;
    spec.surface = moved.surface;
    spec.fiducial = scene.surface;
    spec.light = Light::kFiducial;
    spec.polarity = seq % 2 == 0 ? Polarity::kF : Polarity::kNotF;
    spec.noise_seed = static_cast<uint64_t>(seq);
    t.frame(inlineFrame(seq, seq % 2 == 0 ? kF : kNotF, testing::renderScene(scene.texture, spec), 99, scene.rect));
    tracked_far += t.last().status == kTracked &&
                   cornerRms(support::toQuad(t.last().corners), moved.surface) > 2.0;
  }
  EXPECT_LE(tracked_far, Tracker::config().tracking.lock.frames);
  EXPECT_NE(t.last().status, kTracked);
  t.logic.onMode(initRequest(1, true));
  t.frame(moved.initFrames(110)[0]);
  EXPECT_EQ(t.last().status, kInitOk) << t.last().detail;
  EXPECT_EQ(t.last().detail, "re-acquired");
  EXPECT_EQ(t.logic.reacquiredNear(), 1);
  EXPECT_LT(cornerRms(support::toQuad(t.last().corners), moved.surface), 1.0);
}

TEST(SurfaceTrackerConfig, DefaultsPerLoopModeAndBadValuesNameTheKey) {
  EXPECT_EQ(parseSurfaceTrackerConfig(Config::parse("rig:\n  clock: lockstep\n", "s.yaml")).wait_fiducial_ms, 1000);
  EXPECT_EQ(parseSurfaceTrackerConfig(Config::parse("rig:\n  clock: realtime\n", "s.yaml")).wait_fiducial_ms, 2);
  EXPECT_EQ(parseSurfaceTrackerConfig(Config::parse("rig:\n  clock: lockstep\n", "s.yaml")).reacquire_fresh_ms, 0);
  EXPECT_EQ(parseSurfaceTrackerConfig(Config::parse("rig:\n  clock: realtime\n", "s.yaml")).reacquire_fresh_ms, 8);
  try {
    parseSurfaceTrackerConfig(Config::parse("surface_tracker:\n  reacquire_fresh_ms: -1\n", "s.yaml"));
    FAIL() << "accepted a negative reacquire_fresh_ms";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml: surface_tracker.reacquire_fresh_ms"), std::string::npos) << e.what();
  }
  try {
    parseSurfaceTrackerConfig(Config::parse("surface_tracker:\n  reacquire_near_levels: 9\n", "s.yaml"));
    FAIL() << "accepted 9 pyramid levels";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml: surface_tracker.reacquire_near_levels"), std::string::npos)
        << e.what();
  }
  try {
    parseSurfaceTrackerConfig(Config::parse("surface_tracker:\n  wait_fiducial_ms: -1\n", "s.yaml"));
    FAIL() << "accepted a negative wait";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml: surface_tracker.wait_fiducial_ms"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stickies::surface_tracker::test
