// rig::ProjectorTimeline (common/rig/projector_timeline.h): the lock-step
// gate, when commands take effect, HOLD, duplicates, time-outs, late
// commands, and the pattern shown at an exposure; rig::ShownAlignment
// (common/rig/shown_alignment.h): the true alignment over every binary frame.
#include <gtest/gtest.h>

#include <cmath>

#include "rig/projector_timeline.h"
#include "rig/scene.h"
#include "rig/shown_alignment.h"

namespace stickies::rig {
namespace {

// The patterns by value (frame_t::PATTERN_*; services/support/convert.h asserts they are equal).
constexpr FramePattern kF = FramePattern::kF, kNotF = FramePattern::kNotF, kWhite = FramePattern::kWhite,
                       kBlack = FramePattern::kBlack, kAruco = FramePattern::kAruco,
                       kArucoInv = FramePattern::kArucoInv, kBlankPattern = FramePattern::kBlank;

Quad square(double x, double y, double s = 100.0) {
  return {Vec2(x, y), Vec2(x + s, y), Vec2(x + s, y + s), Vec2(x, y + s)};
}

ProjectorCommand track(int64_t seq, double x = 100.0) {
  ProjectorCommand c;
  c.seq = seq;
  c.mode = ProjectorMode::kTrack;
  c.fiducial = square(x, 200.0);
  return c;
}

ProjectorCommand hold(int64_t seq) {
  ProjectorCommand c;
  c.seq = seq;
  c.hold = true;
  c.mode = ProjectorMode::kTrack;  // ignored: HOLD changes nothing
  c.fiducial = square(999.0, 999.0);
  return c;
}

ProjectorCommand init(int64_t seq, const Quad& rect) {
  ProjectorCommand c;
  c.seq = seq;
  c.mode = ProjectorMode::kInit;
  c.init_rect = rect;
  return c;
}

// ---- the gate ----------------------------------------------------------

// ready(t) <=> every seq s >= 0 with s + latency <= t has arrived. For each
// latency, commands arrive one at a time in order and the gate is probed
// against a brute-force evaluation of that definition.
class TimelineGate : public ::testing::TestWithParam<double> {};

TEST_P(TimelineGate, ReadyExactlyWhenEveryDueSeqArrived) {
  const double latency = GetParam();
  ProjectorTimeline tl(latency);
  int64_t arrived_up_to = -1;  // seqs 0..arrived_up_to have arrived
  auto expected = [&](int64_t t) {
    for (int64_t s = 0; static_cast<double>(s) + latency <= static_cast<double>(t); ++s)
      if (s > arrived_up_to) return false;
    return true;
  };
  for (int64_t t = 0; t < 40; ++t) {
    // Before anything new arrives, probe t.
    EXPECT_EQ(tl.ready(t), expected(t)) << "latency " << latency << ", frame " << t << ", arrived up to "
                                        << arrived_up_to;
    // The pipeline answers frame t - 1 (so at most seq t - 1 exists before frame t is rendered).
    if (t >= 1) {
      ASSERT_TRUE(tl.addLockstep(hold(t - 1)));
      arrived_up_to = t - 1;
    }
    EXPECT_EQ(tl.ready(t), expected(t)) << "latency " << latency << ", frame " << t;
    // In the loop frame t is then always renderable for latency >= 1.
    EXPECT_TRUE(tl.ready(t)) << "latency " << latency << ", frame " << t;
  }
}

TEST_P(TimelineGate, DueSeqIsTheLastSeqWhoseEffectPrecedesTheFrame) {
  const double latency = GetParam();
  ProjectorTimeline tl(latency);
  for (int64_t t = 0; t < 20; ++t) {
    const int64_t due = tl.dueSeq(t);
    EXPECT_LE(static_cast<double>(due) + latency, static_cast<double>(t));
    EXPECT_GT(static_cast<double>(due + 1) + latency, static_cast<double>(t));
  }
  // The documented examples.
  if (latency == 1.0) {
    EXPECT_EQ(tl.dueSeq(10), 9);
  }
  if (latency == 1.5) {
    EXPECT_EQ(tl.dueSeq(10), 8);
  }
  if (latency == 2.0) {
    EXPECT_EQ(tl.dueSeq(10), 8);
  }
}

TEST_P(TimelineGate, OutOfOrderArrivalsOpenTheGateOnlyWhenTheHoleIsFilled) {
  const double latency = GetParam();
  ProjectorTimeline tl(latency);
  const int64_t t = 10;
  const int64_t due = tl.dueSeq(t);
  ASSERT_GE(due, 3);
  for (int64_t s = 0; s <= due; ++s)
    if (s != 3) tl.addLockstep(hold(s));
  EXPECT_FALSE(tl.ready(t)) << "seq 3 is missing";
  EXPECT_FALSE(tl.ready(t)) << "asking twice changes nothing";
  tl.addLockstep(track(3));
  EXPECT_TRUE(tl.ready(t));
  EXPECT_FALSE(tl.ready(t + 1)) << "seq " << due + 1 << " is due at " << t + 1 << " and has not arrived";
}

INSTANTIATE_TEST_SUITE_P(Latencies, TimelineGate, ::testing::Values(1.0, 1.5, 2.0),
                         [](const ::testing::TestParamInfo<double>& i) {
                           return "latency_" + std::to_string(static_cast<int>(std::lround(i.param * 10)));
                         });

TEST(ProjectorTimeline, NothingIsDueBeforeTheLatency) {
  ProjectorTimeline tl(1.5);
  EXPECT_TRUE(tl.ready(0));
  EXPECT_TRUE(tl.ready(1));  // seq 0 takes effect at 1.5
  EXPECT_FALSE(tl.ready(2));
  EXPECT_EQ(tl.dueSeq(0), -2);
  EXPECT_EQ(tl.dueSeq(1), -1);
}

TEST(ProjectorTimeline, RejectsNegativeOrNonFiniteLatency) {
  for (double bad : {-1.0, std::nan(""), HUGE_VAL})
    EXPECT_THROW(ProjectorTimeline{bad}, std::invalid_argument) << bad;
}

// ---- when commands take effect -----------------------------------------

TEST(ProjectorTimeline, CommandTakesEffectAtSeqPlusLatency) {
  for (double latency : {1.0, 1.5, 2.0}) {
    ProjectorTimeline tl(latency);
    tl.addLockstep(track(5, 300.0));
    const int64_t first = static_cast<int64_t>(std::ceil(5.0 + latency));
    for (int64_t t = 0; t < first; ++t) EXPECT_EQ(tl.at(t).cmd_seq, -1) << "latency " << latency << " frame " << t;
    const ShownState& s = tl.at(first);
    EXPECT_EQ(s.cmd_seq, 5) << "latency " << latency;
    EXPECT_EQ(s.mode, ProjectorMode::kTrack);
    EXPECT_DOUBLE_EQ(s.fiducial[0].x(), 300.0);
  }
}

TEST(ProjectorTimeline, CommandsAppliedInOrderOfEffectWhateverTheArrivalOrder) {
  ProjectorTimeline tl(1.5);
  // Arrive out of order; all due by frame 6 (effects 1.5 .. 5.5).
  tl.addLockstep(track(2, 120.0));
  tl.addLockstep(track(0, 100.0));
  tl.addLockstep(track(4, 140.0));
  tl.addLockstep(track(1, 110.0));
  tl.addLockstep(track(3, 130.0));
  EXPECT_EQ(tl.at(1).cmd_seq, -1);
  EXPECT_EQ(tl.at(2).cmd_seq, 0);  // 1.5 <= 2
  EXPECT_EQ(tl.at(3).cmd_seq, 1);
  EXPECT_EQ(tl.at(4).cmd_seq, 2);
  EXPECT_EQ(tl.at(5).cmd_seq, 3);
  const ShownState& s = tl.at(6);
  EXPECT_EQ(s.cmd_seq, 4);
  EXPECT_DOUBLE_EQ(s.fiducial[0].x(), 140.0);
}

// The projector service forwards a TRACK, then its own INIT (a re-init
// request came in between). The TRACK is due 1.5 frames after its seq, the
// INIT at the next frame: the device still applies them in the order it got
// them, so the init frames are shown, not the TRACK's content over them.
TEST(ProjectorTimeline, TheProjectorsOwnCommandIsNotOvertakenByAnEarlierTrack) {
  ProjectorTimeline tl(1.5);
  tl.add(track(10, 100.0), 11.5);
  tl.add(init(device::kLocalSeq, square(300.0, 200.0, 300.0)), 11.0);
  tl.add(track(11, 110.0), 12.5);  // arrived after the INIT: ordered by its effect, after the INIT
  const ShownState& a = tl.at(12);
  EXPECT_EQ(a.mode, ProjectorMode::kInit);
  EXPECT_EQ(patternAt(a, 12), kWhite);
  // The later TRACK comes into effect at 12.5 on the timeline; the projector
  // service holds such TRACKs during INIT, this one shows the order only.
  EXPECT_EQ(tl.at(13).mode, ProjectorMode::kTrack);
}

TEST(ProjectorTimeline, SkippedFramesApplyEveryDueCommandLatestWins) {
  ProjectorTimeline tl(1.0);
  for (int64_t s = 0; s < 5; ++s) tl.addLockstep(track(s, 100.0 + s));
  const ShownState& st = tl.at(10);
  EXPECT_EQ(st.cmd_seq, 4);
  EXPECT_DOUBLE_EQ(st.fiducial[0].x(), 104.0);
}

TEST(ProjectorTimeline, HoldCountsAsArrivedButChangesNothing) {
  ProjectorTimeline tl(1.5);
  tl.addLockstep(track(0, 100.0));
  tl.addLockstep(hold(1));
  tl.addLockstep(hold(2));
  EXPECT_TRUE(tl.ready(4));  // seqs 0..2 due at 4 (2 + 1.5 <= 4)
  EXPECT_EQ(tl.received(), 3);
  const ShownState& s = tl.at(4);
  EXPECT_EQ(s.cmd_seq, 0) << "a HOLD does not become the command in effect";
  EXPECT_EQ(s.mode, ProjectorMode::kTrack);
  EXPECT_DOUBLE_EQ(s.fiducial[0].x(), 100.0) << "the HOLD's corners are ignored";
  EXPECT_EQ(s.mode_since, 4) << "first frame shown in TRACK";
}

TEST(ProjectorTimeline, DuplicatesIgnored) {
  ProjectorTimeline tl(1.5);
  EXPECT_TRUE(tl.addLockstep(track(0, 100.0)));
  EXPECT_FALSE(tl.addLockstep(track(0, 500.0))) << "second copy of seq 0";
  EXPECT_FALSE(tl.addLockstep(hold(0)));
  EXPECT_EQ(tl.received(), 1);
  EXPECT_DOUBLE_EQ(tl.at(3).fiducial[0].x(), 100.0);
  // Still ignored after it was applied.
  EXPECT_FALSE(tl.addLockstep(track(0, 500.0)));
  EXPECT_DOUBLE_EQ(tl.at(4).fiducial[0].x(), 100.0);
}

TEST(ProjectorTimeline, StartUpStateAppliesAtOnceAndIsNotASeq) {
  ProjectorTimeline tl(1.5);
  const Quad rect = square(350.0, 220.0, 320.0);
  ProjectorCommand c = init(-1, rect);
  EXPECT_TRUE(tl.add(c, -1e18));
  EXPECT_TRUE(tl.add(c, -1e18)) << "seq -1 is not a camera frame: repeats are not duplicates";
  const ShownState& s = tl.at(0);
  EXPECT_EQ(s.mode, ProjectorMode::kInit);
  EXPECT_EQ(s.cmd_seq, -1);
  EXPECT_DOUBLE_EQ(s.init_rect[0].x(), 350.0);
  EXPECT_FALSE(tl.ready(2)) << "the start-up state does not answer seq 0";
}

TEST(ProjectorTimeline, MarkTimedOutCountsTheMissingAndOpensTheGate) {
  ProjectorTimeline tl(1.5);
  // Seqs 0..7 are due at frame 9 (7 + 1.5 <= 9 < 8 + 1.5). 2 and 5 never arrive.
  for (int64_t s = 0; s <= 7; ++s)
    if (s != 2 && s != 5) tl.addLockstep(hold(s));
  EXPECT_FALSE(tl.ready(9));
  EXPECT_EQ(tl.markTimedOut(9), 2);
  EXPECT_EQ(tl.timedOut(), 2);
  EXPECT_TRUE(tl.ready(9));
  // Nothing more is missing for frame 9; a second call finds nothing.
  EXPECT_EQ(tl.markTimedOut(9), 0);
  EXPECT_EQ(tl.timedOut(), 2);
  // Frame 10 needs seq 8, which is missing.
  EXPECT_FALSE(tl.ready(10));
  EXPECT_EQ(tl.markTimedOut(10), 1);
  EXPECT_EQ(tl.timedOut(), 3);
  EXPECT_TRUE(tl.ready(10));
  // Frame 11 needs seq 9.
  EXPECT_FALSE(tl.ready(11));
  tl.addLockstep(hold(9));
  EXPECT_TRUE(tl.ready(11)) << "seq 9 arrived";
  EXPECT_EQ(tl.timedOut(), 3);
}

TEST(ProjectorTimeline, LateCommandAfterTimeOutIsStillAppliedOnce) {
  ProjectorTimeline tl(1.5);
  tl.addLockstep(track(0, 100.0));
  tl.addLockstep(hold(1));
  // seq 2 is due at frame 4 (3.5) and has not come.
  EXPECT_FALSE(tl.ready(4));
  EXPECT_EQ(tl.markTimedOut(4), 1);
  EXPECT_EQ(tl.at(4).cmd_seq, 0);
  // It arrives late: shown at the next exposure, never twice.
  EXPECT_TRUE(tl.addLockstep(track(2, 220.0)));
  EXPECT_FALSE(tl.addLockstep(track(2, 220.0)));
  const ShownState& s = tl.at(5);
  EXPECT_EQ(s.cmd_seq, 2);
  EXPECT_DOUBLE_EQ(s.fiducial[0].x(), 220.0);
  EXPECT_EQ(tl.timedOut(), 1) << "a late arrival does not undo the time-out count";
}

// The header: "The state during exposure t is the latest command with
// effective <= t". A command that timed out and arrives after a newer one was
// already shown must not bring the older state back.
TEST(ProjectorTimeline, LateCommandDoesNotReplaceANewerOneAlreadyShown) {
  ProjectorTimeline tl(1.5);
  for (int64_t s = 0; s <= 4; ++s) tl.addLockstep(track(s, 100.0 + s));
  EXPECT_FALSE(tl.ready(7));  // seq 5 (effect 6.5) missing
  EXPECT_EQ(tl.markTimedOut(7), 1);
  EXPECT_EQ(tl.at(7).cmd_seq, 4);
  tl.addLockstep(track(6, 106.0));  // effect 7.5
  ASSERT_TRUE(tl.ready(8));
  EXPECT_EQ(tl.at(8).cmd_seq, 6);
  tl.addLockstep(track(5, 105.0));  // the late one (effect 6.5, older than what is shown)
  const ShownState& s = tl.at(9);
  EXPECT_EQ(s.cmd_seq, 6) << "the late seq 5 replaced the newer seq 6 already on screen";
  EXPECT_DOUBLE_EQ(s.fiducial[0].x(), 106.0);
}

// ---- patterns ---------------------------------------------------------

TEST(ProjectorTimeline, TrackAlternatesFAndNotFByFrameParity) {
  ShownState s;
  s.mode = ProjectorMode::kTrack;
  for (int64_t since : {0, 3}) {
    s.mode_since = since;
    for (int64_t t = 4; t < 12; ++t)
      EXPECT_EQ(patternAt(s, t), t % 2 == 0 ? kF : kNotF)
          << "frame " << t << ", mode since " << since << ": parity of the frame, not of the mode";
  }
}

TEST(ProjectorTimeline, InitCyclesFromModeSince) {
  ShownState s;
  s.mode = ProjectorMode::kInit;
  const FramePattern cycle[4] = {kWhite, kBlack, kAruco, kArucoInv};
  for (int64_t since : {0, 5, 7}) {
    s.mode_since = since;
    for (int64_t t = since; t < since + 9; ++t)
      EXPECT_EQ(patternAt(s, t), cycle[(t - since) % 4]) << "frame " << t << ", since " << since;
  }
}

TEST(ProjectorTimeline, BlankShowsBlank) {
  ShownState s;
  s.mode = ProjectorMode::kBlank;
  for (int64_t t = 0; t < 4; ++t) EXPECT_EQ(patternAt(s, t), kBlankPattern);
}

TEST(ProjectorTimeline, ModeSinceIsTheFirstFrameShownInTheMode) {
  ProjectorTimeline tl(1.5);
  tl.add(init(-1, square(350.0, 220.0, 320.0)), -1e18);
  EXPECT_EQ(tl.at(0).mode_since, 0);
  EXPECT_EQ(patternAt(tl.at(0), 0), kWhite);
  tl.addLockstep(hold(0));
  tl.addLockstep(hold(1));
  EXPECT_EQ(patternAt(tl.at(1), 1), kBlack);
  EXPECT_EQ(patternAt(tl.at(2), 2), kAruco);
  EXPECT_EQ(patternAt(tl.at(3), 3), kArucoInv);
  tl.addLockstep(track(2));  // effect 3.5
  const ShownState& s = tl.at(4);
  EXPECT_EQ(s.mode, ProjectorMode::kTrack);
  EXPECT_EQ(s.mode_since, 4);
  EXPECT_EQ(patternAt(s, 4), kF);
  tl.addLockstep(track(3));  // same mode: mode_since stays
  EXPECT_EQ(tl.at(5).mode_since, 4);
  EXPECT_EQ(patternAt(tl.at(5), 5), kNotF);
  // Back to INIT at 7 (seq 5, effect 6.5): the cycle restarts with WHITE there.
  tl.addLockstep(hold(4));
  tl.addLockstep(init(5, square(300.0, 200.0, 300.0)));
  EXPECT_EQ(tl.at(6).mode, ProjectorMode::kTrack);
  const ShownState& i = tl.at(7);
  EXPECT_EQ(i.mode, ProjectorMode::kInit);
  EXPECT_EQ(i.mode_since, 7);
  EXPECT_DOUBLE_EQ(i.init_rect[0].x(), 300.0);
  EXPECT_EQ(patternAt(i, 7), kWhite);
  EXPECT_EQ(patternAt(tl.at(8), 8), kBlack);
}

TEST(ProjectorTimeline, TrackKeepsTheInitRectAndInitKeepsTheFiducial) {
  ProjectorTimeline tl(1.0);
  tl.addLockstep(init(0, square(300.0, 200.0, 300.0)));
  tl.addLockstep(track(1, 123.0));
  const ShownState& s = tl.at(2);
  EXPECT_EQ(s.mode, ProjectorMode::kTrack);
  EXPECT_DOUBLE_EQ(s.init_rect[0].x(), 300.0);
  tl.addLockstep(init(2, square(310.0, 200.0, 300.0)));
  const ShownState& i = tl.at(3);
  EXPECT_DOUBLE_EQ(i.fiducial[0].x(), 123.0);
  EXPECT_DOUBLE_EQ(i.init_rect[0].x(), 310.0);
}

// ---- between exposures: binary frames ----------------------------------

TEST(ProjectorTimeline, BinaryFramesSeeTheCommandFromItsEffectOn) {
  ProjectorTimeline tl(1.5);
  tl.addLockstep(track(0, 100.0));  // effect 1.5
  tl.addLockstep(init(1, square(300.0, 200.0, 300.0)));  // effect 2.5
  EXPECT_EQ(tl.atTime(1.0).cmd_seq, -1);
  EXPECT_EQ(tl.atTime(1.0 + 2.0 / 6.0).cmd_seq, -1);
  EXPECT_EQ(tl.atTime(1.5).cmd_seq, 0);
  EXPECT_EQ(tl.at(2).cmd_seq, 0);
  EXPECT_EQ(tl.atTime(2.0 + 2.0 / 6.0).cmd_seq, 0);
  const ShownState& i = tl.atTime(2.5);
  EXPECT_EQ(i.cmd_seq, 1);
  EXPECT_EQ(i.mode_since, 3) << "the first exposure in INIT, as without the binary frames";
  EXPECT_EQ(patternAt(tl.at(3), 3), kWhite);
}

/// The rig's order per camera frame t: the binary frames since exposure
/// t - 1, then exposure t (its alignment), then the pipeline's command for
/// t, exact at t's exposure (fiducial = the projector pixels that light the
/// true surface corners then). `exposure[t]` is the alignment at exposure t.
struct Loop {
  Scene scene;
  ProjectorTimeline tl{1.5};
  ShownAlignment shown{6, 400.0, 0.0};
  std::vector<ShownInterval> ended;
  std::vector<double> exposure;
  std::vector<std::vector<double>> binary;  // binary[t]: e at t + k / 6

