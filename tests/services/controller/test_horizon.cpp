// The controller in time (controller_logic.h, "Frames are taken by seq" and
// "The horizon"): a sheet moving at kSpeed px/frame along x, the predictive
// law (which predicts a line exactly once six goals are in), and a simulated
// projector that draws the command answering exposure s from s + L on.
// Times are injected: exposure e at e * 2500 us.
#include <gtest/gtest.h>

#include <cstring>
#include <map>

#include "controller_harness.h"
#include "controller_logic.h"

namespace stickies::controller {
namespace {

using test::kRect;

constexpr double kSpeed = 1.0;  ///< projector px per frame
constexpr int64_t kPeriodUs = 2500;
constexpr int8_t kHold = projector_cmd_t::MODE_HOLD;
constexpr int8_t kTrack = projector_cmd_t::MODE_TRACK;

double commandedDx(const projector_cmd_t& c) { return c.fiducial_corners[0][0] - kRect[0][0]; }

/// The closed loop, frame by frame: which command each exposure draws, the
/// fiducial the controller hears, the command it answers.
struct TimedLoop {
  explicit TimedLoop(bool learn) : logic(config(learn), test::projectorLimits()) {}
  static control::ControllerConfig config(bool learn) {
    control::ControllerConfig c = test::configOf("predictive");
    c.hide_content = false;  // not under test here
    c.learn_horizon = learn;
    return c;
  }

  /// Answers exposure e (sheet at kSpeed * e), drawn as the plant says with
  /// projector latency `latency`; the command is made `age_us` after the exposure.
  projector_cmd_t step(int64_t e, double latency, int64_t age_us = 300) {
    const double drawn = drawnAt(e);
    fiducial_t f = test::trackedFrame(e, drawn, kSpeed * static_cast<double>(e));
    f.exposure_utime = e * kPeriodUs;
    if (e == 0) logic.onTemplates(test::startTemplates());
    const projector_cmd_t c = logic.onFiducial(f, f.exposure_utime + age_us);
    if (c.mode == kTrack) effect[static_cast<double>(e) + latency] = commandedDx(c);
    shown_error = drawn - kSpeed * static_cast<double>(e);
    return c;
  }
  /// The latest command in effect at exposure e (dx of the drawn fiducial).
  double drawnAt(int64_t e) const {
    double dx = 0.0;
    for (const auto& [at, x] : effect)
      if (at <= static_cast<double>(e) + 1e-9) dx = x;
    return dx;
  }

  ControllerLogic logic;
  std::map<double, double> effect;  ///< effect time (frames) -> commanded dx
  double shown_error = 0.0;         ///< drawn - sheet at the last exposure, px
};

TEST(ControllerHorizon, ADroppedFrameIsAGapInTheHistoryNotAnError) {
  TimedLoop loop(false);
  for (int64_t e = 0; e < 30; ++e) loop.step(e, 1.5);
  // Frames 30 and 31 never arrive; frame 32 is predicted from its own time.
  const projector_cmd_t c = loop.step(32, 1.5);
  ASSERT_EQ(c.mode, kTrack);
  EXPECT_NEAR(commandedDx(c), kSpeed * (32 + 2.0), 1e-6) << "the line through the goals, 2.0 frames ahead";
}

TEST(ControllerHorizon, AFrameArrivingLateIsHeldAndLeavesTheHistoryAlone) {
  TimedLoop loop(false);
  for (int64_t e = 0; e < 30; ++e) loop.step(e, 1.5);
  // Frame 27 arrives again after 29 (a late copy): HOLD, not a goal of "now".
  fiducial_t late = test::trackedFrame(27, 0.0, kSpeed * 27);
  late.exposure_utime = 27 * kPeriodUs;
  EXPECT_EQ(loop.logic.onFiducial(late, 30 * kPeriodUs).mode, kHold);
  const projector_cmd_t c = loop.step(30, 1.5);
  ASSERT_EQ(c.mode, kTrack);
  EXPECT_NEAR(commandedDx(c), kSpeed * (30 + 2.0), 1e-6);
}

TEST(ControllerHorizon, LearntHorizonFollowsALatencyStepFrom1_5To2_5Frames) {
  TimedLoop learnt(true), fixed(false);
  for (int64_t e = 0; e < 100; ++e) learnt.step(e, 1.5), fixed.step(e, 1.5);
  ASSERT_NE(learnt.logic.timing(), nullptr);
  EXPECT_DOUBLE_EQ(learnt.logic.timing()->delayFrames(), 1.5);
  EXPECT_NEAR(learnt.shown_error, 0.0, 1e-6) << "1.5 frames + half a frame: drawn where the sheet is";
  EXPECT_NEAR(fixed.shown_error, 0.0, 1e-6);
  // The projector's latency becomes 2.5 frames (from frame 100's command on).
  for (int64_t e = 100; e < 160; ++e) learnt.step(e, 2.5), fixed.step(e, 2.5);
  EXPECT_DOUBLE_EQ(learnt.logic.timing()->delayFrames(), 2.5);
  EXPECT_NEAR(learnt.shown_error, 0.0, 1e-6) << "predicted 3.0 frames ahead now";
  EXPECT_NEAR(fixed.shown_error, -kSpeed, 1e-6) << "the fixed 2.0-frame horizon lags a frame behind";
}

TEST(ControllerHorizon, ACommandMadeLateIsPredictedToTheSlotItWillHit) {
  TimedLoop loop(true);
  for (int64_t e = 0; e < 60; ++e) loop.step(e, 1.5);
  // Made 3 frames after its exposure: it reaches the projector 3.08 frames
  // after it (200 us on the way), not 1.5, and stays up for a frame.
  const projector_cmd_t c = loop.step(60, 1.5, 3 * kPeriodUs);
  ASSERT_EQ(c.mode, kTrack);
  EXPECT_NEAR(commandedDx(c), kSpeed * (60 + 3.08 + 0.5), 1e-6);
}

TEST(ControllerHorizon, LockstepDefaultKeepsTheFixedHorizon) {
  ControllerLogic logic(TimedLoop::config(false), test::projectorLimits());
  EXPECT_EQ(logic.timing(), nullptr);
}

}  // namespace
}  // namespace stickies::controller
