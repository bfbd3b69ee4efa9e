// Security (label "security"; docs/reliability.md):
//  - every LCM URL stays on this machine (ttl=0) unless a config opts in to
//    several hosts with lcm.multi_host: true, in configs/, in the defaults
//    and in every script or source file that spells a URL;
//  - the supervisor starts its children without a shell.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "child_process.h"
#include "support/lcm_node.h"
#include "support/service_main.h"

namespace fs = std::filesystem;

namespace stickies {
namespace {

const fs::path kSource = STICKIES_SOURCE_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(LcmTtl, UrlTtlParsed) {
  EXPECT_EQ(support::lcmUrlTtl("udpm://239.255.76.67:7667"), 0);
  EXPECT_EQ(support::lcmUrlTtl("udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"), 0);
  EXPECT_EQ(support::lcmUrlTtl("udpm://239.255.76.67:7667?recv_buf_size=4194304&ttl=1"), 1);
  EXPECT_EQ(support::lcmUrlTtl("udpm://239.255.76.67:7667?ttl=32"), 32);
  EXPECT_EQ(support::lcmUrlTtl("udpm://239.255.76.67:7667?ttl=x"), 255);  // unreadable: the worst
}

TEST(LcmTtl, DefaultsAreLocal) {
  const support::LcmUrls d;
  EXPECT_EQ(support::lcmUrlTtl(d.control), 0);
  EXPECT_EQ(support::lcmUrlTtl(d.bulk), 0);
  const support::LcmUrls parsed = support::parseLcmUrls(Config::parse("{}", "<empty>"), nullptr);
  EXPECT_EQ(parsed.control, d.control);
}

// LCM's convention: LCM_DEFAULT_URL names the URL when the config does not.
TEST(LcmTtl, LcmDefaultUrlUsedWhenLcmUrlUnset) {
  const Config none = Config::parse("lcm: {bulk_url: 'udpm://239.255.76.67:7670?ttl=0'}", "none.yaml");
  EXPECT_EQ(support::parseLcmUrls(none, "udpm://239.255.76.67:7669?ttl=0").control, "udpm://239.255.76.67:7669?ttl=0");
  EXPECT_EQ(support::parseLcmUrls(none, "").control, support::LcmUrls{}.control);  // empty: unset
  const Config set = Config::parse("lcm: {url: 'udpm://239.255.76.67:7671?ttl=0'}", "set.yaml");
  EXPECT_EQ(support::parseLcmUrls(set, "udpm://239.255.76.67:7669?ttl=0").control, "udpm://239.255.76.67:7671?ttl=0");
  // The one-argument form reads the environment.
  ::setenv("LCM_DEFAULT_URL", "udpm://239.255.76.67:7673?ttl=0", 1);
  const std::string from_env = support::parseLcmUrls(none).control;
  ::unsetenv("LCM_DEFAULT_URL");
  EXPECT_EQ(from_env, "udpm://239.255.76.67:7673?ttl=0");
}

// The ttl guard checks the URL used, wherever it came from.
TEST(LcmTtl, LcmDefaultUrlAboveTtlZeroNeedsTheOptInToo) {
  const Config none = Config::parse("{}", "none.yaml");
  try {
    support::parseLcmUrls(none, "udpm://239.255.76.67:7667?ttl=1");
    FAIL() << "LCM_DEFAULT_URL with ttl=1 accepted without lcm.multi_host";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("LCM_DEFAULT_URL"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("multi_host"), std::string::npos) << e.what();
  }
  const Config opted = Config::parse("lcm: {multi_host: true}", "opted.yaml");
  EXPECT_EQ(support::parseLcmUrls(opted, "udpm://239.255.76.67:7667?ttl=1").control, "udpm://239.255.76.67:7667?ttl=1");
  // A config's own ttl=0 URL wins over a wide variable: nothing to refuse.
  const Config local = Config::parse("lcm: {url: 'udpm://239.255.76.67:7667?ttl=0'}", "local.yaml");
  EXPECT_NO_THROW(support::parseLcmUrls(local, "udpm://239.255.76.67:7667?ttl=5"));
}

TEST(LcmTtl, TtlAboveZeroNeedsTheMultiHostOptIn) {
  const Config bad = Config::parse("lcm: {url: 'udpm://239.255.76.67:7667?ttl=1'}", "bad.yaml");
  try {
    support::parseLcmUrls(bad);
    FAIL() << "ttl=1 without lcm.multi_host accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lcm.url"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("multi_host"), std::string::npos) << e.what();
  }
  const Config bulk = Config::parse("lcm: {bulk_url: 'udpm://239.255.76.67:7668?ttl=2'}", "bulk.yaml");
  EXPECT_THROW(support::parseLcmUrls(bulk), ConfigError);
  const Config ok = Config::parse("lcm: {multi_host: true, url: 'udpm://239.255.76.67:7667?ttl=1'}", "ok.yaml");
  EXPECT_EQ(support::lcmUrlTtl(support::parseLcmUrls(ok).control), 1);
}

// Every config the project ships loads, and only with the opt-in may it leave the machine.
TEST(LcmTtl, ShippedConfigsLocalUnlessOptedIn) {
  int n = 0, multi = 0;
  for (const auto& e : fs::recursive_directory_iterator(kSource / "configs")) {
    if (e.path().extension() != ".yaml") continue;
    const Config c = support::loadConfig({e.path().string()}, {});
    if (!c.has("lcm") && !c.has("services")) continue;  // rig.yaml, tracking.yaml: fragments without URLs
    ++n;
    support::LcmUrls u;
    EXPECT_NO_THROW(u = support::parseLcmUrls(c)) << e.path();
    const bool opted = c.sectionOr("lcm").get<bool>("multi_host", false);
    multi += opted;
    if (!opted) {
      EXPECT_EQ(support::lcmUrlTtl(u.control), 0) << e.path();
      EXPECT_EQ(support::lcmUrlTtl(u.bulk), 0) << e.path();
    }
  }
  EXPECT_GE(n, 3);
  EXPECT_EQ(multi, 1) << "only configs/two_hosts.yaml opts in to several hosts";
}

// Scripts, sources, tests, docs' command lines: any spelled-out ttl above 0
// must be in a file that names the opt-in (lcm.multi_host) next to it.
TEST(LcmTtl, NoSourceOrScriptSpellsTtlAboveZero) {
  const std::regex ttl(R"(ttl=([0-9]+))");
  int scanned = 0;
  for (const char* dir : {"scripts", "services", "common", "tests", "configs", ".ci"}) {
    if (!fs::exists(kSource / dir)) continue;
    for (const auto& e : fs::recursive_directory_iterator(kSource / dir)) {
      if (!e.is_regular_file() || e.file_size() > 2'000'000) continue;
      if (e.path().filename() == "test_security.cpp") continue;  // this file spells bad URLs on purpose
      const std::string text = slurp(e.path());
      ++scanned;
      for (auto it = std::sregex_iterator(text.begin(), text.end(), ttl); it != std::sregex_iterator(); ++it) {
        if (std::stoi((*it)[1]) == 0) continue;
        EXPECT_NE(text.find("multi_host: true"), std::string::npos)
            << e.path() << ": '" << it->str() << "' without lcm.multi_host";
      }
    }
  }
  EXPECT_GT(scanned, 50);
}

// The supervisor's children: execv of the argv as given, never /bin/sh -c.
TEST(ChildProcess, NoShellBetweenConfigAndExec) {
  const fs::path marker = fs::temp_directory_path() / ("stk_sk_shell_" + std::to_string(getpid()));
  fs::remove(marker);
  // A shell would run the touch; execv hands the string to echo as one argument.
  supervisor::ChildProcess echo("echo", {"/bin/echo", "x; touch " + marker.string() + "; $(touch " + marker.string() +
                                                         ") `touch " + marker.string() + "`"});
  std::string err;
  ASSERT_TRUE(echo.start(&err)) << err;
  for (int i = 0; i < 500 && !echo.poll(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(echo.exitedCleanly()) << echo.exitReason();
  EXPECT_FALSE(fs::exists(marker)) << "a shell ran the argv";
  // A command line in argv[0] is not split into words: there is no such file.
  supervisor::ChildProcess line("line", {"/bin/touch " + marker.string()});
  EXPECT_FALSE(line.start(&err));
  EXPECT_NE(err.find("cannot execute"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(marker));
}

// And the supervisor's own source starts nothing through a shell.
TEST(ChildProcess, SupervisorSourceHasNoShellCalls) {
  for (const char* f : {"services/supervisor/main.cpp", "services/supervisor/child_process.cpp",
                        "services/supervisor/reinit_driver.cpp", "services/supervisor/resume_keeper.cpp"}) {
    const std::string text = slurp(kSource / f);
    ASSERT_FALSE(text.empty()) << f;
    for (const char* call : {"system(", "popen(", "\"/bin/sh\"", "execlp(", "execvp("})
      EXPECT_EQ(text.find(call), std::string::npos) << f << " calls " << call;
  }
}

}  // namespace
}  // namespace stickies
