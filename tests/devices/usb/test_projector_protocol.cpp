// device/projector_protocol.h: round trips, the byte layout of
// docs/projector-protocol.md, and every way a frame is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "device/projector_protocol.h"

namespace stickies::device {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

BoardCommand trackCommand() {
  BoardCommand c;
  c.link_seq = 7;
  c.mode = BoardMode::kTrack;
  c.frame_seq = 123456789012LL;
  c.request_id = -1;
  c.content_h = {320.0f, 1.5f, 351.5f, -2.25f, 318.0f, 223.5f, 1e-4f, -2e-4f, 1.0f};
  c.fiducial_corners = {351.5f, 223.5f, 671.5f, 223.5f, 671.5f, 543.5f, 351.5f, 543.5f};
  return c;
}

BoardCommand initCommand() {
  BoardCommand c;
  c.link_seq = 1;
  c.mode = BoardMode::kInit;
  c.frame_seq = -1;
  c.request_id = 42;
  c.init_rect = {10.0f, 20.0f, 330.0f, 20.0f, 330.0f, 340.0f, 10.0f, 340.0f};
  return c;
}

BoardStatus trackStatus() {
  BoardStatus s;
  s.status_seq = 99;
  s.applied_link_seq = 7;
  s.binary_frame = 0x0123456789ABCDEFULL;
  s.applied_frame_seq = 123456789012LL;
  s.mode = BoardMode::kTrack;
  s.phase = Phase::kNotF;
  s.temperature_centi_c = 4125;
  s.faults = fault::kSequenceGap | fault::kCommandRejected;
  s.rejected = 3;
  s.shown_frame_seq = 123456789010LL;  // the command in effect: two before the last one applied
  s.shown_since_binary_frame = 0x0123456789ABCD00ULL;
  s.sequence_start_binary_frame = 0x0123456789AB0000ULL;
  return s;
}

template <typename Frame>
void refreshCrc(Frame& f) {
  const uint32_t crc = crc32(std::span<const uint8_t>(f.data(), f.size() - 4));
  for (int i = 0; i < 4; ++i) f[f.size() - 4 + i] = static_cast<uint8_t>(crc >> (8 * i));
}
template <typename Frame>
void putFloat(Frame& f, size_t offset, float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  for (int i = 0; i < 4; ++i) f[offset + i] = static_cast<uint8_t>(u >> (8 * i));
}

TEST(ProjectorProtocol, Crc32CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(s), 9)), 0xCBF43926u);
  EXPECT_EQ(crc32({}), 0u);
}

TEST(ProjectorProtocol, CommandRoundTrip) {
  for (const BoardCommand& c : {trackCommand(), initCommand()}) {
    CommandFrame f{};
    ASSERT_EQ(encode(c, f), WireError::kOk);
    BoardCommand back;
    ASSERT_EQ(decodeCommand(f, back), WireError::kOk);
    EXPECT_EQ(back, c);
  }
  for (BoardMode m : {BoardMode::kBlank, BoardMode::kHold, BoardMode::kTest}) {
    BoardCommand c;
    c.mode = m;
    c.link_seq = 0xFFFFFFFFu;
    c.frame_seq = -2;
    CommandFrame f{};
    ASSERT_EQ(encode(c, f), WireError::kOk);
    BoardCommand back;
    ASSERT_EQ(decodeCommand(f, back), WireError::kOk);
    EXPECT_EQ(back, c);
  }
}

TEST(ProjectorProtocol, StatusRoundTrip) {
  BoardStatus s = trackStatus();
  StatusFrame f{};
  ASSERT_EQ(encode(s, f), WireError::kOk);
  BoardStatus back;
  ASSERT_EQ(decodeStatus(f, back), WireError::kOk);
  EXPECT_EQ(back, s);
  s.mode = BoardMode::kBlank;
  s.phase = Phase::kNone;
  s.temperature_centi_c = kTemperatureUnknown;
  s.faults = 0;
  ASSERT_EQ(encode(s, f), WireError::kOk);
  ASSERT_EQ(decodeStatus(f, back), WireError::kOk);
  EXPECT_EQ(back, s);
}

