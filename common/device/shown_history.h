#pragma once
// What the projector showed lately, built from what its device reports: the
// projector service records every command it forwards (mode, geometry, seq)
// and each device report names the command in effect, the first binary frame
// it was shown at and the device's counter now; together they are one
// ShownEntry per state the device put up. Capture maps each exposure to one
// of them (exposure_map.h). The device never echoes geometry, so an entry's
// corners are those of the forwarded command with the reported seq (the
// newest one with it: the projector's local commands share seq -2).
//
// A report is ignored, and counted, when it
//   - names a seq that was not forwarded lately (garbage, or older than the
//     record of kKeepForwarded commands);
//   - names a loop seq older than the newest loop seq reported (a late,
//     reordered or replayed status);
//   - has a counter that goes back: binary_frame below the last report's, or a
//     first_binary_frame before the newest entry's, or after binary_frame.
// A report after a gap (after_gap: statuses were lost) starts the history
// over from that report, as a restart does (counted in gaps()): what was
// shown between the last report taken and this one is not known.
// A binary_frame more than kRestartDrop below the last report's is a device
// whose counter started again (power-cycled): the history starts over from
// that report (counted in restarts()).
// Binary frames are the device's counter (int64, never wrapped: the USB
// status carries it as u64 from power-on).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "device/command_origin.h"
#include "device/projector_protocol.h"
#include "geometry/quad.h"

namespace stickies::device {

/// Four corners at the origin (Eigen leaves a Vec2 uninitialised).
inline Quad zeroQuad() { return {Vec2::Zero(), Vec2::Zero(), Vec2::Zero(), Vec2::Zero()}; }

struct ShownEntry {
  BoardMode mode = BoardMode::kBlank;     ///< never kHold
  int64_t cmd_seq = kStartupSeq;          ///< the command that put it up
  int64_t first_binary_frame = 0;         ///< first binary frame it was shown at
  int64_t sequence_start_binary_frame = 0;  ///< TRACK: an F slot; INIT: the WHITE slot
  int64_t utime = 0;                      ///< host time of the report, us since the epoch
  Quad fiducial = zeroQuad();             ///< kTrack: fiducial corners, projector px; else zeros
  Quad init_rect = zeroQuad();            ///< kInit: init rectangle, projector px; else zeros
  /// A stretch no report covers (statuses were lost, the projector was
  /// down): what was shown from first_binary_frame on is not known. Only in
  /// capture's merged history (mergeShown), never on the wire.
  bool unreported = false;
};

/// A device's report (USB status, the sim device's status).
struct DeviceReport {
  int64_t utime = 0;                      ///< host time it was received, us since the epoch
  int64_t binary_frame = 0;               ///< the device's counter now
  BoardMode mode = BoardMode::kBlank;     ///< in effect
  int64_t cmd_seq = kStartupSeq;          ///< seq of the command in effect
  int64_t first_binary_frame = 0;         ///< when that command was first shown
  int64_t sequence_start_binary_frame = 0;
  /// Reports before this one were lost (the device's status counter
  /// skipped): the binary frames since the last report taken are not known.
  bool after_gap = false;
};

/// A version-3 USB status as a report: the state in effect at its binary
/// frame (docs/projector-protocol.md), received at host time `utime` (us).
DeviceReport reportOfStatus(const BoardStatus& s, int64_t utime);

/// The shown states, oldest first, and how far the device has vouched for them.
/// A vector, not a deque: kept to a few entries and reserved once, it
/// allocates nothing per report (a deque allocates a block every few pushes).
struct ShownHistory {
  std::vector<ShownEntry> entries;
  int64_t known_to = -1;  ///< every binary frame < known_to was shown before the last report (-1: no report)
  int64_t known_to_utime = 0;  ///< host time of that report: binary frame known_to - 1 was shown then, us
  int64_t epoch = 0;           ///< +1 each time the history started over (reports lost, the counter restarted)
};

class ShownHistoryBuilder {
 public:
  enum class Outcome : uint8_t { kAdded, kSameState, kUnknownSeq, kOldSeq, kCounterBack, kModeMismatch };

  /// `keep`: entries kept (>= 1).
  explicit ShownHistoryBuilder(size_t keep = 16);

  /// A command handed to the device (HOLD is ignored: it changes nothing shown).
  void onForwarded(BoardMode mode, int64_t seq, const Quad& fiducial, const Quad& init_rect);
  /// A device report; kAdded / kSameState move known_to on, the rest are ignored and counted.
  Outcome onReport(const DeviceReport& r);

  const ShownHistory& history() const { return history_; }
  /// Reports ignored so far.
  int64_t dropped() const { return dropped_; }
  /// Times the device's counter started again.
  int64_t restarts() const { return restarts_; }
  /// Reports taken after lost ones (the history started over).
  int64_t gaps() const { return gaps_; }

  static constexpr size_t kKeepForwarded = 64;
  static constexpr int64_t kRestartDrop = 2400;  ///< binary frames (1 s at 2400 Hz)

 private:
  struct Forwarded {
    BoardMode mode;
    int64_t seq;
    Quad fiducial, init_rect;
  };
  Outcome drop(Outcome o) {
    ++dropped_;
    return o;
  }
  size_t keep_;
  std::vector<Forwarded> forwarded_;  ///< reserved kKeepForwarded + 1
  ShownHistory history_;
  int64_t last_binary_frame_ = -1;
  int64_t newest_loop_seq_ = -1;
  int64_t dropped_ = 0;
  int64_t restarts_ = 0;
  int64_t gaps_ = 0;
};

/// Capture's side: `in` (a projector publication) merged into `mine` (a
/// longer history of its own): ours up to the oldest entry `in` has, then
/// its entries, keeping the newest `keep`. When `in` is of another epoch (the
/// projector's history started over: lost reports, a restarted projector)
/// and starts after the binary frames `mine` knows, an unreported entry
/// covers the frames between, so their exposures are unknown rather than
/// the older state's. A publication older than `mine` (reordered) is
/// ignored; false then.
bool mergeShown(ShownHistory& mine, const ShownHistory& in, size_t keep);

const char* toString(ShownHistoryBuilder::Outcome o);

}  // namespace stickies::device
