// Restart decisions (common/supervision/restart_policy.h) on scripted exits
// and times: no process, no clock. Jitter is given: 1.0 unless stated.
#include <gtest/gtest.h>

#include "supervision/restart_policy.h"

namespace stickies::supervision {
namespace {

using Kind = ExitDecision::Kind;

ServiceSpec service(const std::string& name, RestartKind r = RestartKind::kPermanent, bool main = false) {
  ServiceSpec s;
  s.name = name;
  s.argv = {"/bin/" + name};
  s.restart = r;
  s.main = main;
  return s;
}

const ChildExit kFailed{false, 1, "exit code 1"};
const ChildExit kClean{true, 0, "exit code 0"};

SupervisorPolicy policy() {
  SupervisorPolicy p;
  p.max_restarts = 3;
  p.period_s = 10;
  p.backoff_initial_s = 0.05;
  p.backoff_max_s = 0.3;
  return p;
}

TEST(RestartPolicy, MainEndsTheRunWithItsOutcome) {
  RestartPolicy r(policy());
  const ExitDecision ok = r.onExit(service("rig", RestartKind::kPermanent, true), kClean, 0, 1);
  EXPECT_EQ(ok.kind, Kind::kMainFinished);
  EXPECT_EQ(ok.run_exit_code, 0);
  EXPECT_EQ(ok.why, "rig finished (exit code 0)");
  EXPECT_EQ(r.onExit(service("rig", RestartKind::kPermanent, true), kFailed, 0, 1).run_exit_code, 1);
}

TEST(RestartPolicy, ExitCodeTwoAndTemporaryStopTheRun) {
  RestartPolicy r(policy());
  const ExitDecision bad = r.onExit(service("capture"), {false, 2, "exit code 2"}, 0, 1);
  EXPECT_EQ(bad.kind, Kind::kStopRun);
  EXPECT_EQ(bad.run_exit_code, 1);
  EXPECT_NE(bad.why.find("bad command line or config"), std::string::npos);
  EXPECT_EQ(r.onExit(service("t", RestartKind::kTemporary), kClean, 0, 1).kind, Kind::kStopRun);
}

TEST(RestartPolicy, TransientCleanExitStaysStoppedButItsFailureRestarts) {
  RestartPolicy r(policy());
  EXPECT_EQ(r.onExit(service("t", RestartKind::kTransient), kClean, 0, 1).kind, Kind::kLeaveStopped);
  EXPECT_EQ(r.onExit(service("t", RestartKind::kTransient), kFailed, 0, 1).kind, Kind::kRestart);
  // A permanent child restarts after a clean exit too.
  EXPECT_EQ(r.onExit(service("p"), kClean, 0, 1).kind, Kind::kRestart);
}

TEST(RestartPolicy, BackoffDoublesPerFailureUpToTheCap) {
  RestartPolicy r(policy());
  const double want[] = {0.05, 0.1, 0.2};
  for (int n = 0; n < 3; ++n) {
    const ExitDecision d = r.onExit(service("capture"), kFailed, n, 1.0);
    ASSERT_EQ(d.kind, Kind::kRestart);
    EXPECT_EQ(d.failures, n + 1);
    EXPECT_NEAR(d.delay_s, want[n], 1e-12);
  }
  SupervisorPolicy p = policy();
  p.max_restarts = 10;
  RestartPolicy capped(p);
  double last = 0;
  for (int n = 0; n < 6; ++n) last = capped.onExit(service("capture"), kFailed, n, 1.2).delay_s;
  EXPECT_DOUBLE_EQ(last, 0.3);  // the jitter never lifts it past backoff_max_s
}

TEST(RestartPolicy, JitterIsBoundedToTwentyPercent) {
  RestartPolicy a(policy()), b(policy());
  EXPECT_NEAR(a.onExit(service("c"), kFailed, 0, 0.8).delay_s, 0.04, 1e-12);
  EXPECT_NEAR(b.onExit(service("c"), kFailed, 0, 5.0).delay_s, 0.06, 1e-12);  // clamped to 1.2
}

TEST(RestartPolicy, MoreFailuresThanAllowedInThePeriodIsSafe) {
  RestartPolicy r(policy());
  for (int n = 0; n < 3; ++n) ASSERT_EQ(r.onExit(service("capture"), kFailed, n, 1).kind, Kind::kRestart);
  const ExitDecision d = r.onExit(service("tracker"), kFailed, 3, 1);  // any child's failures count
  EXPECT_EQ(d.kind, Kind::kSafe);
  EXPECT_EQ(d.failures, 4);
  EXPECT_EQ(d.why, "tracker exited (exit code 1): 4 failures in 10 s exceed supervisor.max_restarts=3");
}

TEST(RestartPolicy, FailuresOlderThanThePeriodAreForgotten) {
  RestartPolicy r(policy());
  for (int n = 0; n < 3; ++n) ASSERT_EQ(r.onExit(service("capture"), kFailed, n, 1).kind, Kind::kRestart);
  // 10.5 s after the second failure: the first two are out of the window.
  const ExitDecision d = r.onExit(service("capture"), kFailed, 11.5, 1);
  EXPECT_EQ(d.kind, Kind::kRestart);
  EXPECT_EQ(d.failures, 2);
  EXPECT_NEAR(d.delay_s, 0.1, 1e-12);
}

TEST(RestartPolicy, RestForOnePicksTheLaterLiveChildrenOnly) {
  const std::vector<ServiceSpec> specs = {service("rig", RestartKind::kPermanent, true), service("capture"),
                                          service("surface"), service("temp", RestartKind::kTemporary),
                                          service("fiducial"), service("controller"), service("projector")};
  const std::vector<ChildState> states = {ChildState::kRunning, ChildState::kExited, ChildState::kRunning,
                                          ChildState::kRunning, ChildState::kStarting, ChildState::kExited,
                                          ChildState::kBackoff};
  EXPECT_EQ(restForOne(specs, states, 1), (std::vector<size_t>{2, 4, 6}));
  EXPECT_TRUE(restForOne(specs, states, 6).empty());
  // The main service before the failed one is never touched; after it neither.
  std::vector<ServiceSpec> main_last = {service("a"), service("rig", RestartKind::kPermanent, true)};
  EXPECT_TRUE(restForOne(main_last, {ChildState::kExited, ChildState::kRunning}, 0).empty());
}

}  // namespace
}  // namespace stickies::supervision
