// transport/local_bus.h: the same-host datagram fan-out and the filter that
// drops the second copy of a message that came both ways. Each test uses its
// own directory under /tmp, so tests run in parallel.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "transport/local_bus.h"

using stickies::transport::DuplicateFilter;
using stickies::transport::LocalBus;

namespace {

std::string freshDir(const std::string& name) {
  const std::string d = "/tmp/stk_lb_" + name + "_" + std::to_string(::getpid());
  std::filesystem::remove_all(d);
  return d;
}

std::vector<uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }

}  // namespace

TEST(LocalBus, DeliversToJoinedPeersOnly) {
  const std::string dir = freshDir("deliver");
  LocalBus pub(dir), sub(dir), other(dir);
  ASSERT_TRUE(sub.join("STICKIES_SURFACE"));
  ASSERT_TRUE(other.join("STICKIES_FIDUCIAL"));
  const auto msg = bytes("hello surface");
  EXPECT_EQ(pub.publish("STICKIES_SURFACE", msg.data(), msg.size()), 1);
  LocalBus::Datagram d;
  ASSERT_TRUE(sub.receive(d));
  EXPECT_EQ(std::string(d.channel, d.channel_len), "STICKIES_SURFACE");
  EXPECT_EQ(std::vector<uint8_t>(d.data, d.data + d.size), msg);
  EXPECT_FALSE(sub.receive(d));
  EXPECT_FALSE(other.receive(d));
  std::filesystem::remove_all(dir);
}

TEST(LocalBus, DoesNotSendToItself) {
  // LCM delivers a process's own messages to it; the local copy would be a
  // second one, so the bus never sends to its own socket.
  const std::string dir = freshDir("self");
  LocalBus a(dir);
  ASSERT_TRUE(a.join("CH"));
  const auto msg = bytes("x");
  EXPECT_EQ(a.publish("CH", msg.data(), msg.size()), 0);
  LocalBus::Datagram d;
  EXPECT_FALSE(a.receive(d));
  std::filesystem::remove_all(dir);
}

TEST(LocalBus, TooLargeOrUnjoinedFallsBackToZeroPeers) {
  const std::string dir = freshDir("large");
  LocalBus pub(dir), sub(dir);
  ASSERT_TRUE(sub.join("CH"));
  std::vector<uint8_t> big(LocalBus::kMaxPayload + 1, 7);
  EXPECT_EQ(pub.publish("CH", big.data(), big.size()), 0);
  std::vector<uint8_t> max(200 * 1024, 9);  // a templates_t-sized message (~100 KB) goes by the bus
  EXPECT_EQ(pub.publish("CH", max.data(), max.size()), 1);
  LocalBus::Datagram d;
  ASSERT_TRUE(sub.receive(d));
  EXPECT_EQ(d.size, max.size());
  EXPECT_EQ(pub.publish("NOBODY", max.data(), 10), 0);
  std::filesystem::remove_all(dir);
}

TEST(LocalBus, RejectsChannelNamesThatAreNotPlain) {
  const std::string dir = freshDir("names");
  LocalBus b(dir);
  EXPECT_FALSE(b.join(""));
  EXPECT_FALSE(b.join(".*"));          // an LCM regex subscription stays LCM-only
  EXPECT_FALSE(b.join("../escape"));
  EXPECT_FALSE(b.join(".."));
  EXPECT_FALSE(b.join(std::string(256, 'A')));
  EXPECT_TRUE(b.join("STICKIES_MODE-2.x"));
  std::filesystem::remove_all(dir);
}

TEST(LocalBus, RemovesPeersThatDiedWithoutLeaving) {
  const std::string dir = freshDir("dead");
  LocalBus pub(dir, /*refresh_ms=*/0), live(dir);
  ASSERT_TRUE(live.join("CH"));
  // A peer killed with SIGKILL leaves its socket file and its link: a bound
  // socket that is closed gives ECONNREFUSED; a link to nothing, ENOENT.
  const std::string dead_sock = dir + "/sock/999999.0";
  {
    int fd = ::socket(AF_UNIX, SOCK_DGRAM, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strcpy(a.sun_path, dead_sock.c_str());
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    ::close(fd);
  }
  ASSERT_EQ(::symlink(dead_sock.c_str(), (dir + "/ch/CH/999999.0").c_str()), 0);
  ASSERT_EQ(::symlink((dir + "/sock/nothing").c_str(), (dir + "/ch/CH/999998.0").c_str()), 0);
  const auto msg = bytes("m");
  EXPECT_EQ(pub.publish("CH", msg.data(), msg.size()), 1);
  EXPECT_EQ(pub.counters().peers_removed, 2u);
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(dir + "/ch/CH/999999.0")));
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(dir + "/ch/CH/999998.0")));
  EXPECT_FALSE(std::filesystem::exists(dead_sock));
  EXPECT_EQ(pub.publish("CH", msg.data(), msg.size()), 1);
  std::filesystem::remove_all(dir);
}

