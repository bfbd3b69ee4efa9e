#pragma once
// Which shown state (shown_history.h) a camera exposure saw, from the
// exposure's fiducial slot: the trigger / frame counter (the camera is
// triggered at the first binary frame of every slot, slot k = binary frame
// k * binary_per_camera), or its time stamp against the device's last report
// (binary frames at binary_fps). With both, they must agree within
// max_slot_disagreement slots, else the exposure is unknown (a missed
// trigger leaves the counter one slot behind for good; a clock that jumps
// the other way). The state of slot k is the newest entry first shown at or
// before binary frame k * binary_per_camera; its pattern follows from the
// entry's sequence start (TRACK: F, ~F, F ...; INIT: WHITE, BLACK, ARUCO,
// ARUCO_INV, ...; BLANK and TEST: BLANK).
//   kShown    the state and pattern;
//   kNotYet   the device has not reported that binary frame yet: wait for a
//             report (the caller bounds the wait, then counts it unknown);
//   kUnknown  nothing says what was shown (the reason): never to be tracked
//             or initialised from.
#include <cstdint>
#include <optional>

#include "device/shown_history.h"
#include "tracking/frame_pattern.h"

namespace stickies::device {

struct ExposureMapConfig {
  int binary_per_camera = 6;          ///< binary frames per fiducial slot, >= 1
  double binary_fps = 2400.0;         ///< the device's binary frame rate, Hz (> 0)
  double max_slot_disagreement = 0.5; ///< counter vs time stamp, slots
};

struct Exposure {
  std::optional<int64_t> slot;   ///< from the counter (unwrapped, with its offset)
  std::optional<int64_t> utime;  ///< mid-exposure, host clock, us since the epoch
};

enum class MapStatus : uint8_t { kShown, kNotYet, kUnknown };
enum class UnknownReason : uint8_t {
  kNone,
  kNoCounterOrTime,        ///< the exposure has neither
  kNoReport,               ///< no device report yet
  kBeforeHistory,          ///< older than the oldest entry kept
  kCounterClockMismatch,   ///< counter and time stamp name different slots (a missed trigger?)
  kNotReported,            ///< the caller waited for kNotYet in vain
  kReportsLost,            ///< the device's reports of that stretch were lost (ShownEntry::unreported)
};
const char* toString(UnknownReason r);

struct MapResult {
  MapStatus status = MapStatus::kUnknown;
  UnknownReason reason = UnknownReason::kNone;
  int64_t slot = 0;                       ///< the slot used (kShown, kNotYet)
  FramePattern pattern = FramePattern::kUnknown;
  ShownEntry entry{};                     ///< kShown: the state shown
};

/// The slot at binary frame rate `c.binary_fps` at `utime`, from the last report of `h`
/// (nearest slot start); nullopt without a report.
std::optional<int64_t> slotAtTime(const ShownHistory& h, int64_t utime, const ExposureMapConfig& c);

/// The pattern entry `e` shows in slot `slot` (e.mode TRACK / INIT cycle from its sequence start).
FramePattern patternInSlot(const ShownEntry& e, int64_t slot, int binary_per_camera);

MapResult mapExposure(const ShownHistory& h, const Exposure& x, const ExposureMapConfig& c);

/// The slot of an exposure from a frame counter that wraps (GigE Vision 1.x
/// frame ids: 1..65535, 0 never sent; the camera counts the board's
/// triggers, id 1 = slot `offset`): of the slots whose id would be `raw`, the
/// one nearest the device's last reported slot (unique within +-32767
/// slots, 82 s at 400 Hz). Anchored to the device's 64-bit counter, so a
/// wrap, a lost frame or a stray first id shifts nothing. nullopt for an id
/// outside [1, 65535] or without a report.
std::optional<int64_t> slotFromFrameId(uint64_t raw, int64_t offset, const ShownHistory& h,
                                       const ExposureMapConfig& c);

}  // namespace stickies::device
