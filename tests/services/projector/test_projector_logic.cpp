// The projector service's decisions (services/projector/projector_logic.h),
// driven without LCM or a clock: the gate's HOLD, the content hidden on
// silence, refusal and stop, the watchdog's blank, what comes back with the
// commands, the init frames and their stale TRACKs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "projector_harness.h"
#include "util/config.h"

namespace stickies::projector::test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

mode_t initRequest(int64_t request_id, const Quad& rect) {
  mode_t m{};
  m.mode = mode_t::MODE_INIT;
  m.request_id = request_id;
  support::fromQuad(rect, m.rect);
  return m;
}

TEST(ProjectorLogic, InitFramesAnnouncedAfterTheQuietPeriodUntilTheFirstCommand) {
  ProjectorConfig c = realtimeConfig();
  c.startup_quiet_ms = 100;
  Projector p(c);
  p.logic.tick(at(99));
  EXPECT_EQ(p.count(), 0u);  // a restarted projector hears commands first
  p.logic.tick(at(100));
  ASSERT_EQ(p.count(), 1u);
  EXPECT_EQ(p.last().mode, kInit);
  EXPECT_EQ(p.last().seq, -1);
  EXPECT_TRUE(sameCorners(p.last().init_rect, track(0, 351.5, 223.5).init_rect));
  p.logic.tick(at(599));
  EXPECT_EQ(p.count(), 1u);
  p.logic.tick(at(600));  // every 500 ms
  EXPECT_EQ(p.count(), 2u);
  p.logic.onCommand(track(1), at(601));
  p.logic.tick(at(2000));
  int announced = 0;
  for (const auto& cmd : p.device.handed) announced += cmd.mode == kInit && cmd.seq == -1;
  EXPECT_EQ(announced, 2);  // none after the first command
}

TEST(ProjectorLogic, AcceptedCommandsAreForwardedAndReported) {
  Projector p;
  p.logic.onCommand(track(1), at(0));
  p.logic.onCommand(track(2, 355), at(2.5));
  ASSERT_EQ(p.count(), 2u);
  EXPECT_EQ(p.last().seq, 2);
  EXPECT_EQ(p.logic.state().mode, kTrack);
  EXPECT_EQ(p.logic.state().received, 2);
  EXPECT_EQ(p.logic.state().applied, 2);
  EXPECT_EQ(p.logic.state().cmd_seq, 2);
  EXPECT_EQ(p.logic.state().cmd_forward_utime, 1);  // the device's stamp
  EXPECT_TRUE(sameCorners(p.logic.state().fiducial_corners, track(2, 355).fiducial_corners));
  EXPECT_EQ(p.device.reports.size(), 2u);
  EXPECT_TRUE(p.logic.contentShown());
}

// The HOLD that answers a rejected command carries the geometry of the last
// command forwarded, not the rejected one: no NaN, bow-tie or jump reaches
// the device, not even in a HOLD.
TEST(ProjectorLogic, RejectedCommandsHoldTheLastForwardedGeometry) {
  Projector p;
  const projector_cmd_t good = track(1);
  p.logic.onCommand(good, at(0));
  projector_cmd_t bad = track(2);
  bad.mode = 7;  // an unknown mode, with NaN corners and homography
  bad.fiducial_corners[1][0] = kNaN;
  bad.goal_corners[2][1] = kNaN;
  bad.init_rect[0][0] = kNaN;
  bad.content_h[1][1] = kNaN;
  p.logic.onCommand(bad, at(1));
  ASSERT_EQ(p.count(), 2u);
  const projector_cmd_t& held = p.last();
  EXPECT_EQ(held.mode, kHold);
  EXPECT_EQ(held.seq, 2);  // the frame is answered
  EXPECT_TRUE(sameCorners(held.fiducial_corners, good.fiducial_corners));
  EXPECT_TRUE(sameCorners(held.goal_corners, good.goal_corners));
  EXPECT_TRUE(sameCorners(held.init_rect, good.init_rect));
  EXPECT_EQ(std::memcmp(held.content_h, good.content_h, sizeof held.content_h), 0);
  EXPECT_EQ(p.logic.state().rejected, 1);
  EXPECT_EQ(p.logic.state().rejected_geometry, 1);
  EXPECT_NE(p.logic.state().last_reject.find("unknown mode"), std::string::npos);
}

