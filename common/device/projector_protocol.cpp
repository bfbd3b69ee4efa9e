// Byte layouts: docs/projector-protocol.md (offsets are repeated in the
// k*Offset constants below, which is all this file knows of the layout).
#include "device/projector_protocol.h"

#include <bit>
#include <cmath>

namespace stickies::device {
namespace {

// Command offsets.
constexpr size_t kCmdLinkSeq = 8, kCmdMode = 12, kCmdFlags = 13, kCmdReserved = 14, kCmdFrameSeq = 16, kCmdRequestId = 24,
                 kCmdContentH = 32, kCmdFiducial = 68, kCmdInitRect = 100, kCmdCrc = 132;
// Status offsets.
constexpr size_t kStStatusSeq = 8, kStAppliedLinkSeq = 12, kStBinaryFrame = 16, kStAppliedFrameSeq = 24,
                 kStMode = 32, kStPhase = 33, kStTemperature = 34, kStFaults = 36, kStRejected = 40,
                 kStShownFrameSeq = 44, kStShownSince = 52, kStSequenceStart = 60, kStCrc = 68;
// Header (both frames).
constexpr size_t kMagic = 0, kVersion = 4, kLength = 6;
static_assert(kCmdCrc + 4 == kCommandSize && kStCrc + 4 == kStatusSize && kStSequenceStart + 8 == kStCrc);
static_assert(kCmdInitRect + 8 * 4 == kCmdCrc && kCmdFiducial + 8 * 4 == kCmdInitRect &&
              kCmdContentH + 9 * 4 == kCmdFiducial);

constexpr std::array<uint32_t, 256> makeCrcTable() {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr std::array<uint32_t, 256> kCrcTable = makeCrcTable();

// Little-endian stores and loads, byte by byte: correct on any host.
template <typename U>
void put(uint8_t* p, U v) {
  for (size_t i = 0; i < sizeof(U); ++i) p[i] = static_cast<uint8_t>(static_cast<uint64_t>(v) >> (8 * i));
}
template <typename U>
U get(const uint8_t* p) {
  uint64_t v = 0;
  for (size_t i = 0; i < sizeof(U); ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return static_cast<U>(v);
}
void putF(uint8_t* p, float f) { put<uint32_t>(p, std::bit_cast<uint32_t>(f)); }
float getF(const uint8_t* p) { return std::bit_cast<float>(get<uint32_t>(p)); }

template <size_t N>
bool allFinite(const std::array<float, N>& a) {
  for (float v : a)
    if (!std::isfinite(v)) return false;
  return true;
}
template <size_t N>
bool allZero(const std::array<float, N>& a) {
  for (float v : a)
    if (v != 0.0f) return false;
  return true;
}
template <size_t N>
bool allInRange(const std::array<float, N>& a) {
  for (float v : a)
    if (!(std::fabs(v) <= kMaxCoordinatePx)) return false;
  return true;
}

// Magic, version, length and CRC of a frame of `size` bytes.
WireError checkEnvelope(std::span<const uint8_t> b, size_t size, uint32_t magic) {
  // Another version first: its frames may have another size.
  if (const uint16_t v = claimedVersion(b, magic); v != 0 && v != kProtocolVersion) return WireError::kVersion;
  if (b.size() != size) return WireError::kSize;
  if (get<uint32_t>(&b[kMagic]) != magic) return WireError::kMagic;
  if (get<uint16_t>(&b[kLength]) != size) return WireError::kLength;
  if (get<uint32_t>(&b[size - 4]) != crc32(b.first(size - 4))) return WireError::kCrc;
  return WireError::kOk;
}

void putEnvelope(uint8_t* p, uint32_t magic, size_t size) {
  put<uint32_t>(p + kMagic, magic);
  put<uint16_t>(p + kVersion, kProtocolVersion);
  put<uint16_t>(p + kLength, static_cast<uint16_t>(size));
}

}  // namespace

const char* toString(WireError e) {
  switch (e) {
    case WireError::kOk: return "ok";
    case WireError::kSize: return "wrong size";
    case WireError::kMagic: return "bad magic";
    case WireError::kVersion: return "unsupported version";
    case WireError::kLength: return "length field disagrees";
    case WireError::kCrc: return "CRC mismatch";
    case WireError::kMode: return "mode out of range";
    case WireError::kReserved: return "reserved byte not zero";
    case WireError::kFlags: return "unknown flag bits, or flags outside TRACK";
    case WireError::kNotFinite: return "float not finite";
    case WireError::kRange: return "value out of range";
    case WireError::kUnusedField: return "field unused by the mode not zero";
    case WireError::kPhase: return "phase out of range or disagrees with the mode";
    case WireError::kTemperature: return "temperature out of range";
    case WireError::kFaultBits: return "unknown fault bits";
  }
  return "unknown error";
}

uint16_t claimedVersion(std::span<const uint8_t> b, uint32_t magic) {
  if (b.size() < kLength || get<uint32_t>(&b[kMagic]) != magic) return 0;
  return get<uint16_t>(&b[kVersion]);
}

uint32_t crc32(std::span<const uint8_t> bytes) {
  uint32_t c = 0xFFFFFFFFu;
  for (uint8_t b : bytes) c = kCrcTable[(c ^ b) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

WireError validate(const BoardCommand& c) {
  if (static_cast<uint8_t>(c.mode) >= kModeCount) return WireError::kMode;
  if (c.frame_seq < kLocalSeq || c.request_id < -1) return WireError::kRange;
  if ((c.flags & ~kCommandFlagMask) || (c.flags && c.mode != BoardMode::kTrack)) return WireError::kFlags;
  if (!allFinite(c.content_h) || !allFinite(c.fiducial_corners) || !allFinite(c.init_rect))
    return WireError::kNotFinite;
  if (!allInRange(c.fiducial_corners) || !allInRange(c.init_rect)) return WireError::kRange;
  const bool track = c.mode == BoardMode::kTrack, init = c.mode == BoardMode::kInit;
  if ((!track && (!allZero(c.content_h) || !allZero(c.fiducial_corners))) || (!init && !allZero(c.init_rect)))
    return WireError::kUnusedField;
  return WireError::kOk;
}

WireError validate(const BoardStatus& s) {
  if (static_cast<uint8_t>(s.mode) >= kModeCount || s.mode == BoardMode::kHold) return WireError::kMode;
  const uint8_t phase = static_cast<uint8_t>(s.phase);
  if (phase > static_cast<uint8_t>(Phase::kNone)) return WireError::kPhase;
  if ((s.mode == BoardMode::kTrack) != (s.phase != Phase::kNone)) return WireError::kPhase;
  if (s.temperature_centi_c != kTemperatureUnknown &&
      (s.temperature_centi_c < kTemperatureMinCentiC || s.temperature_centi_c > kTemperatureMaxCentiC))
    return WireError::kTemperature;
  if (s.faults & ~fault::kFaultMask) return WireError::kFaultBits;
  if (s.applied_frame_seq < kLocalSeq || s.shown_frame_seq < kLocalSeq) return WireError::kRange;
  if (s.shown_since_binary_frame > s.binary_frame || s.sequence_start_binary_frame > s.binary_frame)
    return WireError::kRange;
  return WireError::kOk;
}

WireError encode(const BoardCommand& c, CommandFrame& out) {
  if (const WireError e = validate(c); e != WireError::kOk) return e;
  uint8_t* p = out.data();
  putEnvelope(p, kCommandMagic, kCommandSize);
  put<uint32_t>(p + kCmdLinkSeq, c.link_seq);
  p[kCmdMode] = static_cast<uint8_t>(c.mode);
  p[kCmdFlags] = c.flags;
  p[kCmdReserved] = p[kCmdReserved + 1] = 0;
  put<int64_t>(p + kCmdFrameSeq, c.frame_seq);
  put<int64_t>(p + kCmdRequestId, c.request_id);
  for (size_t i = 0; i < 9; ++i) putF(p + kCmdContentH + 4 * i, c.content_h[i]);
  for (size_t i = 0; i < 8; ++i) putF(p + kCmdFiducial + 4 * i, c.fiducial_corners[i]);
  for (size_t i = 0; i < 8; ++i) putF(p + kCmdInitRect + 4 * i, c.init_rect[i]);
  put<uint32_t>(p + kCmdCrc, crc32(std::span<const uint8_t>(p, kCmdCrc)));
  return WireError::kOk;
}

WireError encode(const BoardStatus& s, StatusFrame& out) {
  if (const WireError e = validate(s); e != WireError::kOk) return e;
  uint8_t* p = out.data();
  putEnvelope(p, kStatusMagic, kStatusSize);
  put<uint32_t>(p + kStStatusSeq, s.status_seq);
  put<uint32_t>(p + kStAppliedLinkSeq, s.applied_link_seq);
  put<uint64_t>(p + kStBinaryFrame, s.binary_frame);
  put<int64_t>(p + kStAppliedFrameSeq, s.applied_frame_seq);
  p[kStMode] = static_cast<uint8_t>(s.mode);
  p[kStPhase] = static_cast<uint8_t>(s.phase);
  put<int16_t>(p + kStTemperature, s.temperature_centi_c);
  put<uint32_t>(p + kStFaults, s.faults);
  put<uint32_t>(p + kStRejected, s.rejected);
  put<int64_t>(p + kStShownFrameSeq, s.shown_frame_seq);
  put<uint64_t>(p + kStShownSince, s.shown_since_binary_frame);
  put<uint64_t>(p + kStSequenceStart, s.sequence_start_binary_frame);
  put<uint32_t>(p + kStCrc, crc32(std::span<const uint8_t>(p, kStCrc)));
  return WireError::kOk;
}

WireError decodeCommand(std::span<const uint8_t> b, BoardCommand& out) {
  if (const WireError e = checkEnvelope(b, kCommandSize, kCommandMagic); e != WireError::kOk) return e;
  if (b[kCmdReserved] || b[kCmdReserved + 1]) return WireError::kReserved;
  if (b[kCmdMode] >= kModeCount) return WireError::kMode;  // before the cast to the enum
  BoardCommand c;
  c.link_seq = get<uint32_t>(&b[kCmdLinkSeq]);
  c.mode = static_cast<BoardMode>(b[kCmdMode]);
  c.flags = b[kCmdFlags];
  c.frame_seq = get<int64_t>(&b[kCmdFrameSeq]);
  c.request_id = get<int64_t>(&b[kCmdRequestId]);
  for (size_t i = 0; i < 9; ++i) c.content_h[i] = getF(&b[kCmdContentH + 4 * i]);
  for (size_t i = 0; i < 8; ++i) c.fiducial_corners[i] = getF(&b[kCmdFiducial + 4 * i]);
  for (size_t i = 0; i < 8; ++i) c.init_rect[i] = getF(&b[kCmdInitRect + 4 * i]);
  if (const WireError e = validate(c); e != WireError::kOk) return e;
  out = c;
  return WireError::kOk;
}

WireError decodeStatus(std::span<const uint8_t> b, BoardStatus& out) {
  if (const WireError e = checkEnvelope(b, kStatusSize, kStatusMagic); e != WireError::kOk) return e;
  if (b[kStMode] >= kModeCount) return WireError::kMode;
  if (b[kStPhase] > static_cast<uint8_t>(Phase::kNone)) return WireError::kPhase;
  BoardStatus s;
  s.status_seq = get<uint32_t>(&b[kStStatusSeq]);
  s.applied_link_seq = get<uint32_t>(&b[kStAppliedLinkSeq]);
  s.binary_frame = get<uint64_t>(&b[kStBinaryFrame]);
  s.applied_frame_seq = get<int64_t>(&b[kStAppliedFrameSeq]);
  s.mode = static_cast<BoardMode>(b[kStMode]);
  s.phase = static_cast<Phase>(b[kStPhase]);
  s.temperature_centi_c = get<int16_t>(&b[kStTemperature]);
  s.faults = get<uint32_t>(&b[kStFaults]);
  s.rejected = get<uint32_t>(&b[kStRejected]);
  s.shown_frame_seq = get<int64_t>(&b[kStShownFrameSeq]);
  s.shown_since_binary_frame = get<uint64_t>(&b[kStShownSince]);
  s.sequence_start_binary_frame = get<uint64_t>(&b[kStSequenceStart]);
  if (const WireError e = validate(s); e != WireError::kOk) return e;
  out = s;
  return WireError::kOk;
}

}  // namespace stickies::device
