// parseLoopMode (common/util/loop_mode.h): every process reads lock-step or
// real time from the config the same way, and a hardware config (no rig
// section) runs in real time.
#include <gtest/gtest.h>

#include "util/loop_mode.h"

namespace stickies {
namespace {

LoopMode modeOf(const std::string& yaml) { return parseLoopMode(Config::parse(yaml, "test.yaml")); }

TEST(LoopMode, TheRigSectionDecides) {
  EXPECT_EQ(modeOf("capture: {backend: aravis}\nprojector: {backend: usb}\n"), LoopMode::kRealtime)
      << "no rig and a real camera: real devices";
  EXPECT_EQ(modeOf("projector: {backend: usb}\n"), LoopMode::kLockstep) << "the sim camera is the default backend";
  EXPECT_EQ(modeOf("capture: {backend: aravis}\nrig: {clock: lockstep}\n"), LoopMode::kLockstep)
      << "the Aravis fake camera fed by rig_sim";
  EXPECT_EQ(modeOf("rig: {camera_fps: 400}\n"), LoopMode::kLockstep) << "the simulator's default";
  EXPECT_EQ(modeOf("rig: {clock: lockstep}\n"), LoopMode::kLockstep);
  EXPECT_EQ(modeOf("rig: {clock: realtime}\n"), LoopMode::kRealtime);
  EXPECT_STREQ(toString(LoopMode::kLockstep), "lockstep");
  EXPECT_STREQ(toString(LoopMode::kRealtime), "realtime");
}

TEST(LoopMode, ABadClockNamesTheFileAndTheKey) {
  try {
    modeOf("rig: {clock: wallclock}\n");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("test.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("rig.clock"), std::string::npos) << m;
    EXPECT_NE(m.find("wallclock"), std::string::npos) << m;
  }
}

TEST(LoopMode, TheRepositorysConfigs) {
  const std::string dir = STICKIES_SOURCE_DIR "/configs/";
  EXPECT_EQ(parseLoopMode(Config::load(dir + "sim.yaml")), LoopMode::kLockstep);
  EXPECT_EQ(parseLoopMode(Config::load(dir + "two_hosts.yaml")), LoopMode::kLockstep);
  // The Basler + DMD rig: its projector's watchdog_ms must stay on.
  EXPECT_EQ(parseLoopMode(Config::load(dir + "hardware/basler_acA640-750um.yaml")), LoopMode::kRealtime);
}

}  // namespace
}  // namespace stickies
