// ReinitMachine's request ids after another supervisor's (network split,
// takeover, hand-back): the next request is newer than any id observed, so
// trackers that heard the other one do not ignore it.
#include <gtest/gtest.h>

#include "supervision/reinit_machine.h"

namespace stickies::supervision {
namespace {

TEST(ReinitRequestIds, TheNextRequestComesAfterAnObservedOne) {
  ReinitConfig cfg;
  ReinitMachine owner(cfg, 1000);  // started first: the older id base
  const ReinitAction first = owner.onUserRequest(0.0, "user");
  ASSERT_EQ(first.kind, ReinitAction::Kind::kRequestInit);
  EXPECT_EQ(first.request_id, 1001);
  owner.observeRequestId(5000);  // a taker's request, based on its later takeover time
  owner.observeRequestId(10);    // an older one changes nothing
  const ReinitAction next = owner.onUserRequest(1.0, "user");
  ASSERT_EQ(next.kind, ReinitAction::Kind::kRequestInit);
  EXPECT_EQ(next.request_id, 5001);
  owner.observeRequestId(next.request_id);  // its own, heard back: no gap
  EXPECT_EQ(owner.onUserRequest(2.0, "user").request_id, 5002);
}

}  // namespace
}  // namespace stickies::supervision