TEST(LocalBus, LeavingRemovesItsEntries) {
  const std::string dir = freshDir("leave");
  LocalBus pub(dir, 0);
  {
    LocalBus sub(dir);
    ASSERT_TRUE(sub.join("CH"));
    const auto msg = bytes("m");
    EXPECT_EQ(pub.publish("CH", msg.data(), msg.size()), 1);
  }
  const auto msg = bytes("m");
  EXPECT_EQ(pub.publish("CH", msg.data(), msg.size()), 0);
  EXPECT_EQ(pub.counters().peers_removed, 0u);  // it cleaned up itself
  std::filesystem::remove_all(dir);
}

TEST(LocalBus, RelativeDirectoryIsAnError) {
  EXPECT_THROW(LocalBus("relative/dir"), std::runtime_error);
  EXPECT_THROW(LocalBus(""), std::runtime_error);
}

TEST(DuplicateFilter, SecondCopyFromTheOtherPathIsDropped) {
  DuplicateFilter f(8);
  const auto a = bytes("message a"), b = bytes("message b");
  EXPECT_TRUE(f.firstCopy(a.data(), a.size(), DuplicateFilter::kLocal));
  EXPECT_TRUE(f.firstCopy(b.data(), b.size(), DuplicateFilter::kLocal));
  EXPECT_FALSE(f.firstCopy(a.data(), a.size(), DuplicateFilter::kLcm));
  EXPECT_FALSE(f.firstCopy(b.data(), b.size(), DuplicateFilter::kLcm));
  EXPECT_EQ(f.dropped(), 2u);
}

TEST(DuplicateFilter, IdenticalMessagesByOnePathAreAllKept) {
  // A remote peer (LCM only) that sends the same bytes twice sent two messages.
  DuplicateFilter f(8);
  const auto a = bytes("repeat");
  EXPECT_TRUE(f.firstCopy(a.data(), a.size(), DuplicateFilter::kLcm));
  EXPECT_TRUE(f.firstCopy(a.data(), a.size(), DuplicateFilter::kLcm));
  EXPECT_EQ(f.dropped(), 0u);
}

TEST(DuplicateFilter, AThirdIdenticalCopyIsANewMessage) {
  DuplicateFilter f(8);
  const auto a = bytes("same");
  EXPECT_TRUE(f.firstCopy(a.data(), a.size(), DuplicateFilter::kLocal));
  EXPECT_FALSE(f.firstCopy(a.data(), a.size(), DuplicateFilter::kLcm));
  EXPECT_TRUE(f.firstCopy(a.data(), a.size(), DuplicateFilter::kLocal));
  EXPECT_FALSE(f.firstCopy(a.data(), a.size(), DuplicateFilter::kLcm));
}

TEST(DuplicateFilter, ACopyOlderThanTheWindowIsDelivered) {
  // The window bounds the memory; a copy that lags more than `window`
  // messages behind is delivered again (services ignore an old seq).
  DuplicateFilter f(4);
  std::vector<std::vector<uint8_t>> m;
  for (int i = 0; i < 6; ++i) m.push_back({static_cast<uint8_t>('m'), static_cast<uint8_t>('0' + i)});
  for (auto& x : m) EXPECT_TRUE(f.firstCopy(x.data(), x.size(), DuplicateFilter::kLocal));
  EXPECT_TRUE(f.firstCopy(m[0].data(), m[0].size(), DuplicateFilter::kLcm));
  EXPECT_FALSE(f.firstCopy(m[5].data(), m[5].size(), DuplicateFilter::kLcm));
}
