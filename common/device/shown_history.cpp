#include "device/shown_history.h"

#include <algorithm>
#include <cstddef>

namespace stickies::device {

ShownHistoryBuilder::ShownHistoryBuilder(size_t keep) : keep_(std::max<size_t>(keep, 1)) {
  forwarded_.reserve(kKeepForwarded + 1);
  history_.entries.reserve(keep_ + 1);
}

void ShownHistoryBuilder::onForwarded(BoardMode mode, int64_t seq, const Quad& fiducial, const Quad& init_rect) {
  if (mode == BoardMode::kHold) return;
  forwarded_.push_back({mode, seq, fiducial, init_rect});
  if (forwarded_.size() > kKeepForwarded) forwarded_.erase(forwarded_.begin());
}

ShownHistoryBuilder::Outcome ShownHistoryBuilder::onReport(const DeviceReport& r) {
  if (r.mode == BoardMode::kHold) return drop(Outcome::kModeMismatch);
  if (last_binary_frame_ >= 0 && r.binary_frame < last_binary_frame_ - kRestartDrop) {
    history_.entries.clear();  // keeps its reservation
    history_.known_to = -1;
    history_.known_to_utime = 0;
    ++history_.epoch;
    last_binary_frame_ = -1;
    newest_loop_seq_ = -1;
    ++restarts_;
  }
  if (r.after_gap && last_binary_frame_ >= 0) {
    history_.entries.clear();  // keeps its reservation
    history_.known_to = -1;
    history_.known_to_utime = 0;
    ++history_.epoch;
    newest_loop_seq_ = -1;
    ++gaps_;
  }
  if (r.binary_frame < last_binary_frame_ || r.first_binary_frame > r.binary_frame || r.first_binary_frame < 0)
    return drop(Outcome::kCounterBack);
  std::vector<ShownEntry>& e = history_.entries;
  const bool same = !e.empty() && e.back().cmd_seq == r.cmd_seq && e.back().first_binary_frame == r.first_binary_frame;
  if (!same) {
    if (isLoopCommand(r.cmd_seq) && r.cmd_seq < newest_loop_seq_) return drop(Outcome::kOldSeq);
    if (!e.empty() && r.first_binary_frame < e.back().first_binary_frame) return drop(Outcome::kCounterBack);
    ShownEntry n;
    n.mode = r.mode;
    n.cmd_seq = r.cmd_seq;
    n.first_binary_frame = r.first_binary_frame;
    n.sequence_start_binary_frame = r.sequence_start_binary_frame;
    n.utime = r.utime;
    // The device's power-on state needs no command: nothing is shown (the
    // projector's start-up INIT, forwarded with the same seq, may still be
    // on its way).
    const bool power_on = e.empty() && r.cmd_seq == kStartupSeq && r.mode == BoardMode::kBlank;
    const auto f = std::find_if(forwarded_.rbegin(), forwarded_.rend(),
                                [&](const Forwarded& c) { return c.seq == r.cmd_seq; });
    if (!power_on) {
      if (f == forwarded_.rend()) return drop(Outcome::kUnknownSeq);
      if (f->mode != r.mode) return drop(Outcome::kModeMismatch);
      if (r.mode == BoardMode::kTrack) n.fiducial = f->fiducial;
      if (r.mode == BoardMode::kInit) n.init_rect = f->init_rect;
    }
    // Two commands first shown at the same binary frame: only the later one was seen.
    if (!e.empty() && e.back().first_binary_frame == n.first_binary_frame) e.pop_back();
    e.push_back(n);
    if (e.size() > keep_) e.erase(e.begin(), e.end() - static_cast<std::ptrdiff_t>(keep_));
    if (isLoopCommand(r.cmd_seq)) newest_loop_seq_ = r.cmd_seq;
  }
  last_binary_frame_ = r.binary_frame;
  history_.known_to = r.binary_frame + 1;
  history_.known_to_utime = r.utime;
  return same ? Outcome::kSameState : Outcome::kAdded;
}

DeviceReport reportOfStatus(const BoardStatus& s, int64_t utime) {
  DeviceReport r;
  r.utime = utime;
  r.binary_frame = static_cast<int64_t>(s.binary_frame);
  r.mode = s.mode;
  r.cmd_seq = s.shown_frame_seq;
  r.first_binary_frame = static_cast<int64_t>(s.shown_since_binary_frame);
  r.sequence_start_binary_frame = static_cast<int64_t>(s.sequence_start_binary_frame);
  return r;
}

bool mergeShown(ShownHistory& mine, const ShownHistory& in, size_t keep) {
  if (in.known_to < mine.known_to) return false;
  std::vector<ShownEntry>& e = mine.entries;
  if (!in.entries.empty()) {
    const int64_t from = in.entries.front().first_binary_frame;
    const bool gap = in.epoch != mine.epoch && mine.known_to >= 0 && from > mine.known_to;
    while (!e.empty() && e.back().first_binary_frame >= from) e.pop_back();
    if (gap) {
      ShownEntry u;
      u.first_binary_frame = mine.known_to;
      u.unreported = true;
      e.push_back(u);
    }
    for (const ShownEntry& n : in.entries) e.push_back(n);
    if (e.size() > keep) e.erase(e.begin(), e.end() - static_cast<std::ptrdiff_t>(keep));
  }
  mine.known_to = in.known_to;
  mine.known_to_utime = in.known_to_utime;
  mine.epoch = in.epoch;
  return true;
}

const char* toString(ShownHistoryBuilder::Outcome o) {
  switch (o) {
    case ShownHistoryBuilder::Outcome::kAdded: return "added";
    case ShownHistoryBuilder::Outcome::kSameState: return "same state";
    case ShownHistoryBuilder::Outcome::kUnknownSeq: return "command seq not forwarded lately";
    case ShownHistoryBuilder::Outcome::kOldSeq: return "command seq older than the newest reported";
    case ShownHistoryBuilder::Outcome::kCounterBack: return "binary frame counter went back";
    case ShownHistoryBuilder::Outcome::kModeMismatch: return "mode differs from the command's";
  }
  return "?";
}

}  // namespace stickies::device
