// The projector board's wire protocol (common/device/projector_protocol.h):
// status replies as the host backend decodes them, and commands as the
// board (and the fake board of tests/devices/usb) decodes them. The first
// byte picks status or command and whether the CRC is fixed up (without
// that, almost every mutation only tests the CRC check).
// Invariants: a decoded frame passes validate() and encodes back to exactly
// the bytes received; a refused frame leaves the output untouched.
#include <span>

#include "device/projector_protocol.h"
#include "fuzz_support.h"

namespace {

using namespace stickies::device;

void fixCrc(std::string& b) {
  if (b.size() < 4) return;
  const auto* p = reinterpret_cast<const uint8_t*>(b.data());
  const uint32_t c = crc32(std::span<const uint8_t>(p, b.size() - 4));
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + static_cast<size_t>(i)] = static_cast<char>((c >> (8 * i)) & 0xff);
}

std::span<const uint8_t> span(const std::string& b) {
  return {reinterpret_cast<const uint8_t*>(b.data()), b.size()};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const uint8_t how = data[0];
  std::string b(reinterpret_cast<const char*>(data + 1), size - 1);
  if (how & 1) fixCrc(b);
  if (how & 2) {
    const BoardCommand sentinel{.link_seq = 0xdeadbeef};
    BoardCommand c = sentinel;
    const WireError e = decodeCommand(span(b), c);
    if (e != WireError::kOk) {
      FUZZ_CHECK(c == sentinel);
      return 0;
    }
    FUZZ_CHECK(validate(c) == WireError::kOk);
    CommandFrame out{};
    FUZZ_CHECK(encode(c, out) == WireError::kOk);
    FUZZ_CHECK(b.size() == out.size() && std::memcmp(out.data(), b.data(), out.size()) == 0);
  } else {
    const BoardStatus sentinel{.status_seq = 0xdeadbeef};
    BoardStatus s = sentinel;
    const WireError e = decodeStatus(span(b), s);
    if (e != WireError::kOk) {
      FUZZ_CHECK(s == sentinel);
      return 0;
    }
    FUZZ_CHECK(validate(s) == WireError::kOk);
    StatusFrame out{};
    FUZZ_CHECK(encode(s, out) == WireError::kOk);
    FUZZ_CHECK(b.size() == out.size() && std::memcmp(out.data(), b.data(), out.size()) == 0);
  }
  return 0;
}

std::vector<std::string> stickies::fuzz::seeds() {
  std::vector<std::string> s;
  auto add = [&](char how, const auto& frame) {
    s.push_back(stickies::fuzz::prefixed(how, std::string(reinterpret_cast<const char*>(frame.data()), frame.size())));
  };
  BoardStatus st;
  st.status_seq = 5;
  st.applied_link_seq = 4;
  st.binary_frame = 123456;
  st.applied_frame_seq = 99;
  st.mode = BoardMode::kTrack;
  st.phase = Phase::kNotF;
  st.temperature_centi_c = 4512;
  st.faults = fault::kSequenceGap;
  StatusFrame sf{};
  encode(st, sf);
  add('\x01', sf);
  add('\x00', sf);
  BoardCommand c;
  c.link_seq = 7;
  c.mode = BoardMode::kTrack;
  c.frame_seq = 42;
  c.content_h = {400, 0, 312, 0, 400, 184, 0, 0, 1};
  c.fiducial_corners = {312, 184, 712, 184, 712, 584, 312, 584};
  CommandFrame cf{};
  encode(c, cf);
  add('\x03', cf);
  c.mode = BoardMode::kInit;
  c.content_h = {};
  c.init_rect = c.fiducial_corners;
  c.fiducial_corners = {};
  encode(c, cf);
  add('\x03', cf);
  return s;
}