TEST(ProjectorLogic, RejectedTrackWithContentHiddenHoldsTheLastForwardedGeometry) {
  // The controller already hides the content: a refused TRACK is a plain
  // HOLD, and it must not carry the refused corners either.
  Projector p;
  projector_cmd_t hidden = track(1);
  hidden.content_hidden = true;
  p.logic.onCommand(hidden, at(0));
  projector_cmd_t bowtie = track(2);
  std::swap(bowtie.fiducial_corners[0], bowtie.fiducial_corners[2]);
  p.logic.onCommand(bowtie, at(1));
  EXPECT_EQ(p.last().mode, kHold);
  EXPECT_TRUE(sameCorners(p.last().fiducial_corners, hidden.fiducial_corners));
  EXPECT_EQ(p.logic.state().rejected_geometry, 1);
}

TEST(ProjectorLogic, RefusedTrackWhileContentIsUpHidesIt) {
  Projector p;
  p.logic.onCommand(track(1), at(0));
  const projector_cmd_t jump = track(2, 352 + 300);  // 300 px in one frame: the speed limit
  p.logic.onCommand(jump, at(1));
  const projector_cmd_t& c = p.last();
  EXPECT_EQ(c.mode, kTrack);
  EXPECT_TRUE(c.content_hidden);
  EXPECT_EQ(c.seq, 2);
  EXPECT_EQ(c.exposure_utime, jump.exposure_utime);
  EXPECT_EQ(c.request_id, -1);
  EXPECT_TRUE(sameCorners(c.fiducial_corners, track(1).fiducial_corners));  // the last accepted fiducial
  EXPECT_EQ(p.logic.state().rejected_speed, 1);
  EXPECT_FALSE(p.logic.contentShown());
}

TEST(ProjectorLogic, RefusedTrackWhileInitialisingIsAPlainHold) {
  // A TRACK would end the init frames.
  Projector p;
  p.logic.onCommand(track(1), at(0));
  p.logic.onMode(initRequest(3, rectQuad(100, 100, 300, 300)), at(1));
  ASSERT_EQ(p.last().mode, kInit);
  projector_cmd_t bad = track(2);
  bad.fiducial_corners[0][0] = kNaN;
  p.logic.onCommand(bad, at(2));
  EXPECT_EQ(p.last().mode, kHold);
  EXPECT_EQ(p.logic.state().mode, kInit);
  EXPECT_TRUE(p.logic.initialising());
}

TEST(ProjectorLogic, InitRequestShowsItsRectangleAndHoldsStaleTracks) {
  Projector p;
  p.logic.onCommand(track(1), at(0));
  const Quad rect = rectQuad(100, 100, 300, 300);
  p.logic.onMode(initRequest(3, rect), at(1));
  ASSERT_EQ(p.last().mode, kInit);
  EXPECT_EQ(p.last().request_id, 3);
  EXPECT_EQ(p.last().seq, -2);
  EXPECT_EQ(support::toQuad(p.last().init_rect), rect);
  // A repeat or an older request: nothing.
  const size_t n = p.count();
  p.logic.onMode(initRequest(3, rect), at(2));
  p.logic.onMode(initRequest(2, rect), at(2));
  EXPECT_EQ(p.count(), n);
  // TRACKs computed before the request are held ...
  p.logic.onCommand(track(2), at(3));
  EXPECT_EQ(p.last().mode, kHold);
  EXPECT_EQ(p.logic.heldForInit(), 1);
  EXPECT_EQ(p.logic.state().mode, kInit);
  // ... until the one answering it (which may jump).
  p.logic.onCommand(track(3, 100, 100, 3), at(4));
  EXPECT_EQ(p.last().mode, kTrack);
  EXPECT_FALSE(p.logic.initialising());
  EXPECT_EQ(p.logic.state().rejected, 0);
}

TEST(ProjectorLogic, UnusableInitRectangleShowsTheConfiguredOne) {
  Projector p;
  Quad bad = rectQuad(100, 100, 300, 300);
  bad[2].x() = kNaN;
  p.logic.onMode(initRequest(1, bad), at(0));
  EXPECT_EQ(support::toQuad(p.last().init_rect), realtimeConfig().init_rect);
  p.logic.onMode(initRequest(2, rectQuad(900, 600, 300, 300)), at(1));  // outside 1024 x 768
  EXPECT_EQ(support::toQuad(p.last().init_rect), realtimeConfig().init_rect);
}

