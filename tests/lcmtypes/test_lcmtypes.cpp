// The generated C++ types encode and decode; a truncated buffer is rejected.
#include <gtest/gtest.h>

#include <climits>
#include <stdexcept>
#include <string>
#include <vector>

#include "stickies/frame_t.hpp"
#include "stickies/heartbeat_t.hpp"
#include "stickies/supervisor_t.hpp"
#include "stickies/templates_t.hpp"
#include "support/lcm_decode.h"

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

// Bad lengths and counts on the wire (found by tests/fuzz): the generated
// decoders (lcmtypes/harden_decode.cmake) and support::decodeMessage refuse them.
namespace stickies {
namespace {

template <typename Msg>
std::string encodedBytes(const Msg& m) {
  std::string s(static_cast<size_t>(m.getEncodedSize()), '\0');
  s.resize(static_cast<size_t>(std::max(0, m.encode(s.data(), 0, static_cast<int>(s.size())))));
  return s;
}

// Overwrites the big-endian int32 at byte `at` (the count of an array).
void putInt32(std::string& b, size_t at, int32_t v) {
  const auto u = static_cast<uint32_t>(v);
  for (int i = 0; i < 4; ++i) b[at + static_cast<size_t>(i)] = static_cast<char>((u >> (24 - 8 * i)) & 0xff);
}

templates_t someTemplates() {
  templates_t m{};
  m.size = 4;
  m.n = 16;
  m.iplus.assign(16, 1.0f);
  m.iminus.assign(16, 2.0f);
  return m;
}
constexpr size_t kTemplatesCountAt = 8 + 4 * 8 + 2 * 64 + 72 + 2 + 16;  // fingerprint .. iminus_mean

// Bug: lcm-gen's decode resized an array to the wire count before checking
// it: n = -1 threw std::length_error out of the LCM handler (the tracker,
// controller or supervisor terminated on one datagram). Fixed in the
// generated code (lcmtypes/harden_decode.cmake), so the plain decode() is
// tested as well as decodeMessage.
TEST(LcmDecode, TemplatesNegativeCountIsRefusedNotThrown) {
  std::string b = encodedBytes(someTemplates());
  putInt32(b, kTemplatesCountAt, -1);
  templates_t raw;
  EXPECT_EQ(raw.decode(b.data(), 0, static_cast<int>(b.size())), -1);
  templates_t m;
  EXPECT_EQ(support::decodeMessage(m, b.data(), b.size()), -1);
}

// Bug: n = 2^31-1 made the decode allocate and zero 8 GB before failing.
TEST(LcmDecode, TemplatesHugeCountAllocatesAtMostTheDatagram) {
  std::string b = encodedBytes(someTemplates());
  for (int32_t n : {INT32_MAX, 1 << 28, 17}) {  // 17: one more than the 16 floats carried
    putInt32(b, kTemplatesCountAt, n);
    templates_t m;
    EXPECT_EQ(support::decodeMessage(m, b.data(), b.size()), -1) << n;
    EXPECT_LE(m.iplus.capacity(), b.size()) << n;
  }
}

TEST(LcmDecode, FrameDataSizeNegativeOrHugeIsRefused) {
  frame_t f{};
  f.ring = "/stk_fz_ring";
  f.transport = frame_t::TRANSPORT_INLINE;
  f.data_size = 6;
  f.data.assign(6, 7);
  std::string b = encodedBytes(f);
  const size_t at = b.size() - 6 - 4;
  for (int32_t n : {-1, INT32_MIN, INT32_MAX, 7}) {
    putInt32(b, at, n);
    frame_t m;
    EXPECT_EQ(support::decodeMessage(m, b.data(), b.size()), -1) << n;
    EXPECT_LE(m.data.capacity(), b.size()) << n;
  }
}

TEST(LcmDecode, SupervisorChildCountNegativeOrHugeIsRefused) {
  supervisor_t s{};
  s.host = "rig";
  s.num_children = 1;
  s.children.resize(1);
  s.children[0].name = "capture";
  const std::string good = encodedBytes(s);
  supervisor_t e = s;
  e.num_children = 0;
  e.children.clear();
  const size_t child_bytes = good.size() - encodedBytes(e).size();
  const size_t at = good.size() - child_bytes - 4;
  for (int32_t n : {-1, INT32_MAX, 1 << 24}) {
    std::string b = good;
    putInt32(b, at, n);
    supervisor_t m;
    EXPECT_EQ(support::decodeMessage(m, b.data(), b.size()), -1) << n;
    EXPECT_LE(m.children.capacity(), b.size()) << n;
  }
}

// Bug: a string length of 0 or below passed lcm-gen's check (only len >
// bytes left) and went to assign(p, len - 1): 0 and -5 threw
// std::length_error, INT_MIN (len - 1 overflowing to INT_MAX) read 2 GB past
// the datagram: SIGSEGV in any service, from one datagram (fuzz.lcm_messages,
// in run_t). Every string of every type goes through the same code.
TEST(LcmDecode, StringLengthZeroNegativeOrMinIsRefused) {
  heartbeat_t h{};
  h.service = "controller";
  h.host = "rig";
  const std::string good = encodedBytes(h);
  const size_t at = 8 + 8;  // fingerprint, utime: then the service string's length
  ASSERT_EQ(good.substr(at + 4, 10), "controller");
  for (int32_t len : {0, -5, INT32_MIN, INT32_MAX}) {
    std::string b = good;
    putInt32(b, at, len);
    heartbeat_t m;
    EXPECT_EQ(m.decode(b.data(), 0, static_cast<int>(b.size())), -1) << len;
    EXPECT_EQ(support::decodeMessage(m, b.data(), b.size()), -1) << len;
  }
  heartbeat_t m;
  EXPECT_EQ(support::decodeMessage(m, good.data(), good.size()), static_cast<int>(good.size()));
  EXPECT_EQ(m.service, "controller");
}

}  // namespace
}  // namespace stickies
