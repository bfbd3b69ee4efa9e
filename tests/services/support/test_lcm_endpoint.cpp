// support::LcmEndpoint with the local bus: every message arrives once (the
// second copy, by the other path, is dropped), in order, and the steady
// publish/receive path allocates nothing. Real LCM on loopback (port 8061,
// ttl=0) and a bus directory of its own.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "stickies/mode_t.hpp"
#include "support/clock.h"
#include "support/lcm_node.h"
#include "util/alloc_counter.h"

using stickies::heapAllocations;
using stickies::heapAllocationsCounted;
namespace support = stickies::support;
using Mode = stickies::mode_t;

namespace {

const std::string kUrl = "udpm://239.255.76.67:8061?ttl=0&recv_buf_size=4194304";

std::string freshDir(const std::string& name) {
  const std::string d = "/tmp/stk_ep_" + name + "_" + std::to_string(::getpid());
  std::filesystem::remove_all(d);
  return d;
}

Mode modeMsg(int64_t id) {
  Mode m{};
  m.utime = 1000 + id;
  m.request_id = id;
  m.source = "a source name longer than the small string buffer";
  m.mode = Mode::MODE_TRACK;
  return m;
}

/// Publishes ids [from, to) and keeps handling until all arrived and 100 ms
/// passed without a message (so that late second copies are seen too).
void exchange(support::LcmEndpoint& pub, support::LcmEndpoint& sub, const std::string& ch, int64_t from, int64_t to,
              std::vector<int64_t>& got) {
  for (int64_t i = from; i < to; ++i) {
    ASSERT_TRUE(pub.publish(ch, modeMsg(i)));
    sub.handle(0);
    if (i % 20 == 0) ::usleep(2000);  // a steady stream, not one burst
  }
  int64_t quiet_since = support::monoUs();
  const int64_t give_up = quiet_since + 5000000;
  while (support::monoUs() < give_up) {
    if (sub.handle(10) > 0) quiet_since = support::monoUs();
    if (static_cast<int64_t>(got.size()) >= to && support::monoUs() - quiet_since > 100000) break;
  }
}

}  // namespace

TEST(LcmEndpoint, LocalBusDeliversEveryMessageOnceInOrder) {
  const std::string dir = freshDir("once");
  support::LcmEndpoint pub(kUrl, dir), sub(kUrl, dir);
  ASSERT_NE(pub.localBus(), nullptr);
  std::vector<int64_t> got;
  sub.subscribe<Mode>("STK_EP_ONCE", [&](const Mode& m, int64_t) { got.push_back(m.request_id); });
  exchange(pub, sub, "STK_EP_ONCE", 0, 300, got);
  ASSERT_EQ(got.size(), 300u);
  for (int64_t i = 0; i < 300; ++i) EXPECT_EQ(got[static_cast<size_t>(i)], i);
  // Both paths carried (nearly) every message; the filter dropped the copies.
  EXPECT_GT(sub.duplicatesDropped(), 250u);
  EXPECT_GT(pub.localBus()->counters().sent, 250u);
  std::filesystem::remove_all(dir);
}

TEST(LcmEndpoint, ReceiverWithoutBusGetsEverythingOverLcm) {
  const std::string dir = freshDir("nobus");
  support::LcmEndpoint pub(kUrl, dir), sub(kUrl, "off");
  EXPECT_EQ(sub.localBus(), nullptr);
  std::vector<int64_t> got;
  sub.subscribe<Mode>("STK_EP_NOBUS", [&](const Mode& m, int64_t) { got.push_back(m.request_id); });
  exchange(pub, sub, "STK_EP_NOBUS", 0, 100, got);
  ASSERT_EQ(got.size(), 100u);
  EXPECT_EQ(sub.duplicatesDropped(), 0u);
  std::filesystem::remove_all(dir);
}

TEST(LcmEndpoint, SteadyPublishAndReceiveAllocateNothing) {
  if (!heapAllocationsCounted()) GTEST_SKIP() << "allocation counting is off in this build (sanitizers)";
  const std::string dir = freshDir("alloc");
  support::LcmEndpoint pub(kUrl, dir), sub(kUrl, dir);
  std::vector<int64_t> got;
  got.reserve(1000);
  sub.subscribe<Mode>("STICKIES_EP_ALLOCATIONS", [&](const Mode& m, int64_t) { got.push_back(m.request_id); });
  exchange(pub, sub, "STICKIES_EP_ALLOCATIONS", 0, 50, got);  // warm-up: first use of the channel
  ASSERT_EQ(got.size(), 50u);
  // As a service does it: the channel name and the message are kept, only
  // the fields change.
  const std::string channel = "STICKIES_EP_ALLOCATIONS";
  Mode m = modeMsg(0);
  int64_t in_publish = 0;
  const int64_t before = heapAllocations();
  for (int64_t i = 50; i < 250; ++i) {
    m.request_id = i;
    m.utime = 1000 + i;
    const int64_t p0 = heapAllocations();
    ASSERT_TRUE(pub.publish(channel, m));
    in_publish += heapAllocations() - p0;
    sub.handle(0);
    if (i % 20 == 0) ::usleep(2000);  // a steady stream, not one burst
  }
  for (int k = 0; k < 500 && got.size() < 250; ++k) sub.handle(10);
  const int64_t after = heapAllocations();
  EXPECT_EQ(in_publish, 0) << "allocations in publish()";
  ASSERT_EQ(got.size(), 250u);
  EXPECT_EQ(after - before, 0) << "allocations for 200 messages published and received";
  std::filesystem::remove_all(dir);
}

TEST(AllocCounter, CountsMallocAndNew) {
  if (!heapAllocationsCounted()) GTEST_SKIP() << "allocation counting is off in this build (sanitizers)";
  // Through volatile pointers: the compiler may remove a malloc/free pair.
  void* (*volatile alloc)(size_t) = &std::malloc;
  const int64_t a = heapAllocations();
  void* volatile p = alloc(100);
  const int64_t b = heapAllocations();
  std::free(p);
  std::vector<int>* volatile v = new std::vector<int>(1000);
  const int64_t c = heapAllocations();
  delete v;
  EXPECT_EQ(b - a, 1);
  EXPECT_EQ(c - b, 2);  // the vector object and its buffer
}
