// lcm.groups: a grouped channel travels on its group's URL only (a process
// on the control URL never receives its datagrams), an endpoint waits on
// every group it subscribed on and still hears the channel published on the
// control URL by a publisher that does not know the groups, the config is checked, and the groups' logs
// merge into one in time order. Real LCM on loopback (ports 8081-8093,
// ttl=0), local bus off so that LCM itself is what is tested.
#include <gtest/gtest.h>

#include <lcm/eventlog.h>
#include <lcm/lcm-cpp.hpp>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include "stickies/mode_t.hpp"
#include "support/clock.h"
#include "support/event_log_merge.h"
#include "support/lcm_node.h"
#include "supervision/recording.h"
#include "util/config.h"

namespace support = stickies::support;
using stickies::Config;
using stickies::ConfigError;
using Mode = stickies::mode_t;

namespace {

const std::string kControl = "udpm://239.255.76.67:8081?ttl=0&recv_buf_size=4194304";
const std::string kGroupUrl = "udpm://239.255.76.67:8083?ttl=0&recv_buf_size=4194304";
const std::string kHot0 = "STK_GR_HOT0", kHot1 = "STK_GR_HOT1", kHot2 = "STK_GR_HOT2", kHot3 = "STK_GR_HOT3";
const std::string kCold0 = "STK_GR_COLD0", kCold1 = "STK_GR_COLD1", kCold2 = "STK_GR_COLD2", kCold3 = "STK_GR_COLD3";

Mode modeMsg(int64_t id) {
  Mode m{};
  m.utime = 1000 + id;
  m.request_id = id;
  m.source = "test";
  m.mode = Mode::MODE_TRACK;
  return m;
}

/// Every channel a plain LCM instance on `url` hears, counted.
struct Listener {
  explicit Listener(const std::string& url) : lcm(url) {
    lcm_subscribe(lcm.getUnderlyingLCM(), ".*", &Listener::onMessage, this);
  }
  static void onMessage(const lcm_recv_buf_t*, const char* channel, void* user) {
    static_cast<Listener*>(user)->channels.emplace_back(channel);
  }
  void handleFor(int64_t us) {
    const int64_t end = support::monoUs() + us;
    while (support::monoUs() < end) lcm.handleTimeout(5);
  }
  int count(const std::string& ch) const {
    int n = 0;
    for (const auto& c : channels) n += c == ch;
    return n;
  }
  lcm::LCM lcm;
  std::vector<std::string> channels;
};

/// Each test its own channel names: ctest runs the tests of this file as
/// parallel processes on the same ports.
struct GroupsSet {
  explicit GroupsSet(const std::string& hot, const std::string& control = kControl, const std::string& group = kGroupUrl) {
    support::LcmEndpoint::setDefaultGroups(control, {{group, {hot}}});
  }
  ~GroupsSet() { support::LcmEndpoint::setDefaultGroups("", {}); }
};

}  // namespace

TEST(LcmGroups, GroupedChannelTravelsOnItsGroupOnly) {
  // Ports of its own: it counts every datagram, and with this file's other
  // tests on the same ports in parallel some went missing (not explained yet).
  const std::string control = "udpm://239.255.76.67:8091?ttl=0&recv_buf_size=4194304";
  const std::string group = "udpm://239.255.76.67:8093?ttl=0&recv_buf_size=4194304";
  GroupsSet groups(kHot0, control, group);
  Listener on_control(control), on_group(group);
  support::LcmEndpoint pub(control, "off");
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(pub.publish(kHot0, modeMsg(i)));
    ASSERT_TRUE(pub.publish(kCold0, modeMsg(i)));
  }
  on_control.handleFor(200000);
  on_group.handleFor(200000);
  EXPECT_EQ(on_control.count(kHot0), 0);
  EXPECT_EQ(on_control.count(kCold0), 20);
  EXPECT_EQ(on_group.count(kHot0), 20);
  EXPECT_EQ(on_group.count(kCold0), 0);
}