TEST(ProjectorLogic, BlankRequestBlanks) {
  Projector p;
  p.logic.onCommand(track(1), at(0));
  mode_t m{};
  m.mode = mode_t::MODE_BLANK;
  m.request_id = 4;
  p.logic.onMode(m, at(1));
  EXPECT_EQ(p.last().mode, kBlank);
  EXPECT_EQ(p.logic.state().mode, kBlank);
  EXPECT_FALSE(p.logic.contentShown());
}

TEST(ProjectorLogic, ContentHiddenAfterHideAfterMsWithoutCommands) {
  Projector p;
  p.logic.onCommand(track(1), at(0));
  p.logic.tick(at(10));  // not yet: more than 10 ms
  EXPECT_EQ(p.count(), 1u);
  p.logic.tick(at(10.001));
  ASSERT_EQ(p.count(), 2u);
  EXPECT_EQ(p.last().mode, kTrack);
  EXPECT_TRUE(p.last().content_hidden);
  EXPECT_EQ(p.last().seq, -2);
  EXPECT_TRUE(sameCorners(p.last().fiducial_corners, track(1).fiducial_corners));  // the fiducial stays
  EXPECT_EQ(p.logic.state().hidden, 1);
  EXPECT_FALSE(p.logic.contentShown());
  p.logic.tick(at(20));  // once: the content is down already
  EXPECT_EQ(p.count(), 2u);
  EXPECT_EQ(p.logic.state().hidden, 1);
}

TEST(ProjectorLogic, MovingContentIsHiddenSoonerThanStillContent) {
  // The fiducial moves 5 projector px per frame (over moving_px 4): hidden
  // after 4 ms without a command, not 10.
  Projector p;
  p.logic.onCommand(track(1, 352), at(0));
  p.logic.onCommand(track(2, 357), at(2.5));
  p.logic.tick(at(6.5));  // 4 ms after the last command: not yet
  EXPECT_TRUE(p.logic.contentShown());
  EXPECT_EQ(p.logic.waitMs(at(6.0).mono_us), 1);
  p.logic.tick(at(6.501));
  EXPECT_FALSE(p.logic.contentShown());
  EXPECT_TRUE(p.last().content_hidden);
  EXPECT_EQ(p.logic.state().hidden, 1);
  // The next command shows its content again.
  p.logic.onCommand(track(3, 362), at(8));
  EXPECT_TRUE(p.logic.contentShown());
  // A gap of frames: the speed is per frame (12 px over 3 frames = 4, not over 4).
  Projector q;
  q.logic.onCommand(track(1, 352), at(0));
  q.logic.onCommand(track(4, 364), at(7.5));
  q.logic.tick(at(12));
  EXPECT_TRUE(q.logic.contentShown());
  q.logic.tick(at(17.501));
  EXPECT_FALSE(q.logic.contentShown());
  // Still content keeps hide_after_ms; hide_moving_after_ms 0 turns the early hide off.
  ProjectorConfig c = realtimeConfig();
  c.hide_moving_after_ms = 0;
  Projector r(c);
  r.logic.onCommand(track(1, 352), at(0));
  r.logic.onCommand(track(2, 360), at(2.5));
  r.logic.tick(at(12.5));
  EXPECT_TRUE(r.logic.contentShown());
  r.logic.tick(at(12.501));
  EXPECT_FALSE(r.logic.contentShown());
}

TEST(ProjectorLogic, WatchdogBlanksOncePerSilence) {
  Projector p;
  p.logic.onCommand(track(1), at(0));
  p.logic.tick(at(50));  // hides the content
  p.logic.tick(at(100));
  EXPECT_NE(p.last().mode, kBlank);
  p.logic.tick(at(100.001));
  EXPECT_EQ(p.last().mode, kBlank);
  EXPECT_EQ(p.logic.state().blanked, 1);
  const size_t n = p.count();
  p.logic.tick(at(300));
  EXPECT_EQ(p.count(), n);
}