  explicit Loop(Trajectory motion)
      : scene(TexturedPlane(cv::Mat(640, 800, CV_32FC1, cv::Scalar(1.0)), 200.0),
              RigidTransform{Mat3::Identity(), Vec3(0, 0, 600)}, defaultCamera(), defaultProjector(),
              std::move(motion)) {}

  void run(int64_t frames) {
    for (int64_t t = 0; t < frames; ++t) {
      if (t > 0) {
        shown.measure(t - 1, scene, tl, nullptr, ended);
        binary.push_back(shown.binaryErrors());
      }
      const FrameGeometry g = scene.at(static_cast<double>(t) / 400.0);
      exposure.push_back(trueAlignmentPx(g, tl.at(t), nullptr));
      ProjectorCommand c = track(t);
      c.fiducial = *cameraToProjector(g, g.surface_cam);
      tl.addLockstep(c);
    }
  }
};

TEST(ShownAlignment, StaticSheetPerfectCommandIsZeroAtEveryBinaryFrame) {
  Loop l(Trajectory::still());
  l.run(40);
  // The start-up state (BLANK) until 1.5: binary frames 0 .. 8 of the display.
  ASSERT_FALSE(l.ended.empty());
  EXPECT_EQ(l.ended[0].cmd_seq, -1);
  EXPECT_EQ(l.ended[0].binary_frames, 9);
  EXPECT_EQ(l.ended[0].rms_px, -1.0) << "nothing shown in TRACK";
  for (int64_t t = 2; t < 39; ++t)
    for (double e : l.binary[static_cast<size_t>(t)]) {
      // Two homographies there and back: 1e-6 px (FiducialAtSurfaceCornersHasTruthAtSurfaceCorners).
      EXPECT_GE(e, 0.0) << "frame " << t;
      EXPECT_LT(e, 1e-6) << "frame " << t;
    }
  // Every command after it: shown 6 binary frames, from seq + 1.5 to seq + 2.5; the last ended at 38.5 is seq 36.
  ASSERT_EQ(l.ended.size(), 38u);
  for (size_t i = 1; i < l.ended.size(); ++i) {
    EXPECT_EQ(l.ended[i].cmd_seq, static_cast<int64_t>(i) - 1);
    EXPECT_EQ(l.ended[i].binary_frames, 6);
    EXPECT_LT(l.ended[i].rms_px, 1e-6);
    EXPECT_LT(l.ended[i].max_px, 1e-6);
  }
}

// The sheet slides in its own plane at a constant 200 mm/s (0.5 mm per
// camera frame), so the plane, and with it where a projector pixel lands,
// does not change: the fiducial of command s stays at the true surface
// corners of exposure s while the surface moves on. To first order the
// error after a lag of d frames is d * e1, e1 the corners' RMS motion per
// frame. Command s is shown at binary frames s + 1.5 + k / 6, k = 0..5:
//   at the exposure (s + 2):     2 e1
//   as shown (RMS over k):       e1 sqrt(mean_k (1.5 + k/6)^2) = e1 sqrt(811 / 216) = 1.93769 e1
//   as shown (max, k = 5):       (2.5 - 1/6) e1 = 2.33333 e1
// Tolerance 0.5 %: the camera (toed in by 9.5 deg) sees the motion through
// a homography, whose change of scale over the ~1.5 mm of a lag is far
// below that (measured: at most 0.018 % off the three first-order values;
// e1 0.594..0.600 px, e.g. seq 30: exposure 1.194, shown 1.157, max 1.393 px).
TEST(ShownAlignment, SheetAtConstantVelocityGivesTheLagOfEachBinaryFrame) {
  Loop l(Trajectory::fromSamples({TimedPose{0.0, {}}, TimedPose{1.0, {Vec3(200.0, 0.0, 0.0)}}}));
  l.run(60);
  const double mean_sq = 811.0 / 216.0;
  int checked = 0;
  for (const ShownInterval& iv : l.ended) {
    if (iv.cmd_seq < 10 || iv.cmd_seq > 50) continue;
    const int64_t s = iv.cmd_seq;
    const FrameGeometry a = l.scene.at(s / 400.0), b = l.scene.at((s + 1) / 400.0);
    const double e1 = cornerRms(a.surface_cam, b.surface_cam);
    ASSERT_GT(e1, 0.3);  // ~0.6 px per frame at this geometry
    EXPECT_EQ(iv.binary_frames, 6);
    const double at_exposure = l.exposure[static_cast<size_t>(s + 2)];
    EXPECT_NEAR(at_exposure, 2.0 * e1, 0.005 * 2.0 * e1) << "seq " << s;
    EXPECT_NEAR(iv.rms_px, std::sqrt(mean_sq) * e1, 0.005 * iv.rms_px) << "seq " << s << ", e1 " << e1;
    EXPECT_NEAR(iv.max_px, (2.5 - 1.0 / 6.0) * e1, 0.005 * iv.max_px) << "seq " << s;
    // As shown is below the exposure's figure here: the exposure sits past the interval's middle (2.0 vs 1.5..2.33).
    EXPECT_LT(iv.rms_px, at_exposure);
    ++checked;
  }
  EXPECT_EQ(checked, 41);
  // Binary frame 0 of each interval is the exposure itself: the same number.
  for (size_t t = 0; t + 1 < l.exposure.size(); ++t) EXPECT_EQ(l.binary[t][0], l.exposure[t]) << "frame " << t;
}

TEST(ShownAlignment, HeldCommandSpansItsWholeDisplayAndInitIsNotMeasured) {
  Loop l(Trajectory::still());
  // By hand instead of Loop::run: command 0 exact, 1 and 2 HOLD, 3 INIT, 4 TRACK.
  const FrameGeometry g = l.scene.at(0.0);
  ProjectorCommand c0 = track(0);
  c0.fiducial = *cameraToProjector(g, g.surface_cam);
  l.tl.addLockstep(c0);
  l.tl.addLockstep(hold(1));
  l.tl.addLockstep(hold(2));
  l.tl.addLockstep(init(3, square(300.0, 200.0, 300.0)));
  c0.seq = 4;
  l.tl.addLockstep(c0);
  for (int64_t t = 0; t < 8; ++t) l.shown.measure(t, l.scene, l.tl, nullptr, l.ended);
  ASSERT_EQ(l.ended.size(), 3u);  // start-up, 0 (held), 3; 4 is still shown at 8
  EXPECT_EQ(l.ended[1].cmd_seq, 0);
  EXPECT_EQ(l.ended[1].binary_frames, 18) << "1.5 .. 4.5: three camera frames";
  EXPECT_LT(l.ended[1].rms_px, 1e-6);
  EXPECT_EQ(l.ended[2].cmd_seq, 3);
  EXPECT_EQ(l.ended[2].binary_frames, 6);
  EXPECT_EQ(l.ended[2].rms_px, -1.0);
  EXPECT_EQ(l.ended[2].max_px, -1.0);
}

}  // namespace
}  // namespace stickies::rig
