// support::StampedPublisher: input_utime then publish_utime are stamped (in
// that order, publish_utime from the wall clock at the send), the message
// goes out on the publisher's channel with those stamps, and progress and
// the last seq move with every publish, a failed send included. Real LCM
// on loopback (port 8063, ttl=0), local bus off.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "stickies/projector_cmd_t.hpp"
#include "support/clock.h"
#include "support/lcm_node.h"
#include "support/stamped_publisher.h"

namespace support = stickies::support;
using Cmd = stickies::projector_cmd_t;

namespace {

const std::string kUrl = "udpm://239.255.76.67:8063?ttl=0&recv_buf_size=4194304";

/// Handles `sub` until `got` holds `n` messages or 2 s passed.
void receive(support::LcmEndpoint& sub, const std::vector<Cmd>& got, size_t n) {
  const int64_t give_up = support::monoUs() + 2000000;
  while (got.size() < n && support::monoUs() < give_up) sub.handle(10);
}

}  // namespace

TEST(StampedPublisher, CountsNothingBeforeTheFirstPublish) {
  support::LcmEndpoint lcm(kUrl, "off");
  const support::StampedPublisher<Cmd> out(lcm, "STK_STAMP_NONE");
  EXPECT_EQ(out.channel(), "STK_STAMP_NONE");
  EXPECT_EQ(out.progress(), 0);
  EXPECT_EQ(out.lastSeq(), -1);
}

TEST(StampedPublisher, StampsPublishTimeAtTheSendAndCounts) {
  support::LcmEndpoint pub(kUrl, "off"), sub(kUrl, "off");
  std::vector<Cmd> got;
  sub.subscribe<Cmd>("STK_STAMP_PUB", [&](const Cmd& m, int64_t) { got.push_back(m); });
  support::StampedPublisher<Cmd> out(pub, "STK_STAMP_PUB");

  Cmd m{};
  m.seq = 7;
  m.input_utime = 123;  // left alone by the overload without an input time
  const int64_t before = support::nowUtime();
  EXPECT_TRUE(out.publish(m, 7));
  const int64_t after = support::nowUtime();
  EXPECT_GE(m.publish_utime, before);
  EXPECT_LE(m.publish_utime, after);
  EXPECT_EQ(m.input_utime, 123);
  EXPECT_EQ(out.progress(), 1);
  EXPECT_EQ(out.lastSeq(), 7);

  receive(sub, got, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].seq, 7);
  EXPECT_EQ(got[0].publish_utime, m.publish_utime);  // the stamp went out with the message
  EXPECT_EQ(got[0].input_utime, 123);
}

TEST(StampedPublisher, StampsInputBeforePublish) {
  support::LcmEndpoint pub(kUrl, "off"), sub(kUrl, "off");
  std::vector<Cmd> got;
  sub.subscribe<Cmd>("STK_STAMP_IN", [&](const Cmd& m, int64_t) { got.push_back(m); });
  support::StampedPublisher<Cmd> out(pub, "STK_STAMP_IN");

  const int64_t input = support::nowUtime();
  Cmd m{};
  m.seq = 3;
  EXPECT_TRUE(out.publish(m, 3, input));
  EXPECT_EQ(m.input_utime, input);
  EXPECT_GE(m.publish_utime, m.input_utime);

  // A second publish with an earlier input time: each stamp is the one given.
  Cmd n{};
  n.seq = 4;
  EXPECT_TRUE(out.publish(n, 4, input - 5000));
  EXPECT_EQ(n.input_utime, input - 5000);
  EXPECT_GE(n.publish_utime, m.publish_utime);
  EXPECT_EQ(out.progress(), 2);
  EXPECT_EQ(out.lastSeq(), 4);

  receive(sub, got, 2);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].input_utime, input);
  EXPECT_EQ(got[0].publish_utime, m.publish_utime);
  EXPECT_EQ(got[1].input_utime, input - 5000);
  EXPECT_EQ(got[1].publish_utime, n.publish_utime);
}

TEST(StampedPublisher, LastSeqIsTheOneGivenEvenWhenOlder) {
  support::LcmEndpoint lcm(kUrl, "off");
  support::StampedPublisher<Cmd> out(lcm, "STK_STAMP_SEQ");
  Cmd m{};
  out.publish(m, 10);
  out.publish(m, 8);  // the caller decides (fiducial_tracker passes the max itself)
  EXPECT_EQ(out.progress(), 2);
  EXPECT_EQ(out.lastSeq(), 8);
}

TEST(StampedPublisher, AFailedSendIsStillCounted) {
  support::LcmEndpoint lcm(kUrl, "off");
  // LCM refuses channel names longer than 63 characters.
  support::StampedPublisher<Cmd> out(lcm, std::string(80, 'X'));
  Cmd m{};
  m.publish_utime = 0;
  EXPECT_FALSE(out.publish(m, 5, 42));
  EXPECT_EQ(m.input_utime, 42);
  EXPECT_GT(m.publish_utime, 0);  // stamped before the send was tried
  EXPECT_EQ(out.progress(), 1);
  EXPECT_EQ(out.lastSeq(), 5);
}