TEST(ProjectorLogic, WatchdogFiresOnceWhenTheDeviceRefusesTheBlank) {
  // An unplugged board leaves the mode at TRACK: the blank is tried once per silence, not every turn.
  Projector p;
  p.logic.onCommand(track(1), at(0));
  p.device.refuse = true;
  for (double ms = 1; ms < 400; ms += 1) p.logic.tick(at(ms));
  int blanks = 0;
  for (const auto& c : p.device.handed) blanks += c.mode == kBlank;
  EXPECT_EQ(blanks, 1);
  EXPECT_EQ(p.logic.state().mode, kTrack);  // not taken: the state says what the device shows
  EXPECT_EQ(p.logic.state().blanked, 1);
}

TEST(ProjectorLogic, CommandsBackAfterABlankShowTheLastFiducialContentHidden) {
  Projector p;
  p.logic.onCommand(track(1), at(0));
  p.logic.tick(at(150));
  p.logic.tick(at(160));
  ASSERT_EQ(p.logic.state().mode, kBlank);
  const size_t n = p.count();
  p.logic.onCommand(track(2), at(170));
  ASSERT_EQ(p.count(), n + 2);
  const projector_cmd_t& back = p.device.handed[n];
  EXPECT_EQ(back.mode, kTrack);
  EXPECT_TRUE(back.content_hidden);
  EXPECT_EQ(back.seq, -2);
  EXPECT_TRUE(sameCorners(back.fiducial_corners, track(1).fiducial_corners));
  EXPECT_EQ(p.last().seq, 2);  // then the command itself
}

TEST(ProjectorLogic, CommandsBackWhileInitialisingShowNoFiducial) {
  Projector p;
  p.logic.onCommand(track(1), at(0));
  p.logic.tick(at(150));
  p.logic.tick(at(160));
  p.logic.onMode(initRequest(5, rectQuad(100, 100, 300, 300)), at(165));
  const size_t n = p.count();
  p.logic.onCommand(track(2), at(170));  // stale: held
  ASSERT_EQ(p.count(), n + 1);
  EXPECT_EQ(p.last().mode, kHold);
}

TEST(ProjectorLogic, StopHidesContentInRealTimeOnly) {
  Projector rt;
  rt.logic.onCommand(track(1), at(0));
  rt.logic.stop(at(1));
  EXPECT_TRUE(rt.last().content_hidden);
  EXPECT_FALSE(rt.logic.contentShown());
  rt.logic.stop(at(2));  // nothing left to hide
  EXPECT_EQ(rt.count(), 2u);

  Projector ls(lockstepConfig());
  ls.logic.onCommand(track(1), at(0));
  ls.logic.tick(at(1000));
  ls.logic.stop(at(1001));
  EXPECT_EQ(ls.count(), 1u);  // lock-step: no watchdog, no hiding, no blank
  EXPECT_TRUE(ls.logic.contentShown());
}

TEST(ProjectorLogic, ContentShownOnlyForTrackContentTheDeviceTook) {
  Projector p;
  EXPECT_FALSE(p.logic.contentShown());  // nothing yet
  p.device.refuse = true;
  p.logic.onCommand(track(1), at(0));
  EXPECT_FALSE(p.logic.contentShown());  // refused by the device
  p.device.refuse = false;
  p.logic.onCommand(track(2), at(1));
  EXPECT_TRUE(p.logic.contentShown());
  projector_cmd_t hold = track(3);
  hold.mode = kHold;
  p.logic.onCommand(hold, at(2));
  EXPECT_TRUE(p.logic.contentShown());  // HOLD keeps what is shown
  projector_cmd_t hidden = track(4);
  hidden.content_hidden = true;
  p.logic.onCommand(hidden, at(3));
  EXPECT_FALSE(p.logic.contentShown());
}

TEST(ProjectorLogic, WaitIsBoundedByTheNextWatchdog) {
  Projector p;
  p.logic.onCommand(track(1), at(0));
  EXPECT_EQ(p.logic.waitMs(at(0).mono_us), 10);
  EXPECT_EQ(p.logic.waitMs(at(9.5).mono_us), 1);
  EXPECT_EQ(p.logic.waitMs(at(50).mono_us), 20);  // at most 20 ms
  EXPECT_EQ(p.logic.waitMs(at(85).mono_us), 15);  // the blank at 100 ms
  EXPECT_EQ(p.logic.waitMs(at(500).mono_us), 20);
  Projector ls(lockstepConfig());
  EXPECT_EQ(ls.logic.waitMs(0), 20);
}

