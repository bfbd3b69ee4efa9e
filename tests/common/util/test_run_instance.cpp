// run.instance derives the LCM ports and shm names of a run (util/run_instance.h):
// instance 0 is the config unchanged, an override of a derived key wins.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "util/config.h"
#include "util/run_instance.h"

using stickies::Config;
using stickies::ConfigError;

namespace {

const char* kSim =
    "lcm:\n"
    "  url: udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304\n"
    "  bulk_url: udpm://239.255.76.67:7668?ttl=0&recv_buf_size=16777216\n"
    "run: {duration_s: 5}\n"
    "transport: {mode: shm, ring: /stickies_frames}\n"
    "rig: {camera_fps: 400}\n";

std::string str(const Config& c, const std::string& key) { return c.get<std::string>(key); }

TEST(RunInstance, UrlPortMovesByTwiceTheInstance) {
  EXPECT_EQ(stickies::instanceUrl("udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304", 22),
            "udpm://239.255.76.67:7711?ttl=0&recv_buf_size=4194304");
  EXPECT_EQ(stickies::instanceUrl("udpm://239.255.76.67:7668", 1), "udpm://239.255.76.67:7670");
  EXPECT_EQ(stickies::instanceUrl("udpm://239.255.76.67:7667?ttl=0", 0), "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_THROW(stickies::instanceUrl("udpm://239.255.76.67?ttl=0", 1), std::invalid_argument);
  EXPECT_THROW(stickies::instanceUrl("udpm://239.255.76.67:76x7", 1), std::invalid_argument);
  EXPECT_THROW(stickies::instanceUrl("udpm://239.255.76.67:65535", 1), std::invalid_argument);
}

TEST(RunInstance, ShmNameGetsASuffix) {
  EXPECT_EQ(stickies::instanceShmName("/stickies_frames", 0), "/stickies_frames");
  EXPECT_EQ(stickies::instanceShmName("/stickies_frames", 7), "/stickies_frames_i7");
}

TEST(RunInstance, ZeroLeavesTheConfigAsItWas) {
  Config c = Config::parse(kSim, "sim.yaml");
  c.applyOverride("run.instance=0");
  EXPECT_EQ(str(c, "lcm.url"), "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304");
  EXPECT_EQ(str(c, "lcm.bulk_url"), "udpm://239.255.76.67:7668?ttl=0&recv_buf_size=16777216");
  EXPECT_EQ(str(c, "transport.ring"), "/stickies_frames");
  EXPECT_FALSE(c.has("rig.camera_ring"));  // the built-in default stays the reader's
}

TEST(RunInstance, DerivesEveryKeyFromTheFileOrTheDefault) {
  Config c = Config::parse(kSim, "sim.yaml");
  c.applyOverride("run.instance=3");
  EXPECT_EQ(str(c, "lcm.url"), "udpm://239.255.76.67:7673?ttl=0&recv_buf_size=4194304");
  EXPECT_EQ(str(c, "lcm.bulk_url"), "udpm://239.255.76.67:7674?ttl=0&recv_buf_size=16777216");
  EXPECT_EQ(str(c, "transport.ring"), "/stickies_frames_i3");
  EXPECT_EQ(str(c, "rig.camera_ring"), "/stickies_sim_camera_i3");
  EXPECT_EQ(c.get<int>("run.duration_s"), 5);
}

TEST(RunInstance, AnOverrideWinsBeforeOrAfter) {
  Config before = Config::parse(kSim, "sim.yaml");
  before.applyOverride("lcm.url=udpm://239.255.76.67:9000?ttl=0");
  before.applyOverride("run.instance=3");
  EXPECT_EQ(str(before, "lcm.url"), "udpm://239.255.76.67:9000?ttl=0");
  EXPECT_EQ(str(before, "lcm.bulk_url"), "udpm://239.255.76.67:7674?ttl=0&recv_buf_size=16777216");
  Config after = Config::parse(kSim, "sim.yaml");
  after.applyOverride("run.instance=3");
  after.applyOverride("transport.ring=/mine");
  EXPECT_EQ(str(after, "transport.ring"), "/mine");
  after.applyOverride("run.instance=4");  // again: from the file's values, /mine kept
  EXPECT_EQ(str(after, "transport.ring"), "/mine");
  EXPECT_EQ(str(after, "lcm.url"), "udpm://239.255.76.67:7675?ttl=0&recv_buf_size=4194304");
  EXPECT_EQ(str(after, "rig.camera_ring"), "/stickies_sim_camera_i4");
}

TEST(RunInstance, InTheFileToo) {
  const Config c = Config::parse("lcm: {url: 'udpm://239.255.76.67:7000?ttl=0'}\nrun: {instance: 1}\n", "a.yaml");
  EXPECT_EQ(str(c, "lcm.url"), "udpm://239.255.76.67:7002?ttl=0");
  const Config d = Config::parse("run: {instance: 2}\n", "b.yaml");
  EXPECT_EQ(str(d, "lcm.url"), "udpm://239.255.76.67:7671?ttl=0&recv_buf_size=4194304");
  EXPECT_EQ(str(d, "transport.ring"), "/stickies_frames_i2");
  EXPECT_FALSE(d.has("rig.camera_ring"));  // no rig: section, no sim
}

TEST(RunInstance, BadValuesNameTheFileAndKey) {
  Config c = Config::parse(kSim, "sim.yaml");
  try {
    c.applyOverride("run.instance=-1");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "sim.yaml: run.instance: must be in [0, 20000], got -1");
  }
  Config d = Config::parse(kSim, "sim.yaml");
  EXPECT_THROW(d.applyOverride("run.instance=two"), ConfigError);
  Config e = Config::parse("lcm: {url: 'udpm://239.255.76.67'}\n", "e.yaml");
  try {
    e.applyOverride("run.instance=1");
    FAIL() << "no error";
  } catch (const ConfigError& err) {
    EXPECT_EQ(std::string(err.what()).rfind("e.yaml: lcm.url: LCM URL", 0), 0u) << err.what();
  }
}

}  // namespace