// The offsets of docs/projector-protocol.md, byte for byte.
TEST(ProjectorProtocol, CommandLayoutMatchesTheDocument) {
  CommandFrame f{};
  ASSERT_EQ(encode(trackCommand(), f), WireError::kOk);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(f.data()), 4), "STKC");
  EXPECT_EQ(f[4], 3);  // version 3, little-endian
  EXPECT_EQ(f[5], 0);
  EXPECT_EQ(f[6], kCommandSize & 0xFF);
  EXPECT_EQ(f[7], kCommandSize >> 8);
  EXPECT_EQ(f[8], 7);  // link_seq
  EXPECT_EQ(f[12], 0);  // mode TRACK
  EXPECT_EQ(f[13], 0);  // flags: content shown
  const int64_t frame_seq = 123456789012LL;
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f[16 + i], static_cast<uint8_t>(frame_seq >> (8 * i)));
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f[24 + i], 0xFF);  // request_id -1
  float h0, fid7;
  std::memcpy(&h0, &f[32], 4);
  std::memcpy(&fid7, &f[68 + 28], 4);
  EXPECT_EQ(h0, 320.0f);
  EXPECT_EQ(fid7, 543.5f);
  for (int i = 100; i < 132; ++i) EXPECT_EQ(f[i], 0) << i;  // init_rect unused in TRACK
  const uint32_t crc = crc32(std::span<const uint8_t>(f.data(), 132));
  EXPECT_EQ(f[132] | f[133] << 8 | f[134] << 16 | static_cast<uint32_t>(f[135]) << 24, crc);
}

TEST(ProjectorProtocol, StatusLayoutMatchesTheDocument) {
  StatusFrame f{};
  ASSERT_EQ(encode(trackStatus(), f), WireError::kOk);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(f.data()), 4), "STKS");
  EXPECT_EQ(f[6], kStatusSize);
  EXPECT_EQ(f[8], 99);
  EXPECT_EQ(f[12], 7);
  EXPECT_EQ(f[16], 0xEF);  // binary_frame, least significant byte first
  EXPECT_EQ(f[23], 0x01);
  EXPECT_EQ(f[32], 0);  // TRACK
  EXPECT_EQ(f[33], 1);  // ~F
  EXPECT_EQ(f[34] | f[35] << 8, 4125);
  EXPECT_EQ(f[36], fault::kSequenceGap | fault::kCommandRejected);
  EXPECT_EQ(f[40], 3);
  // Version 3: the command in effect, since when, and its sequence start.
  const int64_t shown = 123456789010LL;
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f[44 + i], static_cast<uint8_t>(shown >> (8 * i)));
  EXPECT_EQ(f[52], 0x00);
  EXPECT_EQ(f[53], 0xCD);
  EXPECT_EQ(f[59], 0x01);
  EXPECT_EQ(f[60], 0x00);
  EXPECT_EQ(f[62], 0xAB);
  EXPECT_EQ(f[67], 0x01);
  const uint32_t crc = crc32(std::span<const uint8_t>(f.data(), 68));
  EXPECT_EQ(f[68] | f[69] << 8 | f[70] << 16 | static_cast<uint32_t>(f[71]) << 24, crc);
  EXPECT_EQ(kStatusSize, 72u);
}

TEST(ProjectorProtocol, RefusesWrongSize) {
  CommandFrame f{};
  ASSERT_EQ(encode(trackCommand(), f), WireError::kOk);
  BoardCommand c;
  EXPECT_EQ(decodeCommand(std::span<const uint8_t>(f.data(), f.size() - 1), c), WireError::kSize);
  std::vector<uint8_t> longer(f.begin(), f.end());
  longer.push_back(0);
  EXPECT_EQ(decodeCommand(longer, c), WireError::kSize);
  EXPECT_EQ(decodeCommand({}, c), WireError::kSize);
  StatusFrame s{};
  ASSERT_EQ(encode(trackStatus(), s), WireError::kOk);
  BoardStatus st;
  for (size_t n = 0; n < kStatusSize; ++n)
    EXPECT_EQ(decodeStatus(std::span<const uint8_t>(s.data(), n), st), WireError::kSize) << n;
}