TEST(LcmGroups, EndpointWaitsOnItsGroupsAndControlAlike) {
  GroupsSet groups(kHot1);
  support::LcmEndpoint pub(kControl, "off"), sub(kControl, "off");
  std::vector<int64_t> hot, cold;
  sub.subscribe<Mode>(kHot1, [&](const Mode& m, int64_t) { hot.push_back(m.request_id); });
  sub.subscribe<Mode>(kCold1, [&](const Mode& m, int64_t) { cold.push_back(m.request_id); });
  pollfd fds[support::LcmEndpoint::kMaxPollFds];
  EXPECT_EQ(sub.pollFds(fds), 2);  // the control URL and the one group
  for (int64_t i = 0; i < 50; ++i) {
    ASSERT_TRUE(pub.publish(kHot1, modeMsg(i)));
    // handle() must wake for a group's message: a long timeout would fail the deadline below.
    const int64_t t0 = support::monoUs();
    while (static_cast<int64_t>(hot.size()) <= i && support::monoUs() - t0 < 1000000) sub.handle(1000);
    ASSERT_EQ(static_cast<int64_t>(hot.size()), i + 1);
    EXPECT_LT(support::monoUs() - t0, 500000);
    ASSERT_TRUE(pub.publish(kCold1, modeMsg(i)));
    const int64_t t1 = support::monoUs();
    while (static_cast<int64_t>(cold.size()) <= i && support::monoUs() - t1 < 1000000) sub.wait(1000000);
    ASSERT_EQ(static_cast<int64_t>(cold.size()), i + 1);
  }
  for (int64_t i = 0; i < 50; ++i) EXPECT_EQ(hot[static_cast<size_t>(i)], i);
}

TEST(LcmGroups, PublisherThatDoesNotKnowTheGroupsStillReachesTheSubscriber) {
  GroupsSet groups(kHot2);
  support::LcmEndpoint sub(kControl, "off");
  std::vector<int64_t> got;
  sub.subscribe<Mode>(kHot2, [&](const Mode& m, int64_t) { got.push_back(m.request_id); });
  lcm::LCM raw(kControl);  // lcm-logplayer, a peer without lcm.groups
  for (int64_t i = 0; i < 20; ++i) {
    const Mode m = modeMsg(i);
    ASSERT_EQ(raw.publish(kHot2, &m), 0);
  }
  const int64_t t0 = support::monoUs();
  while (got.size() < 20 && support::monoUs() - t0 < 2000000) sub.handle(50);
  ASSERT_EQ(got.size(), 20u);
  for (int64_t i = 0; i < 20; ++i) EXPECT_EQ(got[static_cast<size_t>(i)], i);
}

TEST(LcmGroups, SubscriberOfControlOnlyNeverJoinsAGroup) {
  GroupsSet groups(kHot3);
  support::LcmEndpoint sub(kControl, "off");
  sub.subscribe<Mode>(kCold3, [](const Mode&, int64_t) {});
  pollfd fds[support::LcmEndpoint::kMaxPollFds];
  EXPECT_EQ(sub.pollFds(fds), 1);
  support::LcmEndpoint other("udpm://239.255.76.67:8085?ttl=0", "off");  // not the control URL: no groups
  other.subscribe<Mode>(kHot3, [](const Mode&, int64_t) {});
  EXPECT_EQ(other.pollFds(fds), 1);
}

