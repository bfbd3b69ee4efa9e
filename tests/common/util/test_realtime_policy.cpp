// fifoPriority (common/util/realtime_policy.h): SCHED_FIFO only where it was
// asked for, in real time unless lock-step is named, and a bad priority is an
// error naming the key.
#include <gtest/gtest.h>

#include "util/realtime_policy.h"

namespace stickies {
namespace {

int prio(const std::string& yaml, const std::string& service = "capture") {
  return fifoPriority(Config::parse(yaml, "rt.yaml"), service);
}

TEST(RealtimePolicy, RealTimeOnlyUnlessLockstepIsAsked) {
  EXPECT_EQ(prio("rig: {clock: realtime}\n"), 0) << "off by default";
  EXPECT_EQ(prio("rig: {clock: realtime}\nrealtime: {priority: 10}\n"), 10);
  EXPECT_EQ(prio("rig: {clock: lockstep}\nrealtime: {priority: 10}\n"), 0);
  EXPECT_EQ(prio("rig: {clock: lockstep}\nrealtime: {priority: 10, lockstep: true}\n"), 10);
  EXPECT_EQ(prio("capture: {backend: aravis}\nrealtime: {priority: 20}\n"), 20) << "real devices run in real time";
}

TEST(RealtimePolicy, ServicesListLimitsIt) {
  const std::string y = "rig: {clock: realtime}\nrealtime: {priority: 10, services: [controller]}\n";
  EXPECT_EQ(prio(y, "controller"), 10);
  EXPECT_EQ(prio(y, "capture"), 0);
}

TEST(RealtimePolicy, BadPriorityNamesTheKey) {
  for (const char* y : {"realtime: {priority: 100}\n", "realtime: {priority: -1}\n"}) {
    try {
      prio(y);
      ADD_FAILURE() << y << ": no error";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("realtime.priority"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace stickies
