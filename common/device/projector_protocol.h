#pragma once
// The wire protocol of the DMD controller board (docs/projector-protocol.md
// is the specification; this is its one implementation, used by the host
// backend and by the fake board in the tests).
//
// Two fixed-size, little-endian, versioned frames, each ending in a CRC-32:
//   command (host -> board, bulk OUT): kCommandSize bytes
//   status  (board -> host, bulk IN):  kStatusSize bytes
// Both sides validate every field; a frame that fails is dropped whole and
// counted, never half-applied. Pure code: no LCM, no libusb, no allocation.
//
// Units: geometry in projector pixels (float32, |value| <= kMaxCoordinatePx),
// the content homography maps the content's unit square to projector pixels
// (row-major, float32), temperature in 1/100 degC.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "device/command_origin.h"

namespace stickies::device {

inline constexpr uint32_t kCommandMagic = 0x434B5453;  ///< bytes "STKC"
inline constexpr uint32_t kStatusMagic = 0x534B5453;   ///< bytes "STKS"
/// 2: the command's flags byte (content hidden); 3: the status names the
/// command in effect, the binary frame it was first shown at and where its
/// pattern sequence starts.
inline constexpr uint16_t kProtocolVersion = 3;
inline constexpr size_t kCommandSize = 136;
inline constexpr size_t kStatusSize = 72;
inline constexpr size_t kStatusSizeV2 = 48;  ///< an older board's status, refused by its version
inline constexpr float kMaxCoordinatePx = 32768.0f;
inline constexpr int16_t kTemperatureUnknown = INT16_MIN;
inline constexpr int16_t kTemperatureMinCentiC = -4000;  ///< -40.00 degC
inline constexpr int16_t kTemperatureMaxCentiC = 15000;  ///< 150.00 degC

/// Same numbering as projector_cmd_t.MODE_* (the backend static_asserts it).
enum class BoardMode : uint8_t { kTrack = 0, kInit = 1, kBlank = 2, kHold = 3, kTest = 4 };
inline constexpr uint8_t kModeCount = 5;

/// Command flag bits (byte 13, version 2); bits outside kCommandFlagMask are invalid.
inline constexpr uint8_t kFlagContentHidden = 1u << 0;  ///< TRACK: the fiducial only, the content slots dark
inline constexpr uint8_t kCommandFlagMask = 0x01;

/// Which binary frame of the fiducial pair the board shows (status only).
enum class Phase : uint8_t { kF = 0, kNotF = 1, kNone = 2 };

/// Status fault bits; bits outside kFaultMask are invalid in version 1.
namespace fault {
inline constexpr uint32_t kOverTemperature = 1u << 0;  ///< light source throttled
inline constexpr uint32_t kLightSource = 1u << 1;      ///< LED/laser driver fault
inline constexpr uint32_t kCommandRejected = 1u << 2;  ///< a command failed validation since the last status
inline constexpr uint32_t kSequenceGap = 1u << 3;      ///< a command's link_seq was not the previous + 1
inline constexpr uint32_t kFrameUnderrun = 1u << 4;    ///< the sequencer repeated a frame (no data in time)
inline constexpr uint32_t kFaultMask = 0x1F;
}  // namespace fault

/// What a command carries. Fields a mode does not use must be zero on the
/// wire: TRACK uses content_h and fiducial_corners, INIT uses init_rect,
/// BLANK / HOLD / TEST use none (TEST is the board's built-in pattern).
struct BoardCommand {
  uint32_t link_seq = 0;        ///< host's counter, +1 per command sent on this connection
  BoardMode mode = BoardMode::kHold;
  uint8_t flags = 0;            ///< kFlag* bits; TRACK only (0 in every other mode)
  int64_t frame_seq = 0;        ///< camera frame it descends from, or kStartupSeq / kLocalSeq (command_origin.h)
  int64_t request_id = -1;      ///< mode request that caused it, -1 none
  std::array<float, 9> content_h{};         ///< unit square -> projector px, row-major
  std::array<float, 8> fiducial_corners{};  ///< TL TR BR BL, x y each, projector px
  std::array<float, 8> init_rect{};         ///< TL TR BR BL, x y each, projector px
  bool operator==(const BoardCommand&) const = default;
};

/// The protocol version a frame claims (bytes 4-5) when it starts with
/// `magic`; 0 for a frame too short or of another kind (for error messages).
uint16_t claimedVersion(std::span<const uint8_t> bytes, uint32_t magic);

/// What a status carries.
struct BoardStatus {
  uint32_t status_seq = 0;        ///< board's counter, +1 per status sent
  uint32_t applied_link_seq = 0;  ///< link_seq of the last command applied (0: none yet)
  uint64_t binary_frame = 0;      ///< binary frames shown since power-on
  int64_t applied_frame_seq = 0;  ///< frame_seq of that command
  BoardMode mode = BoardMode::kBlank;  ///< in effect: TRACK, INIT, BLANK or TEST (never HOLD)
  Phase phase = Phase::kNone;     ///< F / ~F in TRACK, kNone otherwise
  int16_t temperature_centi_c = kTemperatureUnknown;
  uint32_t faults = 0;            ///< fault:: bits
  uint32_t rejected = 0;          ///< commands the board refused since power-on
  // Version 3: the state on the mirrors at binary_frame. HOLD changes none
  // of these; a command applied but not shown yet is not in effect.
  int64_t shown_frame_seq = kStartupSeq;       ///< frame_seq of the command in effect (power-on: kStartupSeq, BLANK)
  uint64_t shown_since_binary_frame = 0;       ///< first binary frame it was shown at, <= binary_frame
  uint64_t sequence_start_binary_frame = 0;    ///< its pattern sequence starts here (TRACK: an F frame; INIT: WHITE), <= binary_frame
  bool operator==(const BoardStatus&) const = default;
};

enum class WireError : uint8_t {
  kOk = 0,
  kSize,         ///< not exactly kCommandSize / kStatusSize bytes
  kMagic,
  kVersion,
  kLength,       ///< the length field disagrees with the frame type
  kCrc,
  kMode,         ///< out of range (or HOLD in a status)
  kReserved,     ///< a reserved byte is not zero
  kNotFinite,    ///< NaN or infinity in a float field
  kRange,        ///< a coordinate beyond kMaxCoordinatePx, or a sequence number out of range
  kUnusedField,  ///< a field the mode does not use is not zero
  kPhase,        ///< out of range, or disagrees with the mode
  kTemperature,
  kFaultBits,    ///< unknown fault bits set
  kFlags,        ///< unknown command flag bits, or a flag outside TRACK (version 2)
};
const char* toString(WireError e);

using CommandFrame = std::array<uint8_t, kCommandSize>;
using StatusFrame = std::array<uint8_t, kStatusSize>;

/// CRC-32 (IEEE 802.3: reflected, polynomial 0xEDB88320, init and final
/// xor 0xFFFFFFFF; crc32("123456789") = 0xCBF43926).
uint32_t crc32(std::span<const uint8_t> bytes);

/// Field checks shared by encode and decode.
WireError validate(const BoardCommand& c);
WireError validate(const BoardStatus& s);

/// Validates, then writes; `out` is untouched unless kOk.
WireError encode(const BoardCommand& c, CommandFrame& out);
WireError encode(const BoardStatus& s, StatusFrame& out);

/// Checks magic and version (a frame of another version is kVersion
/// whatever its size: an older board's 48-byte status is named as such),
/// size, length, CRC, reserved bytes, then the fields; `out` is untouched
/// unless kOk.
WireError decodeCommand(std::span<const uint8_t> bytes, BoardCommand& out);
WireError decodeStatus(std::span<const uint8_t> bytes, BoardStatus& out);

}  // namespace stickies::device
