// When the controller lets the content be seen (controller_logic.h,
// "Content trust"): hidden from the frame tracking stops being trustworthy,
// back once the fiducial is measured on the sheet again. Synthetic frames
// with exact geometry: the camera sees the projector shifted by (-100, -50),
// so H_pc is a translation and the goal is the surface shifted back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "command_check.h"
#include "controller_harness.h"
#include "controller_logic.h"
#include "util/config.h"

namespace stickies::controller {
namespace {

using test::kRect;

// Copies: gtest's EXPECT_EQ takes references, and the message constants have no definition to refer to.
constexpr int8_t kHold = projector_cmd_t::MODE_HOLD;

struct Loop {
  explicit Loop(control::ControllerConfig c = test::configOf("predictive")) : logic(c, test::projectorLimits()) {}
  static control::ControllerConfig predictive() { return test::configOf("predictive"); }

  /// Templates 1 at frame 0; returns the first command (the init rectangle).
  projector_cmd_t init() {
    logic.onTemplates(test::startTemplates());
    return send(frame(0, 0.0, 0.0));
  }
  /// controller_harness.h's tracked frame (drawn_dx: where the fiducial was
  /// drawn, sheet_dx: where the sheet is, projector px along x).
  static fiducial_t frame(int64_t seq, double drawn_dx, double sheet_dx) {
    return test::trackedFrame(seq, drawn_dx, sheet_dx);
  }
  static fiducial_t failed(int64_t seq) {
    fiducial_t f = frame(seq, 0, 0);
    f.status = fiducial_t::STATUS_FAILED;
    return f;
  }

  /// The command, after asserting that the projector accepts it.
  projector_cmd_t send(const fiducial_t& f) {
    const projector_cmd_t c = logic.onFiducial(f);
    EXPECT_EQ(projector::checkCommand(c, gate), "") << "frame " << f.seq;
    return c;
  }
  static bool shows(const projector_cmd_t& c) {
    return c.mode == projector_cmd_t::MODE_TRACK && !c.content_hidden;
  }
  static bool fiducialOnly(const projector_cmd_t& c) {
    return c.mode == projector_cmd_t::MODE_TRACK && c.content_hidden;
  }

