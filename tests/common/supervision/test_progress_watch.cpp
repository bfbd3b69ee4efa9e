// ProgressWatch (common/supervision/progress_watch.h): a stage that answers
// nothing while its input moves is hung only when its process says so.
// Time is driven by hand: 400 fps inputs, 2.5 ms apart.
#include <gtest/gtest.h>

#include "supervision/progress_watch.h"

namespace stickies::supervision {
namespace {

using State = ProcSample::State;
constexpr double kPeriod = 0.0025;

ProcSample proc(State s, int64_t cpu_ns) { return ProcSample{s, cpu_ns}; }

/// Feeds `n` inputs from time `t`, none answered; returns the time after.
double unanswered(ProgressWatch& w, size_t st, double t, int n) {
  for (int k = 0; k < n; ++k, t += kPeriod) w.onInput(st, t);
  return t;
}

TEST(ProgressWatch, AnsweredInputsNeverNeedASample) {
  ProgressWatch w({});
  const size_t s = w.addStage("surface_tracker");
  double t = 0;
  for (int k = 0; k < 4000; ++k, t += kPeriod) {
    w.onInput(s, t);
    if (k % 3 == 2) w.onOutput(s, t + 0.001);  // answers in bursts, as a stage that drops frames does
    ASSERT_FALSE(w.needsSample(s, t + 0.002)) << k;
  }
}

TEST(ProgressWatch, AStoppedStageIsHungWithinTheWindow) {
  const ProgressWatchConfig cfg;  // 8 inputs, 30 ms
  ProgressWatch w(cfg);
  const size_t s = w.addStage("fiducial_tracker");
  w.onOutput(s, 0);
  double t = unanswered(w, s, 0.001, 7);
  EXPECT_FALSE(w.needsSample(s, t + 1.0)) << "7 inputs are fewer than hang_inputs";
  t = unanswered(w, s, t, 5);  // 12 inputs over 27.5 ms
  EXPECT_FALSE(w.needsSample(s, 0.001 + 0.029)) << "the oldest is younger than hang_after_s";
  const double at = 0.001 + cfg.hang_after_s;
  ASSERT_TRUE(w.needsSample(s, at));
  const std::string why = w.onSample(s, at, proc(State::kStopped, 5000));
  EXPECT_NE(why.find("stopped"), std::string::npos) << why;
}

TEST(ProgressWatch, ASleeperOnNoCpuIsHungOnTheSecondSample) {
  const ProgressWatchConfig cfg;
  ProgressWatch w(cfg);
  const size_t s = w.addStage("controller");
  unanswered(w, s, 0, 20);
  const double t1 = cfg.hang_after_s;
  ASSERT_TRUE(w.needsSample(s, t1));
  EXPECT_EQ(w.onSample(s, t1, proc(State::kSleeping, 777)), "") << "one sample proves nothing";
  EXPECT_FALSE(w.needsSample(s, t1 + cfg.confirm_s / 2)) << "the second sample waits confirm_s";
  const double t2 = t1 + cfg.confirm_s;
  ASSERT_TRUE(w.needsSample(s, t2));
  const std::string why = w.onSample(s, t2, proc(State::kSleeping, 777));
  EXPECT_NE(why.find("asleep"), std::string::npos) << why;
}

TEST(ProgressWatch, StarvedOrBusyOrWorkingIsNeverHung) {
  const ProgressWatchConfig cfg;
  ProgressWatch w(cfg);
  const size_t s = w.addStage("surface_tracker");
  unanswered(w, s, 0, 40);  // 100 ms of frames, no answer: an initialisation, or no CPU to be had
  double t = cfg.hang_after_s;
  int64_t cpu = 1000;
  for (int k = 0; k < 200; ++k, t += cfg.confirm_s + 1e-6) {
    ASSERT_TRUE(w.needsSample(s, t));
    // Waiting for a CPU (no CPU time gained), running, or sleeping between
    // bits of work (CPU time moves): none of them is a hang.
    const ProcSample p = k % 3 == 0 ? proc(State::kRunning, cpu) : k % 3 == 1 ? proc(State::kRunning, cpu += 50000)
                                                                              : proc(State::kSleeping, cpu += 20000);
    ASSERT_EQ(w.onSample(s, t, p), "") << k;
  }
}

TEST(ProgressWatch, AnAnswerOrARestartEndsTheSuspicion) {
  const ProgressWatchConfig cfg;
  ProgressWatch w(cfg);
  const size_t a = w.addStage("capture"), b = w.addStage("projector");
  unanswered(w, a, 0, 20);
  unanswered(w, b, 0, 20);
  const double t = cfg.hang_after_s;
  ASSERT_EQ(w.onSample(a, t, proc(State::kSleeping, 9)), "");
  ASSERT_EQ(w.onSample(b, t, proc(State::kSleeping, 9)), "");
  w.onOutput(a, t + 0.001);
  w.reset(b);
  EXPECT_FALSE(w.needsSample(a, t + 1));
  EXPECT_FALSE(w.needsSample(b, t + 1));
  // A new suspicion starts from scratch: its first sample proves nothing again.
  unanswered(w, a, t + 1, 20);
  ASSERT_TRUE(w.needsSample(a, t + 1 + cfg.hang_after_s));
  EXPECT_EQ(w.onSample(a, t + 1 + cfg.hang_after_s, proc(State::kSleeping, 9)), "");
}

TEST(ProgressWatch, UnknownCpuTimeOnlyCatchesStoppedProcesses) {
  const ProgressWatchConfig cfg;
  ProgressWatch w(cfg);
  const size_t s = w.addStage("controller");
  unanswered(w, s, 0, 20);
  double t = cfg.hang_after_s;
  for (int k = 0; k < 5; ++k, t += cfg.confirm_s + 1e-6) ASSERT_EQ(w.onSample(s, t, proc(State::kSleeping, -1)), "") << k;
  EXPECT_NE(w.onSample(s, t, proc(State::kStopped, -1)), "");
}

}  // namespace
}  // namespace stickies::supervision