TEST(LcmGroups, ConfigGivesEachGroupTheControlUrlOnAnotherPort) {
  const Config c = Config::parse(
      "lcm: {url: 'udpm://239.255.76.67:7667?ttl=0', groups: [{port_offset: 12000, channels: [A, B]}, "
      "{port_offset: 13000, channels: [C]}]}",
      "g.yaml");
  const support::LcmUrls u = support::parseLcmUrls(c, nullptr);
  ASSERT_EQ(u.groups.size(), 2u);
  EXPECT_EQ(u.groups[0].url, "udpm://239.255.76.67:19667?ttl=0");
  EXPECT_EQ(u.groups[0].channels, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(u.groups[1].url, "udpm://239.255.76.67:20667?ttl=0");
  EXPECT_TRUE(support::parseLcmUrls(Config::parse("lcm: {}", "n.yaml"), nullptr).groups.empty());
}

TEST(LcmGroups, BadGroupsAreConfigErrorsNamingTheKey) {
  const auto bad = [](const std::string& groups, const std::string& expect) {
    try {
      support::parseLcmUrls(Config::parse("lcm: {groups: " + groups + "}", "g.yaml"), nullptr);
      ADD_FAILURE() << groups << ": no error";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  };
  bad("[{port_offset: 10, channels: [A]}, {port_offset: 20, channels: [A]}]", "A is in two groups");
  bad("[{port_offset: 10, channels: [A]}, {port_offset: 10, channels: [B]}]", "two groups on");
  bad("[{port_offset: 0, channels: [A]}]", "port_offset");
  bad("[{port_offset: 60000, channels: [A]}]", "port_offset");
  bad("[{port_offset: 10, channels: []}]", "channels");
  bad("[{port_offset: 10, channel: [A]}]", "channel");
  bad("[{channels: [A]}]", "port_offset");
  std::string many = "[";
  for (int i = 1; i <= 13; ++i) many += "{port_offset: " + std::to_string(i * 10) + ", channels: [C" + std::to_string(i) + "]},";
  bad(many + "]", "more than 12 groups");
}

TEST(LcmGroups, LoggersRecordEveryGroup) {
  const auto l = stickies::supervision::loggerCommands("lcm-logger", "udpm://a:1", "udpm://a:2", "/tmp/run", {},
                                                        {"udpm://a:11", "udpm://a:13"});
  ASSERT_EQ(l.size(), 4u);
  EXPECT_EQ(l[2].name, "logger_g0");
  EXPECT_EQ(l[3].name, "logger_g1");
  EXPECT_NE(l[3].argv[1].find("udpm://a:13"), std::string::npos);
  EXPECT_EQ(l[3].argv.back(), "/tmp/run/loop.g1.lcmlog");
}

namespace {
void writeLog(const std::string& path, const std::vector<std::pair<int64_t, std::string>>& events) {
  lcm_eventlog_t* l = lcm_eventlog_create(path.c_str(), "w");
  ASSERT_NE(l, nullptr);
  int64_t n = 0;
  for (const auto& [t, ch] : events) {
    lcm_eventlog_event_t e{};
    e.eventnum = n++;
    e.timestamp = t;
    e.channellen = static_cast<int32_t>(ch.size());
    e.channel = const_cast<char*>(ch.c_str());
    std::string data = ch + std::to_string(t);
    e.datalen = static_cast<int32_t>(data.size());
    e.data = data.data();
    ASSERT_EQ(lcm_eventlog_write_event(l, &e), 0);
  }
  lcm_eventlog_destroy(l);
}
}  // namespace

TEST(EventLogMerge, MergesInTimeOrderIntoTheFirstLog) {
  const std::string dir = "/tmp/stk_merge_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  writeLog(dir + "/a.lcmlog", {{10, "A"}, {30, "A"}, {50, "A"}});
  writeLog(dir + "/b.lcmlog", {{20, "B"}, {30, "B"}, {60, "B"}});
  std::string err;
  ASSERT_TRUE(support::mergeEventLogs({dir + "/a.lcmlog", dir + "/b.lcmlog", dir + "/missing.lcmlog"},
                                      dir + "/a.lcmlog", &err))
      << err;
  lcm_eventlog_t* l = lcm_eventlog_create((dir + "/a.lcmlog").c_str(), "r");
  ASSERT_NE(l, nullptr);
  std::vector<std::string> got;
  int64_t expect_num = 0;
  while (lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(l)) {
    EXPECT_EQ(e->eventnum, expect_num++);
    got.push_back(std::string(e->channel, static_cast<size_t>(e->channellen)) + std::to_string(e->timestamp) + "=" +
                  std::string(static_cast<const char*>(e->data), static_cast<size_t>(e->datalen)));
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(l);
  EXPECT_EQ(got, (std::vector<std::string>{"A10=A10", "B20=B20", "A30=A30", "B30=B30", "A50=A50", "B60=B60"}));
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.lcmlog.merging"));
  std::filesystem::remove_all(dir);
}

TEST(EventLogMerge, UnwritableOutputIsAnError) {
  std::string err;
  EXPECT_FALSE(support::mergeEventLogs({}, "/nonexistent-dir/x.lcmlog", &err));
  EXPECT_NE(err.find("/nonexistent-dir"), std::string::npos);
}