  controller::ControllerLogic logic;
  projector::CommandLimits gate;
};

TEST(ContentTrust, StartHidesUntilTheFiducialIsSeenOnTheSheet) {
  Loop l;
  // The first command puts the fiducial at the init rectangle: not yet seen there.
  EXPECT_TRUE(Loop::fiducialOnly(l.init()));
  // Seen 5 px off the sheet (projector px, > show_within_px 1.5): still hidden.
  EXPECT_TRUE(Loop::fiducialOnly(l.send(Loop::frame(1, 5.0, 0.0))));
  // Seen 1 px off: the content is shown from this command on.
  EXPECT_TRUE(Loop::shows(l.send(Loop::frame(2, 1.0, 0.0))));
  EXPECT_TRUE(Loop::shows(l.send(Loop::frame(3, 1.0, 0.0))));
}

TEST(ContentTrust, StillSheetKeepsItsContentThroughAFewBadFrames) {
  Loop l;
  l.init();
  for (int64_t s = 1; s <= 10; ++s) EXPECT_TRUE(Loop::shows(l.send(Loop::frame(s, 0, 0)))) << s;
  // The goal did not move: the content is where the sheet is; HOLD keeps it.
  for (int64_t s = 11; s <= 14; ++s) EXPECT_EQ(l.send(Loop::failed(s)).mode, kHold) << s;
  EXPECT_TRUE(Loop::shows(l.send(Loop::frame(15, 0, 0))));
}

TEST(ContentTrust, MovingSheetHidesAtTheFirstBadFrameAndComesBackAligned) {
  Loop l;
  l.init();
  // The sheet moves 3 px per frame and the fiducial lands on it each frame.
  int64_t s = 1;
  for (; s <= 10; ++s) EXPECT_TRUE(Loop::shows(l.send(Loop::frame(s, 3.0 * s, 3.0 * s)))) << s;
  const projector_cmd_t last = l.send(Loop::frame(s, 3.0 * s, 3.0 * s));
  ++s;
  // 3 px/frame x (1 frame held + 1) = 6 px > hide_drift_px 2: hidden at once,
  // the fiducial where it was last commanded.
  const projector_cmd_t hidden = l.send(Loop::failed(s++));
  ASSERT_TRUE(Loop::fiducialOnly(hidden));
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 2; ++k) EXPECT_EQ(hidden.fiducial_corners[i][k], last.fiducial_corners[i][k]);
  EXPECT_TRUE(Loop::fiducialOnly(l.send(Loop::failed(s++))));
  // Tracked again, but the held fiducial is 12 px behind the sheet: hidden.
  EXPECT_TRUE(Loop::fiducialOnly(l.send(Loop::frame(s, 3.0 * (s - 4), 3.0 * s))));
  ++s;
  // The fiducial lands on the sheet: shown.
  EXPECT_TRUE(Loop::shows(l.send(Loop::frame(s, 3.0 * s + 0.5, 3.0 * s))));
}

TEST(ContentTrust, AFiducialMeasuredFarOffTheSheetHides) {
  Loop l;
  l.init();
  for (int64_t s = 1; s <= 5; ++s) EXPECT_TRUE(Loop::shows(l.send(Loop::frame(s, 0, 0))));
  // The sheet jumped: tracked, but the fiducial as drawn is 30 px off it.
  EXPECT_TRUE(Loop::fiducialOnly(l.send(Loop::frame(6, 0, 30))));
  // 3 px off (under hide_misaligned_px 4, over show_within_px 1.5): still hidden.
  EXPECT_TRUE(Loop::fiducialOnly(l.send(Loop::frame(7, 27, 30))));
  EXPECT_TRUE(Loop::shows(l.send(Loop::frame(8, 29.5, 30))));
  // Once shown, 3 px (a real-time spike) does not hide it.
  EXPECT_TRUE(Loop::shows(l.send(Loop::frame(9, 27, 30))));
}

TEST(ContentTrust, LossHidesEvenOnAStillSheet) {
  Loop l;
  l.init();
  for (int64_t s = 1; s <= 5; ++s) l.send(Loop::frame(s, 0, 0));
  fiducial_t f = Loop::frame(6, 0, 0);
  f.tracking_state = fiducial_t::TRACKING_LOST;
  EXPECT_TRUE(Loop::fiducialOnly(l.send(f)));
  EXPECT_TRUE(l.logic.contentHidden());
  // A frame tracked by a tracker that has not been re-initialised is still
  // LOST (the detector's verdict is sticky): hidden.
  f.seq = 7;
  EXPECT_TRUE(Loop::fiducialOnly(l.send(f)));
}

TEST(ContentTrust, NoGoalOnAMovingSheetHides) {
  Loop l;
  l.init();
  for (int64_t s = 1; s <= 5; ++s) l.send(Loop::frame(s, 3.0 * s, 3.0 * s));
  fiducial_t f = Loop::frame(6, 18, 18);
  f.surface_corners[2][1] = std::nan("");  // "tracked", but no goal can be made of it
  EXPECT_TRUE(Loop::fiducialOnly(l.send(f)));
}

TEST(ContentTrust, OffMeansTheOldBehaviour) {
  control::ControllerConfig c = Loop::predictive();
  c.hide_content = false;
  Loop l(c);
  EXPECT_TRUE(Loop::shows(l.init()));
  for (int64_t s = 1; s <= 5; ++s) EXPECT_TRUE(Loop::shows(l.send(Loop::frame(s, 3.0 * s, 3.0 * s))));
  fiducial_t f = Loop::frame(6, 0, 0);
  f.tracking_state = fiducial_t::TRACKING_LOST;
  EXPECT_EQ(l.send(f).mode, kHold);
  EXPECT_FALSE(l.logic.contentHidden());
}

TEST(ContentTrust, ConfigKeysAreChecked) {
  const auto parse = [](const std::string& yaml) {
    return control::parseControllerConfig(Config::parse(yaml, "test.yaml").section("controller"));
  };
  const control::ControllerConfig c = parse("controller: {hide_drift_px: 3.5, show_within_px: 0.5, hide_content: false}");
  EXPECT_EQ(c.hide_drift_px, 3.5);
  EXPECT_EQ(c.show_within_px, 0.5);
  EXPECT_FALSE(c.hide_content);
  EXPECT_THROW(parse("controller: {hide_drift_px: .nan}"), ConfigError);
  EXPECT_THROW(parse("controller: {hide_drift_px: -1}"), ConfigError);
  EXPECT_THROW(parse("controller: {show_within_px: 0}"), ConfigError);
  EXPECT_THROW(parse("controller: {show_within_px: 3, hide_misaligned_px: 2}"), ConfigError);
  try {
    parse("controller: {show_within_px: .nan}");
    FAIL() << "NaN accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.show_within_px"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stickies::controller
