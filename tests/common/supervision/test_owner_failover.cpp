// Failover between hosts (common/supervision/owner_failover.h): taking over
// re-initialisation or SAFE when the owner host is silent, handing back when
// it returns, SAFE when the owner loses a loop host. Scripted times.
#include <gtest/gtest.h>

#include "supervision/owner_failover.h"

namespace stickies::supervision {
namespace {

using Kind = FailoverAction::Kind;

FailoverConfig config(OnOwnerLost p) {
  FailoverConfig c;
  c.on_owner_lost = p;
  c.owner_lost_after_s = 1.5;
  c.host_lost_safe_after_s = 5.0;
  return c;
}

/// Statuses from `host` every 0.5 s in [from, to).
void hear(OwnerFailover& f, const std::string& host, double from, double to, bool owner) {
  for (double t = from; t < to; t += 0.5) f.onStatus(host, t, owner);
}

TEST(OwnerFailover, TakesOverWhenTheOwnerIsSilentForOwnerLostAfter) {
  OwnerFailover f(config(OnOwnerLost::kTakeover), "rig", "vision", {"rig", "vision"});
  EXPECT_FALSE(f.owns());
  hear(f, "vision", 0.0, 2.01, true);  // last status at 2.0
  EXPECT_EQ(f.step(3.49).kind, Kind::kNone);
  const FailoverAction a = f.step(3.5);
  EXPECT_EQ(a.kind, Kind::kTakeOver);
  EXPECT_NE(a.why.find("host vision lost"), std::string::npos) << a.why;
  EXPECT_TRUE(f.owns());
  EXPECT_TRUE(f.tookOver());
  EXPECT_EQ(f.step(3.6).kind, Kind::kNone);  // once
}

TEST(OwnerFailover, GoesSafeInsteadWhenConfigured) {
  OwnerFailover f(config(OnOwnerLost::kSafe), "rig", "vision", {"rig", "vision"});
  hear(f, "vision", 0.0, 1.01, true);
  EXPECT_EQ(f.step(2.4).kind, Kind::kNone);
  EXPECT_EQ(f.step(2.5).kind, Kind::kSafe);
  EXPECT_FALSE(f.owns());
  EXPECT_EQ(f.step(10).kind, Kind::kNone);  // nothing after SAFE
}

TEST(OwnerFailover, AnOwnerNeverHeardIsNotLost) {
  OwnerFailover f(config(OnOwnerLost::kSafe), "rig", "vision", {"rig", "vision"});
  EXPECT_EQ(f.step(100).kind, Kind::kNone);
  hear(f, "other", 0, 10, false);  // another host's status is not the owner's
  EXPECT_EQ(f.step(100).kind, Kind::kNone);
}

TEST(OwnerFailover, AStatusResetsTheSilence) {
  OwnerFailover f(config(OnOwnerLost::kSafe), "rig", "vision", {"rig", "vision"});
  for (double t = 0; t < 20; t += 1.0) {  // statuses 1 s apart: never 1.5 s silent
    f.onStatus("vision", t, true);
    EXPECT_EQ(f.step(t + 0.99).kind, Kind::kNone) << t;
  }
}

TEST(OwnerFailover, TheTakerHandsBackWhenTheConfiguredOwnerClaimsAgain) {
  OwnerFailover f(config(OnOwnerLost::kTakeover), "rig", "vision", {"rig", "vision"});
  f.onStatus("vision", 0, true);
  ASSERT_EQ(f.step(2.0).kind, Kind::kTakeOver);
  f.onStatus("vision", 2.2, false);  // back, not (yet) owning: the taker keeps it
  EXPECT_EQ(f.step(2.3).kind, Kind::kNone);
  EXPECT_TRUE(f.owns());
  f.onStatus("vision", 2.5, true);
  const FailoverAction a = f.step(2.5);
  EXPECT_EQ(a.kind, Kind::kHandBack);
  EXPECT_FALSE(f.owns());
  EXPECT_FALSE(f.tookOver());
  // Lost again later: taken over again.
  EXPECT_EQ(f.step(4.0).kind, Kind::kTakeOver);
}

TEST(OwnerFailover, AClaimFromBeforeTheTakeoverDoesNotHandBack) {
  OwnerFailover f(config(OnOwnerLost::kTakeover), "rig", "vision", {"rig", "vision"});
  f.onStatus("vision", 1.0, true);
  ASSERT_EQ(f.step(2.5).kind, Kind::kTakeOver);
  f.onStatus("vision", 0.9, true);  // a late copy of an old status
  EXPECT_EQ(f.step(2.6).kind, Kind::kNone);
  EXPECT_TRUE(f.owns());
}

TEST(OwnerFailover, TheOwnerGoesSafeWhenALoopHostIsSilentForHostLostSafeAfter) {
  OwnerFailover f(config(OnOwnerLost::kTakeover), "rig", "rig", {"rig", "vision"});
  EXPECT_TRUE(f.owns());
  hear(f, "vision", 0, 3.01, false);  // last at 3.0
  EXPECT_EQ(f.step(7.99).kind, Kind::kNone);
  const FailoverAction a = f.step(8.0);
  EXPECT_EQ(a.kind, Kind::kSafe);
  EXPECT_NE(a.why.find("host vision lost"), std::string::npos) << a.why;
}

TEST(OwnerFailover, HostsThatRunNoServicesDoNotStopTheOwner) {
  OwnerFailover f(config(OnOwnerLost::kTakeover), "rig", "rig", {"rig", "vision"});
  f.onStatus("recorder", 0, false);
  EXPECT_EQ(f.step(100).kind, Kind::kNone);
}

TEST(OwnerFailover, NoSafeForALostHostWhenTheBudgetIsZero) {
  FailoverConfig c = config(OnOwnerLost::kTakeover);
  c.host_lost_safe_after_s = 0;
  OwnerFailover f(c, "rig", "rig", {"rig", "vision"});
  f.onStatus("vision", 0, false);
  EXPECT_EQ(f.step(1000).kind, Kind::kNone);
}

TEST(OwnerFailover, TheTakerGoesSafeWhenTheLostOwnerRanLoopServices) {
  // The vision host owned re-init and ran the trackers: taken over at 1.5 s
  // of silence, SAFE at 5 s (no tracker answers without it).
  OwnerFailover f(config(OnOwnerLost::kTakeover), "rig", "vision", {"rig", "vision"});
  f.onStatus("vision", 0, true);
  EXPECT_EQ(f.step(1.5).kind, Kind::kTakeOver);
  EXPECT_EQ(f.step(4.9).kind, Kind::kNone);
  EXPECT_EQ(f.step(5.0).kind, Kind::kSafe);
}

TEST(OwnerFailover, ANonOwnerDoesNotGoSafeForANonOwnerHost) {
  OwnerFailover f(config(OnOwnerLost::kSafe), "a", "owner", {"a", "b", "owner"});
  f.onStatus("owner", 0, true);
  f.onStatus("b", 0, false);
  for (double t = 0.5; t < 50; t += 0.5) f.onStatus("owner", t, true);
  EXPECT_EQ(f.step(50).kind, Kind::kNone);  // b silent for 50 s: the owner's business
}

}  // namespace
}  // namespace stickies::supervision
