// What a recorded run starts (common/supervision/recording.h).
#include <gtest/gtest.h>

#include "supervision/recording.h"
#include "supervision/supervisor_config.h"

namespace stickies::supervision {
namespace {

TEST(Recording, LoggerUrlGetsAtLeast32MBOfReceiveBuffer) {
  EXPECT_EQ(loggerUrl("udpm://239.255.76.67:7667?ttl=0"), "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=33554432");
  EXPECT_EQ(loggerUrl("udpm://239.255.76.67:7667"), "udpm://239.255.76.67:7667?recv_buf_size=33554432");
  EXPECT_EQ(loggerUrl("udpm://a:1?recv_buf_size=1000&ttl=0"), "udpm://a:1?recv_buf_size=33554432&ttl=0");
  EXPECT_EQ(loggerUrl("udpm://a:1?recv_buf_size=67108864"), "udpm://a:1?recv_buf_size=67108864");
  EXPECT_EQ(loggerUrl("udpm://a:1?recv_buf_size=lots"), "udpm://a:1?recv_buf_size=33554432");
}

TEST(Recording, TwoLoggersAndTheAnalyzer) {
  const auto l = loggerCommands("/usr/bin/lcm-logger", "udpm://a:1", "udpm://a:2", "/tmp/run");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].name, "logger");
  EXPECT_EQ(l[0].argv, (std::vector<std::string>{"/usr/bin/lcm-logger", "--lcm-url=udpm://a:1?recv_buf_size=33554432",
                                                 "-f", "-q", "-m", "4000", "/tmp/run/loop.lcmlog"}));
  EXPECT_EQ(l[1].argv.back(), "/tmp/run/frames.lcmlog");
  const Command a = analyzeCommand("/b", "/tmp/run", {"/c.yaml"}, {"x=1"});
  EXPECT_EQ(a.argv, (std::vector<std::string>{"/b/stickies-analyze", "/tmp/run/loop.lcmlog", "--config", "/c.yaml",
                                              "--out", "/tmp/run", "--set", "x=1"}));
  // Layers reach the analyzer in the order the run used them.
  const Command two = analyzeCommand("/b", "/tmp/run", {"/base.yaml", "/top.yaml"}, {});
  EXPECT_EQ(two.argv, (std::vector<std::string>{"/b/stickies-analyze", "/tmp/run/loop.lcmlog", "--config",
                                                "/base.yaml", "--config", "/top.yaml", "--out", "/tmp/run"}));
}

// run.logger_split_mb / run.logger_rotate: lcm-logger's own rotation flags.
TEST(Recording, LoggerRotationFlags) {
  LoggerRotation keep3;
  keep3.split_mb = 512;
  keep3.rotate = 3;
  const auto r = loggerCommands("lcm-logger", "udpm://a:1", "udpm://a:2", "/tmp/run", keep3);
  EXPECT_EQ(r[0].argv, (std::vector<std::string>{"lcm-logger", "--lcm-url=udpm://a:1?recv_buf_size=33554432",
                                                 "--rotate=3", "--split-mb=512", "-q", "-m", "4000",
                                                 "/tmp/run/loop.lcmlog"}));
  LoggerRotation all;
  all.split_mb = 0.5;
  const auto i = loggerCommands("lcm-logger", "udpm://a:1", "udpm://a:2", "/tmp/run", all);
  EXPECT_EQ(i[1].argv, (std::vector<std::string>{"lcm-logger", "--lcm-url=udpm://a:2?recv_buf_size=33554432", "-i",
                                                 "--split-mb=0.5", "-q", "-m", "4000", "/tmp/run/frames.lcmlog"}));
}

TEST(Recording, LoggerRotationConfig) {
  const RecordingConfig r =
      parseRecording(Config::parse("run: {out: /tmp/x, logger_split_mb: 64, logger_rotate: 4}", "r.yaml"));
  EXPECT_DOUBLE_EQ(r.rotation.split_mb, 64.0);
  EXPECT_EQ(r.rotation.rotate, 4);
  EXPECT_FALSE(parseRecording(Config::parse("run: {out: /tmp/x}", "r.yaml")).rotation.splits());
  const auto errorOf = [](const std::string& yaml) {
    try {
      parseRecording(Config::parse(yaml, "r.yaml"));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(errorOf("run: {logger_split_mb: -1}").rfind("r.yaml: run.logger_split_mb: must be >= 0", 0), 0u);
  EXPECT_EQ(errorOf("run: {logger_split_mb: 1, logger_rotate: -2}").rfind("r.yaml: run.logger_rotate: must be", 0), 0u);
  EXPECT_EQ(errorOf("run: {logger_rotate: 3}").rfind("r.yaml: run.logger_rotate: needs run.logger_split_mb", 0), 0u);
}

}  // namespace
}  // namespace stickies::supervision