TEST(ProjectorConfig, LockstepTurnsTheWatchdogsOffAndBadValuesNameTheKey) {
  const ProjectorConfig ls = parseProjectorConfig(Config::parse("rig:\n  clock: lockstep\n", "p.yaml"));
  EXPECT_EQ(ls.watchdog_ms, 0);
  EXPECT_EQ(ls.hide_after_ms, 0);
  EXPECT_EQ(ls.hide_moving_after_ms, 0);
  EXPECT_EQ(ls.startup_quiet_ms, 0);
  const ProjectorConfig rt = parseProjectorConfig(Config::parse("rig:\n  clock: realtime\n", "p.yaml"));
  EXPECT_EQ(rt.watchdog_ms, 100);
  EXPECT_EQ(rt.hide_after_ms, 10);
  EXPECT_EQ(rt.hide_moving_after_ms, 4);
  EXPECT_EQ(rt.moving_px, 4);
  EXPECT_EQ(rt.startup_quiet_ms, 100);
  try {
    parseProjectorConfig(Config::parse("projector:\n  hide_after_ms: -1\n", "p.yaml"));
    FAIL() << "accepted a negative hide_after_ms";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("p.yaml: projector.hide_after_ms"), std::string::npos) << e.what();
  }
  for (const char* key : {"hide_moving_after_ms", "moving_px"}) {
    try {
      parseProjectorConfig(Config::parse(std::string("projector:\n  ") + key + ": -1\n", "p.yaml"));
      FAIL() << "accepted a negative " << key;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("p.yaml: projector.") + key), std::string::npos) << e.what();
    }
  }
}

// STICKIES_PROJECTOR_STATE after every device report only where a capture
// maps exposures from the reports (aravis, not pattern_source sim).
TEST(ProjectorConfig, StatePerReportFollowsTheCapturesPatternSource) {
  auto parse = [](const std::string& y) { return parseProjectorConfig(Config::parse(y, "p.yaml")).state_per_report; };
  EXPECT_FALSE(parse("rig:\n  clock: lockstep\n")) << "the sim backend's capture";
  EXPECT_TRUE(parse("capture:\n  backend: aravis\n")) << "aravis defaults to projector_state";
  EXPECT_TRUE(parse("capture:\n  backend: aravis\n  aravis: {pattern_source: line_status}\n"));
  EXPECT_FALSE(parse("capture:\n  backend: aravis\n  aravis: {pattern_source: sim}\n"));
  EXPECT_TRUE(parse("projector:\n  state_per_report: true\n")) << "the key wins";
  EXPECT_FALSE(parse("capture:\n  backend: aravis\nprojector:\n  state_per_report: false\n"));
}

// The window backend reports nothing of what the display showed: a capture
// that maps exposures from the reports is refused with it, naming the key.
TEST(ProjectorConfig, WindowBackendWithReportMappingCaptureIsRefused) {
  auto error = [](const std::string& y) {
    try {
      parseProjectorConfig(Config::parse(y, "p.yaml"));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string e = error("projector:\n  backend: window\ncapture:\n  backend: aravis\n");
  EXPECT_NE(e.find("p.yaml: projector.backend: window reports nothing"), std::string::npos) << e;
  EXPECT_NE(e.find("pattern_source projector_state"), std::string::npos) << e;
  EXPECT_NE(error("projector: {backend: window}\ncapture: {backend: aravis, aravis: {pattern_source: line_status}}\n")
                .find("pattern_source line_status"),
            std::string::npos);
  EXPECT_EQ(error("projector: {backend: window}\ncapture: {backend: aravis, aravis: {pattern_source: sim}}\n"),
            "no error");
  EXPECT_EQ(error("projector: {backend: window}\n"), "no error") << "the sim capture maps nothing";
  EXPECT_EQ(error("projector: {backend: usb}\ncapture: {backend: aravis}\n"), "no error");
}

}  // namespace
}  // namespace stickies::projector::test