TEST(ProjectorProtocol, RefusesBadMagicVersionLength) {
  CommandFrame good{};
  ASSERT_EQ(encode(trackCommand(), good), WireError::kOk);
  BoardCommand c;
  CommandFrame f = good;
  f[0] ^= 1;
  refreshCrc(f);
  EXPECT_EQ(decodeCommand(f, c), WireError::kMagic);
  for (uint8_t v : {1, 2, 4}) {  // version 1 (before the flags byte), 2 (before the shown state) and a future one
    f = good;
    f[4] = v;
    refreshCrc(f);
    EXPECT_EQ(decodeCommand(f, c), WireError::kVersion) << int(v);
  }
  f = good;
  f[6] = kStatusSize;
  refreshCrc(f);
  EXPECT_EQ(decodeCommand(f, c), WireError::kLength);
  // A status frame is not a command, whatever its size.
  StatusFrame s{};
  ASSERT_EQ(encode(trackStatus(), s), WireError::kOk);
  BoardStatus st;
  StatusFrame t = s;
  std::memcpy(t.data(), "STKC", 4);
  refreshCrc(t);
  EXPECT_EQ(decodeStatus(t, st), WireError::kMagic);
  t = s;
  t[5] = 1;  // version 258
  refreshCrc(t);
  EXPECT_EQ(decodeStatus(t, st), WireError::kVersion);
}

TEST(ProjectorProtocol, EveryFlippedBitIsCaught) {
  CommandFrame good{};
  ASSERT_EQ(encode(trackCommand(), good), WireError::kOk);
  for (size_t byte = 0; byte < kCommandSize; ++byte)
    for (int bit = 0; bit < 8; ++bit) {
      CommandFrame f = good;
      f[byte] ^= static_cast<uint8_t>(1u << bit);
      BoardCommand c = initCommand(), before = c;
      EXPECT_NE(decodeCommand(f, c), WireError::kOk) << byte << ":" << bit;
      EXPECT_EQ(c, before);  // untouched on failure
    }
  StatusFrame s{};
  ASSERT_EQ(encode(trackStatus(), s), WireError::kOk);
  for (size_t byte = 0; byte < kStatusSize; ++byte) {
    StatusFrame f = s;
    f[byte] ^= 0x10;
    BoardStatus st;
    EXPECT_NE(decodeStatus(f, st), WireError::kOk) << byte;
  }
}

TEST(ProjectorProtocol, CrcErrorIsNamed) {
  CommandFrame f{};
  ASSERT_EQ(encode(trackCommand(), f), WireError::kOk);
  f[40] ^= 0x80;  // inside content_h, CRC not refreshed
  BoardCommand c;
  EXPECT_EQ(decodeCommand(f, c), WireError::kCrc);
  StatusFrame s{};
  ASSERT_EQ(encode(trackStatus(), s), WireError::kOk);
  s[kStatusSize - 1] ^= 1;  // the CRC itself
  BoardStatus st;
  EXPECT_EQ(decodeStatus(s, st), WireError::kCrc);
}

TEST(ProjectorProtocol, RefusesNonFinite) {
  for (float bad : {kNaN, kInf, -kInf}) {
    BoardCommand c = trackCommand();
    c.content_h[8] = bad;
    CommandFrame f{};
    EXPECT_EQ(encode(c, f), WireError::kNotFinite);
    c = trackCommand();
    c.fiducial_corners[3] = bad;
    EXPECT_EQ(encode(c, f), WireError::kNotFinite);
    c = initCommand();
    c.init_rect[0] = bad;
    EXPECT_EQ(encode(c, f), WireError::kNotFinite);
    // The board's side: a NaN written by someone else, with a good CRC.
    ASSERT_EQ(encode(trackCommand(), f), WireError::kOk);
    putFloat(f, 68 + 4, bad);
    refreshCrc(f);
    BoardCommand back;
    EXPECT_EQ(decodeCommand(f, back), WireError::kNotFinite);
  }
}

TEST(ProjectorProtocol, RefusesOutOfRange) {
  CommandFrame f{};
  BoardCommand c = trackCommand();
  c.fiducial_corners[0] = 40000.0f;
  EXPECT_EQ(encode(c, f), WireError::kRange);
  c = trackCommand();
  c.frame_seq = -3;
  EXPECT_EQ(encode(c, f), WireError::kRange);
  c = trackCommand();
  c.request_id = -2;
  EXPECT_EQ(encode(c, f), WireError::kRange);
  BoardStatus s = trackStatus();
  s.applied_frame_seq = -5;
  StatusFrame sf{};
  EXPECT_EQ(encode(s, sf), WireError::kRange);
}

