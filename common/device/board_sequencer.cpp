#include "device/board_sequencer.h"

#include <algorithm>

namespace stickies::device {

BoardSequencer::BoardSequencer(int binary_per_slot) : binary_per_slot_(std::max(binary_per_slot, 1)) {
  waiting_.reserve(64);
}

void BoardSequencer::onCommand(const BoardCommand& c, uint64_t now) {
  waiting_.push_back({c, effectBinaryFrame(now, binary_per_slot_)});
}

bool BoardSequencer::advance(uint64_t now) {
  size_t n = 0;
  while (n < waiting_.size() && waiting_[n].effect <= now) {
    const Waiting& w = waiting_[n++];
    applied_link_seq_ = w.command.link_seq;
    applied_frame_seq_ = w.command.frame_seq;
    if (w.command.mode == BoardMode::kHold) continue;
    if (w.command.mode != mode_) sequence_start_ = sequenceStartBinaryFrame(w.command.mode, w.effect, binary_per_slot_);
    mode_ = w.command.mode;
    shown_frame_seq_ = w.command.frame_seq;
    shown_since_ = w.effect;
  }
  waiting_.erase(waiting_.begin(), waiting_.begin() + static_cast<std::ptrdiff_t>(n));
  return n > 0;
}

void BoardSequencer::fill(BoardStatus& s, uint64_t now) const {
  s.applied_link_seq = applied_link_seq_;
  s.applied_frame_seq = applied_frame_seq_;
  s.mode = mode_;
  s.shown_frame_seq = shown_frame_seq_;
  s.shown_since_binary_frame = shown_since_;
  s.sequence_start_binary_frame = sequence_start_;
  const int64_t per = binary_per_slot_;
  const int64_t slots = static_cast<int64_t>(now) / per - static_cast<int64_t>(sequence_start_) / per;
  s.phase = mode_ != BoardMode::kTrack ? Phase::kNone : ((slots % 2 + 2) % 2 == 0 ? Phase::kF : Phase::kNotF);
}

}  // namespace stickies::device
