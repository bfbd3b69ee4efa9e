// What a recorded run starts (common/supervision/recording.h).
#include <gtest/gtest.h>

#include "supervision/recording.h"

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
  const Command a = analyzeCommand("/b", "/tmp/run", "/c.yaml", {"x=1"});
  EXPECT_EQ(a.argv, (std::vector<std::string>{"/b/stickies-analyze", "/tmp/run/loop.lcmlog", "--config", "/c.yaml",
                                              "--out", "/tmp/run", "--set", "x=1"}));
}

}  // namespace
}  // namespace stickies::supervision