TEST(ProjectorProtocol, RefusesOutOfRangeMode) {
  CommandFrame f{};
  BoardCommand c = trackCommand();
  c.mode = static_cast<BoardMode>(5);
  EXPECT_EQ(encode(c, f), WireError::kMode);
  for (uint8_t m : {5, 6, 127, 128, 255}) {
    ASSERT_EQ(encode(trackCommand(), f), WireError::kOk);
    f[12] = m;
    refreshCrc(f);
    BoardCommand back;
    EXPECT_EQ(decodeCommand(f, back), WireError::kMode) << int(m);
  }
  // HOLD is never "in effect": a status that says so is wrong.
  BoardStatus s = trackStatus();
  s.mode = BoardMode::kHold;
  s.phase = Phase::kNone;
  StatusFrame sf{};
  EXPECT_EQ(encode(s, sf), WireError::kMode);
  ASSERT_EQ(encode(trackStatus(), sf), WireError::kOk);
  sf[32] = 9;
  refreshCrc(sf);
  BoardStatus back;
  EXPECT_EQ(decodeStatus(sf, back), WireError::kMode);
}

TEST(ProjectorProtocol, RefusesReservedAndUnusedFields) {
  CommandFrame f{};
  ASSERT_EQ(encode(trackCommand(), f), WireError::kOk);
  f[14] = 1;
  refreshCrc(f);
  BoardCommand back;
  EXPECT_EQ(decodeCommand(f, back), WireError::kReserved);
  BoardCommand c = trackCommand();
  c.init_rect[2] = 1.0f;  // TRACK does not use the init rectangle
  EXPECT_EQ(encode(c, f), WireError::kUnusedField);
  c = initCommand();
  c.content_h[0] = 1.0f;  // INIT does not use the homography
  EXPECT_EQ(encode(c, f), WireError::kUnusedField);
  c = BoardCommand{};
  c.mode = BoardMode::kBlank;
  c.fiducial_corners[5] = 3.0f;
  EXPECT_EQ(encode(c, f), WireError::kUnusedField);
}

// Version 2's flags byte: content_hidden travels in TRACK and nowhere else;
// unknown bits are refused on both sides.
TEST(ProjectorProtocol, ContentHiddenFlag) {
  CommandFrame f{};
  BoardCommand c = trackCommand();
  c.flags = kFlagContentHidden;
  ASSERT_EQ(encode(c, f), WireError::kOk);
  EXPECT_EQ(f[13], 1);
  BoardCommand back;
  ASSERT_EQ(decodeCommand(f, back), WireError::kOk);
  EXPECT_EQ(back, c);
  c.flags = 0x02;  // not a defined bit
  EXPECT_EQ(encode(c, f), WireError::kFlags);
  c = initCommand();
  c.flags = kFlagContentHidden;  // only TRACK has content to hide
  EXPECT_EQ(encode(c, f), WireError::kFlags);
  ASSERT_EQ(encode(trackCommand(), f), WireError::kOk);
  f[13] = 0x80;
  refreshCrc(f);
  EXPECT_EQ(decodeCommand(f, back), WireError::kFlags);
}

// A version-1 board's status is refused by name, not misread.
TEST(ProjectorProtocol, RefusesVersionOne) {
  StatusFrame s{};
  ASSERT_EQ(encode(trackStatus(), s), WireError::kOk);
  s[4] = 1;
  s[5] = 0;
  refreshCrc(s);
  BoardStatus st;
  EXPECT_EQ(decodeStatus(s, st), WireError::kVersion);
  EXPECT_STREQ(toString(WireError::kVersion), "unsupported version");
}

