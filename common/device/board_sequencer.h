#pragma once
// What a DMD board's pattern sequencer has on its mirrors, as the version-3
// status reports it (docs/projector-protocol.md): the board's own model of
// "which command is in effect since which binary frame". Used by the boards
// the tests and the twin emulate; a real board's firmware does the same.
//
// Rules (those of the virtual rig's projector, common/rig/projector_timeline.h):
//   - a command received while binary frame b is shown takes effect at the
//     next slot start after b (the sequencer switches between fiducial
//     slots, so every exposure sees one state); commands are taken in
//     order, HOLD advances only the applied link and frame seqs;
//   - a non-HOLD command in effect is shown since its effect frame; its
//     pattern sequence starts where its mode started: TRACK alternates F
//     (even slots) and ~F (odd slots) across TRACK commands, INIT cycles
//     WHITE, BLACK, ARUCO, ARUCO_INV from the slot its mode began;
//   - power-on: BLANK since binary frame 0, frame seq kStartupSeq.
// Binary frames are the board's counter (never wrapped); a slot is
// `binary_per_slot` binary frames (one camera trigger each).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "device/projector_protocol.h"

namespace stickies::device {

/// The binary frame at which a command received while binary frame `received_at`
/// is shown takes effect: the next slot start after it. binary_per_slot >= 1.
inline uint64_t effectBinaryFrame(uint64_t received_at, int binary_per_slot) {
  const uint64_t per = static_cast<uint64_t>(binary_per_slot);
  return (received_at / per + 1) * per;
}

/// Where the pattern sequence of `mode` starts when that mode begins at
/// binary frame `effect` (a slot start): TRACK at an even slot (F on even
/// slots of the counter), INIT at its own slot (WHITE first). binary_per_slot >= 1.
inline uint64_t sequenceStartBinaryFrame(BoardMode mode, uint64_t effect, int binary_per_slot) {
  const uint64_t per = static_cast<uint64_t>(binary_per_slot);
  const uint64_t slot = effect / per;
  return (mode == BoardMode::kTrack ? slot - slot % 2 : slot) * per;
}

class BoardSequencer {
 public:
  /// binary_per_slot >= 1.
  explicit BoardSequencer(int binary_per_slot = 6);

  /// A valid command received while binary frame `now` is shown.
  void onCommand(const BoardCommand& c, uint64_t now);
  /// Binary frame `now` is shown: the commands due by then take effect.
  /// True when at least one did (a status is due).
  bool advance(uint64_t now);
  /// Commands received and not in effect yet.
  size_t waiting() const { return waiting_.size(); }

  /// The status fields of what is shown (after advance(now)): mode, phase,
  /// applied link and frame seq, the shown command, since and sequence start.
  void fill(BoardStatus& s, uint64_t now) const;

 private:
  struct Waiting {
    BoardCommand command;
    uint64_t effect = 0;
  };
  int binary_per_slot_;
  std::vector<Waiting> waiting_;  // in order; reserved once
  uint32_t applied_link_seq_ = 0;
  int64_t applied_frame_seq_ = 0;
  BoardMode mode_ = BoardMode::kBlank;
  int64_t shown_frame_seq_ = kStartupSeq;
  uint64_t shown_since_ = 0;
  uint64_t sequence_start_ = 0;
};

}  // namespace stickies::device
