// The generated C++ types encode and decode; a truncated buffer is rejected.
#include <gtest/gtest.h>

#include <vector>

#include "stickies/heartbeat_t.hpp"

TEST(LcmTypes, HeartbeatRoundTrip) {
  stickies::heartbeat_t hb;
  hb.utime = 1234567;
  hb.service = "surface_tracker";
  hb.pid = 42;
  hb.host = "rig";
  hb.progress = 99;
  hb.last_seq = 7;
  hb.state = stickies::heartbeat_t::RUNNING;
  std::vector<uint8_t> buf(hb.getEncodedSize());
  ASSERT_EQ(hb.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  stickies::heartbeat_t out;
  ASSERT_EQ(out.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  EXPECT_EQ(out.service, "surface_tracker");
  EXPECT_EQ(out.progress, 99);
  EXPECT_EQ(out.state, static_cast<int8_t>(stickies::heartbeat_t::RUNNING));
  // Truncated: decode must fail, not read past the end.
  stickies::heartbeat_t bad;
  EXPECT_LT(bad.decode(buf.data(), 0, static_cast<int>(buf.size()) - 3), 0);
  // Wrong fingerprint: flip a byte of the 8-byte hash.
  buf[0] ^= 0xff;
  EXPECT_LT(bad.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
}
