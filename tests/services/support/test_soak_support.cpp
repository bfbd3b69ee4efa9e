// The soak's injection points and publish counters (services/support;
// scripts/soak reads the counters' file format, so it is pinned here).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "support/fault_injection.h"
#include "support/publish_counts.h"

namespace fs = std::filesystem;

namespace stickies::support {
namespace {

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("stk_sk_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<char> readAll(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

uint64_t countOf(const std::vector<char>& data, const std::string& channel) {
  for (int k = 0; k < PublishCounts::kMaxChannels; ++k) {
    const size_t off = 256 + 64 * static_cast<size_t>(k);
    if (off + 64 > data.size()) break;
    if (channel == std::string(data.data() + off)) {
      uint64_t c = 0;
      std::memcpy(&c, data.data() + off + 56, 8);
      return c;
    }
  }
  return 0;
}

TEST(PublishCounts, FileLayoutAndCounts) {
  const fs::path d = tempDir("counts");
  {
    PublishCounts c(d.string(), "svc", "udpm://239.255.76.67:8020?ttl=0");
    for (int i = 0; i < 5; ++i) c.count("A");
    c.count("B_CHANNEL");
  }
  std::vector<fs::path> files(fs::directory_iterator(d), fs::directory_iterator{});
  ASSERT_EQ(files.size(), 1u);
  EXPECT_NE(files[0].filename().string().find("svc." + std::to_string(getpid()) + "."), std::string::npos);
  const auto data = readAll(files[0]);
  ASSERT_EQ(data.size(), 256u + 64u * PublishCounts::kMaxChannels);
  EXPECT_EQ(std::string(data.data()), "udpm://239.255.76.67:8020?ttl=0");
  EXPECT_EQ(countOf(data, "A"), 5u);
  EXPECT_EQ(countOf(data, "B_CHANNEL"), 1u);
  EXPECT_EQ(countOf(data, "C"), 0u);
  fs::remove_all(d);
}

TEST(PublishCounts, SurviveKill9) {
  const fs::path d = tempDir("kill");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    PublishCounts c(d.string(), "victim", "u");
    for (int i = 0; i < 1000; ++i) c.count("X");
    raise(SIGKILL);  // no destructor, no munmap, no exit handlers
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  std::vector<fs::path> files(fs::directory_iterator(d), fs::directory_iterator{});
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(countOf(readAll(files[0]), "X"), 1000u);
  fs::remove_all(d);
}

TEST(PublishCounts, DisabledWithoutADir) {
  const fs::path d = fs::temp_directory_path() / ("stickies-counts-off-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const fs::path cwd = fs::current_path();
  fs::current_path(d);  // a relative path, had one been built from "", would land here
  {
    PublishCounts c("", "svc", "u");
    for (int i = 0; i < 100; ++i) c.count("A");
  }
  fs::current_path(cwd);
  EXPECT_TRUE(fs::is_empty(d)) << "an empty lcm.publish_counts_dir wrote a file";
  EXPECT_TRUE(PublishCounts::readDir(d.string()).empty());
  fs::remove_all(d);
}

TEST(PublishCounts, ReadDirSumsEveryFileAndRejectsAForeignOne) {
  const fs::path d = fs::temp_directory_path() / ("stickies-counts-read-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  {
    PublishCounts a(d.string(), "svc", "udpm://x:1");
    PublishCounts b(d.string(), "svc", "udpm://x:2");
    for (int i = 0; i < 3; ++i) a.count("A");
    b.count("B");
  }
  auto counts = PublishCounts::readDir(d.string());
  ASSERT_EQ(counts.size(), 2u);
  std::sort(counts.begin(), counts.end(), [](const auto& x, const auto& y) { return x.channel < y.channel; });
  EXPECT_EQ(counts[0].channel, "A");
  EXPECT_EQ(counts[0].url, "udpm://x:1");
  EXPECT_EQ(counts[0].count, 3u);
  EXPECT_EQ(counts[1].channel, "B");
  EXPECT_EQ(counts[1].count, 1u);
  std::ofstream(d / "bogus.counts") << "short";
  try {
    PublishCounts::readDir(d.string());
    ADD_FAILURE() << "a truncated counts file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bogus.counts"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}

TEST(FaultInjection, OffByDefaultThenSwitchedBySignals) {
  EXPECT_FALSE(faults::active());
  // faults.enabled false: no handlers, nothing active.
  faults::configure(Config::parse("{}", "<empty>"));
  EXPECT_FALSE(faults::active());
  faults::configure(Config::parse("faults: {enabled: true, drop_fraction: 1.0, delay_fraction: 1.0, delay_ms: 0}",
                                  "f.yaml"));
  EXPECT_FALSE(faults::active());  // enabled means: listening for the signals
  raise(SIGRTMIN + 3);             // gone
  EXPECT_TRUE(faults::active());
  const uint64_t d0 = faults::dropped();
  EXPECT_TRUE(faults::intercept());
  EXPECT_EQ(faults::dropped(), d0 + 1);
  raise(SIGRTMIN + 1);  // drop, fraction 1
  EXPECT_TRUE(faults::intercept());
  raise(SIGRTMIN + 2);  // delay (0 ms), fraction 1: delivered
  const uint64_t l0 = faults::delayed();
  EXPECT_FALSE(faults::intercept());
  EXPECT_EQ(faults::delayed(), l0 + 1);
  raise(SIGRTMIN + 4);  // off
  EXPECT_FALSE(faults::active());
}

TEST(FaultInjection, BadValuesNameTheKey) {
  try {
    faults::configure(Config::parse("faults: {enabled: true, drop_fraction: 1.5}", "f.yaml"));
    FAIL() << "drop_fraction 1.5 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("faults.drop_fraction"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stickies::support