TEST(ProjectorProtocol, RefusesBadStatusFields) {
  StatusFrame f{};
  BoardStatus s = trackStatus();
  s.phase = Phase::kNone;  // TRACK shows F or ~F
  EXPECT_EQ(encode(s, f), WireError::kPhase);
  s = trackStatus();
  s.mode = BoardMode::kInit;  // INIT shows no fiducial
  EXPECT_EQ(encode(s, f), WireError::kPhase);
  s = trackStatus();
  s.phase = static_cast<Phase>(3);
  EXPECT_EQ(encode(s, f), WireError::kPhase);
  s = trackStatus();
  s.temperature_centi_c = 15001;
  EXPECT_EQ(encode(s, f), WireError::kTemperature);
  s.temperature_centi_c = -4001;
  EXPECT_EQ(encode(s, f), WireError::kTemperature);
  s = trackStatus();
  s.faults = 1u << 5;
  EXPECT_EQ(encode(s, f), WireError::kFaultBits);
  ASSERT_EQ(encode(trackStatus(), f), WireError::kOk);
  f[33] = 7;
  refreshCrc(f);
  BoardStatus back;
  EXPECT_EQ(decodeStatus(f, back), WireError::kPhase);
  // Version 3: what is shown was shown at or before the status's binary frame.
  s = trackStatus();
  s.shown_since_binary_frame = s.binary_frame + 1;
  EXPECT_EQ(encode(s, f), WireError::kRange);
  s = trackStatus();
  s.sequence_start_binary_frame = s.binary_frame + 1;
  EXPECT_EQ(encode(s, f), WireError::kRange);
  s = trackStatus();
  s.shown_frame_seq = -3;
  EXPECT_EQ(encode(s, f), WireError::kRange);
  s = trackStatus();
  s.shown_frame_seq = kLocalSeq;
  s.shown_since_binary_frame = s.sequence_start_binary_frame = s.binary_frame;
  EXPECT_EQ(encode(s, f), WireError::kOk);
}

// A version-2 board's 48-byte status (before the shown state) is refused by
// its version, not as a wrong size, so the host can say what to update.
TEST(ProjectorProtocol, RefusesAVersionTwoBoardByItsVersion) {
  std::vector<uint8_t> v2(kStatusSizeV2, 0);
  std::memcpy(v2.data(), "STKS", 4);
  v2[4] = 2;
  v2[6] = kStatusSizeV2;
  v2[32] = static_cast<uint8_t>(BoardMode::kBlank);
  v2[33] = static_cast<uint8_t>(Phase::kNone);
  const uint32_t crc = crc32(std::span<const uint8_t>(v2.data(), kStatusSizeV2 - 4));
  for (int i = 0; i < 4; ++i) v2[kStatusSizeV2 - 4 + i] = static_cast<uint8_t>(crc >> (8 * i));
  BoardStatus st, before = st;
  EXPECT_EQ(decodeStatus(v2, st), WireError::kVersion);
  EXPECT_EQ(st, before);
  EXPECT_EQ(claimedVersion(v2, kStatusMagic), 2);
  EXPECT_EQ(claimedVersion(v2, kCommandMagic), 0) << "a status is not a command";
  EXPECT_EQ(claimedVersion(std::span<const uint8_t>(v2.data(), 5), kStatusMagic), 0) << "too short to say";
}

TEST(ProjectorProtocol, EncodeLeavesOutputAloneOnError) {
  CommandFrame f;
  f.fill(0xAB);
  BoardCommand c = trackCommand();
  c.content_h[0] = kNaN;
  ASSERT_NE(encode(c, f), WireError::kOk);
  for (uint8_t b : f) EXPECT_EQ(b, 0xAB);
}

// Random bytes (and random bytes behind a valid header and CRC) never
// decode into a frame that fails validation, and never crash.
TEST(ProjectorProtocol, GarbageIsRefused) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> byte(0, 255);
  int accepted_with_header = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    CommandFrame f;
    for (auto& b : f) b = static_cast<uint8_t>(byte(rng));
    BoardCommand c;
    EXPECT_NE(decodeCommand(f, c), WireError::kOk);
    // Same garbage with a correct envelope: only field validation stands
    // between it and the board.
    std::memcpy(f.data(), "STKC", 4);
    f[4] = kProtocolVersion;
    f[5] = 0;
    f[6] = kCommandSize;
    f[7] = 0;
    refreshCrc(f);
    if (decodeCommand(f, c) == WireError::kOk) {
      ++accepted_with_header;
      EXPECT_EQ(validate(c), WireError::kOk);
    }
    StatusFrame s;
    for (auto& b : s) b = static_cast<uint8_t>(byte(rng));
    BoardStatus st;
    EXPECT_NE(decodeStatus(s, st), WireError::kOk);
  }
  // Random reserved bytes, mode and unused fields make acceptance
  // vanishingly rare.
  EXPECT_EQ(accepted_with_header, 0);
}

TEST(ProjectorProtocol, ErrorsHaveNames) {
  for (int e = 0; e <= static_cast<int>(WireError::kFlags); ++e)
    EXPECT_STRNE(toString(static_cast<WireError>(e)), "unknown error");
}

}  // namespace
}  // namespace stickies::device
