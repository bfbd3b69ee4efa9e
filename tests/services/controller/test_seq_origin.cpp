// Which frames the controller takes by seq (controller_logic.h, "Frames are
// taken by seq" and "A new seq origin"): a late frame is held, a camera
// count that starts again (a restarted capture) is a new origin, and a
// negative seq never is. Synthetic tracked frames of a still sheet
// (controller_harness.h).
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "controller_harness.h"
#include "controller_logic.h"
#include "util/config.h"

namespace stickies::controller {
namespace {

constexpr int8_t kHold = projector_cmd_t::MODE_HOLD;
constexpr int8_t kTrack = projector_cmd_t::MODE_TRACK;

control::ControllerConfig config(int seq_restart_frames = 100) {
  control::ControllerConfig c = test::configOf("predictive");
  c.seq_restart_frames = seq_restart_frames;
  c.learn_horizon = true;  // its seq history follows the new origin (test_display_timing.cpp)
  return c;
}

struct Tracking {
  explicit Tracking(const control::ControllerConfig& c = config()) : logic(c, test::projectorLimits()) {
    logic.onTemplates(test::startTemplates());
  }
  int8_t send(int64_t seq) { return logic.onFiducial(test::trackedFrame(seq)).mode; }
  /// Frames first..last, each answered with a TRACK (counted, so last may be INT64_MAX).
  void track(int64_t first, int64_t last) {
    for (int64_t i = 0; i <= last - first; ++i) ASSERT_EQ(send(first + i), kTrack) << "frame " << first + i;
  }
  ControllerLogic logic;
};

TEST(SeqOrigin, LateFramesByOneToThreeAreHeld) {
  Tracking t;
  t.track(0, 20);
  for (int64_t late : {20, 19, 18, 17}) EXPECT_EQ(t.send(late), kHold) << "frame " << late << " after 20";
  EXPECT_EQ(t.logic.seqRestarts(), 0);
  EXPECT_EQ(t.send(21), kTrack);
}

TEST(SeqOrigin, ARestartFromZeroAfter10000IsTakenAtOnce) {
  Tracking t;
  t.track(0, 10000);
  const int64_t tracked = t.logic.tracked();
  // The capture restarted and counts from 0 again: no frame is held.
  EXPECT_EQ(t.send(0), kTrack);
  EXPECT_EQ(t.logic.seqRestarts(), 1);
  t.track(1, 50);
  EXPECT_EQ(t.logic.tracked(), tracked + 51);
  // In the new count, a late frame is late again.
  EXPECT_EQ(t.send(48), kHold);
  EXPECT_EQ(t.logic.seqRestarts(), 1);
}

TEST(SeqOrigin, TheWindowIsConfigBounded) {
  Tracking t(config(5));
  t.track(0, 20);
  EXPECT_EQ(t.send(15), kHold);  // 5 frames late: inside the window
  EXPECT_EQ(t.logic.seqRestarts(), 0);
  EXPECT_EQ(t.send(14), kTrack);  // 6 before: a new origin
  EXPECT_EQ(t.logic.seqRestarts(), 1);
  t.track(15, 16);
}

TEST(SeqOrigin, ANegativeSeqIsNeverAnOriginAndTheTypeDoesNotWrap) {
  // int64_t at 1000 fps lasts 2.9e8 years: what a wrap would give (a
  // negative seq, or garbage) is held, and the count from 0 still works.
  constexpr int64_t kMax = std::numeric_limits<int64_t>::max();
  Tracking t;
  t.track(0, 3);
  t.track(kMax - 2, kMax);
  for (int64_t bad : {std::numeric_limits<int64_t>::min(), int64_t{-1}}) EXPECT_EQ(t.send(bad), kHold) << bad;
  EXPECT_EQ(t.logic.seqRestarts(), 0);
  EXPECT_EQ(t.send(0), kTrack);
  EXPECT_EQ(t.logic.seqRestarts(), 1);
  t.track(1, 3);
}

TEST(SeqOrigin, ConfigKey) {
  const auto parse = [](const std::string& yaml) {
    return control::parseControllerConfig(Config::parse(yaml, "ctl.yaml").section("controller"));
  };
  EXPECT_EQ(parse("controller: {}").seq_restart_frames, 100);
  EXPECT_EQ(parse("controller: {seq_restart_frames: 400}").seq_restart_frames, 400);
  EXPECT_THROW(parse("controller: {seq_restart_frames: 0}"), ConfigError);
  EXPECT_THROW(parse("controller: {seq_restart_frames: many}"), ConfigError);
}

}  // namespace
}  // namespace stickies::controller
