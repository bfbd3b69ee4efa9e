// Warm standby's decisions (common/supervision/standby_policy.h): when a
// spare is started, what a spare's own exits lead to, and the promotion's
// delay. Scripted times, no processes.
#include <gtest/gtest.h>

#include "supervision/standby_policy.h"

namespace stickies::supervision {
namespace {

SupervisorPolicy policy() {
  SupervisorPolicy p;
  p.max_restarts = 2;
  p.period_s = 10;
  p.backoff_initial_s = 0.05;
  p.backoff_max_s = 0.15;
  return p;
}

const ChildExit kCrash{false, -1, "signal 9 (Killed)"};

TEST(StandbyPolicy, StartsASpareOnlyForItsServicesWhenNoneAndNothingIsStarting) {
  const StandbyPolicy s(policy(), {"controller"});
  EXPECT_TRUE(s.enabled("controller"));
  EXPECT_FALSE(s.enabled("projector"));
  EXPECT_TRUE(s.shouldStart("controller", false, false, 0).start);
  EXPECT_FALSE(s.shouldStart("projector", false, false, 0).start);
  EXPECT_EQ(s.shouldStart("projector", false, false, 0).why, "standby off");
  EXPECT_FALSE(s.shouldStart("controller", true, false, 0).start);  // has one
  const SpareDecision busy = s.shouldStart("controller", false, true, 0);
  EXPECT_FALSE(busy.start);  // the takeover has the CPUs first
  EXPECT_EQ(busy.why, "a child is starting");
}

TEST(StandbyPolicy, ASpareThatDiesIsReplacedAfterABackoffThatDoubles) {
  StandbyPolicy s(policy(), {"capture"});
  EXPECT_NE(s.onSpareExit("capture", kCrash, 1.0).find("next spare in 50 ms"), std::string::npos);
  EXPECT_FALSE(s.shouldStart("capture", false, false, 1.04).start);
  EXPECT_EQ(s.shouldStart("capture", false, false, 1.04).why, "respawn in 10 ms");
  EXPECT_TRUE(s.shouldStart("capture", false, false, 1.05).start);
  EXPECT_NE(s.onSpareExit("capture", kCrash, 2.0).find("next spare in 100 ms"), std::string::npos);
  EXPECT_FALSE(s.shouldStart("capture", false, false, 2.09).start);
  EXPECT_TRUE(s.shouldStart("capture", false, false, 2.1).start);
}

TEST(StandbyPolicy, ASpareCrashLoopTurnsStandbyOffForThatServiceOnly) {
  StandbyPolicy s(policy(), {"capture", "controller"});
  s.onSpareExit("capture", kCrash, 1.0);
  s.onSpareExit("capture", kCrash, 2.0);
  const std::string why = s.onSpareExit("capture", kCrash, 3.0);  // 3 > max_restarts 2 within 10 s
  EXPECT_NE(why.find("standby off"), std::string::npos) << why;
  EXPECT_FALSE(s.enabled("capture"));
  EXPECT_FALSE(s.shouldStart("capture", false, false, 100).start);
  EXPECT_TRUE(s.enabled("controller"));
}

TEST(StandbyPolicy, SpareFailuresOutsideThePeriodAreForgotten) {
  StandbyPolicy s(policy(), {"capture"});
  s.onSpareExit("capture", kCrash, 1.0);
  s.onSpareExit("capture", kCrash, 2.0);
  s.onSpareExit("capture", kCrash, 20.0);  // the first two are > period_s old
  EXPECT_TRUE(s.enabled("capture"));
}

TEST(StandbyPolicy, ASpareWithABadConfigTurnsStandbyOffAtOnce) {
  StandbyPolicy s(policy(), {"projector"});
  const std::string why = s.onSpareExit("projector", {false, 2, "exit 2"}, 1.0);
  EXPECT_NE(why.find("code 2"), std::string::npos) << why;
  EXPECT_FALSE(s.enabled("projector"));
}

TEST(StandbyPolicy, TheFirstFailurePromotesAtOnceLaterOnesKeepTheBackoff) {
  ExitDecision first;
  first.kind = ExitDecision::Kind::kRestart;
  first.failures = 1;
  first.delay_s = 0.05;
  EXPECT_DOUBLE_EQ(StandbyPolicy::promotionDelay(first), 0.0);
  ExitDecision third = first;
  third.failures = 3;
  third.delay_s = 0.2;
  EXPECT_DOUBLE_EQ(StandbyPolicy::promotionDelay(third), 0.2);
}

TEST(StandbyPolicy, PromotionsCountAgainstTheRestartIntensityAsRestartsDo) {
  // The promotion goes through RestartPolicy like a cold restart: SAFE after max_restarts.
  RestartPolicy r(policy());
  ServiceSpec spec;
  spec.name = "controller";
  EXPECT_EQ(r.onExit(spec, kCrash, 1.0, 1.0).kind, ExitDecision::Kind::kRestart);
  EXPECT_EQ(r.onExit(spec, kCrash, 1.1, 1.0).kind, ExitDecision::Kind::kRestart);
  EXPECT_EQ(r.onExit(spec, kCrash, 1.2, 1.0).kind, ExitDecision::Kind::kSafe);
}

}  // namespace
}  // namespace stickies::supervision
