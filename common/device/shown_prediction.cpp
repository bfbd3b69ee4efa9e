#include "device/shown_prediction.h"

#include <algorithm>

#include "device/board_sequencer.h"
#include "device/command_origin.h"

namespace stickies::device {
namespace {

Prediction waitFor(WaitReason r, int64_t slot) {
  Prediction p;
  p.wait = r;
  p.slot = slot;
  return p;
}

}  // namespace

const char* toString(WaitReason r) {
  switch (r) {
    case WaitReason::kNone: return "none";
    case WaitReason::kNoReport: return "no reported state yet";
    case WaitReason::kFallback: return "a report contradicted a prediction lately";
    case WaitReason::kBeyondHorizon: return "too far past the device's last report";
    case WaitReason::kReportsLost: return "the device's last reports were lost";
    case WaitReason::kBaseNotForwarded: return "the reported command is not in the forward log";
    case WaitReason::kLogGap: return "the forward log has a gap";
    case WaitReason::kLocalCommand: return "one of the projector's own commands is not reported yet";
    case WaitReason::kCommandNotSeen: return "a command that may be in effect is not in the forward log yet";
    case WaitReason::kNoGeometry: return "the predicted mode's geometry is not in the forward log";
  }
  return "?";
}

ShownPredictor::ShownPredictor(const PredictionConfig& c) : c_(c) {
  c_.binary_per_camera = std::max(c_.binary_per_camera, 1);
  c_.effect_slots = std::max(c_.effect_slots, 1);
  c_.horizon_slots = std::max(c_.horizon_slots, 1);
  c_.fallback_slots = std::max<int64_t>(c_.fallback_slots, 0);
  log_.reserve(kKeepLog + 1);
  published_.reserve(kKeepLog + 1);
}

void ShownPredictor::onForwarded(const ForwardedCommand& c) {
  if (!log_.empty() && c.index <= log_.back().index) return;  // a repeat (every publication names the newest)
  if (!log_.empty() && c.index > log_.back().index + 1) gap_after_ = c.index - 1;
  if (log_.empty() && c.index > 1) gap_after_ = c.index - 1;
  // Loop commands are handed over in seq order; one that is not (reordered
  // on the way) breaks the rule that unknown commands are newer ones.
  if (isLoopCommand(c.seq))
    for (auto it = log_.rbegin(); it != log_.rend(); ++it)
      if (isLoopCommand(it->seq)) {
        if (c.seq <= it->seq) gap_after_ = c.index + 1;  // nothing up to it serves as a base
        break;
      }
  log_.push_back(c);
  if (log_.size() > kKeepLog) log_.erase(log_.begin());
}

Prediction ShownPredictor::predict(const ShownHistory& h, int64_t slot) const {
  const int per = c_.binary_per_camera;
  if (h.known_to < 0 || h.entries.empty()) return waitFor(WaitReason::kNoReport, slot);
  if (h.known_to <= fallback_until_) return waitFor(WaitReason::kFallback, slot);
  const int64_t last_slot = (h.known_to - 1) / per;
  if (slot > last_slot + c_.horizon_slots) return waitFor(WaitReason::kBeyondHorizon, slot);
  const ShownEntry& last = h.entries.back();
  if (last.unreported) return waitFor(WaitReason::kReportsLost, slot);

  // The reported state's command in the log: a loop seq is unique; one of
  // the projector's own commands only when it is the only one like it.
  size_t base = log_.size();
  int matches = 0;
  for (size_t i = log_.size(); i-- > 0;) {
    const ForwardedCommand& f = log_[i];
    if (f.mode == BoardMode::kHold || f.seq != last.cmd_seq || f.mode != last.mode) continue;
    if (base == log_.size()) base = i;
    ++matches;
    if (isLoopCommand(f.seq)) break;
  }
  if (base == log_.size() || matches != 1) return waitFor(WaitReason::kBaseNotForwarded, slot);
  if (log_[base].index < gap_after_) return waitFor(WaitReason::kLogGap, slot);

  Prediction p;
  p.slot = slot;
  p.entry = last;
  int64_t newest_loop = isLoopCommand(last.cmd_seq) ? last.cmd_seq : -1;
  bool stopped = false;  // a command not in effect yet: none after it is
  for (size_t i = base + 1; i < log_.size(); ++i) {
    const ForwardedCommand& f = log_[i];
    if (isLoopCommand(f.seq)) newest_loop = std::max(newest_loop, f.seq);
    if (stopped || f.mode == BoardMode::kHold) continue;
    if (!isLoopCommand(f.seq)) return waitFor(WaitReason::kLocalCommand, slot);
    const int64_t effect = f.seq + c_.effect_slots;
    if (effect > slot) {
      stopped = true;
      continue;
    }
    if (f.mode == BoardMode::kInit) return waitFor(WaitReason::kNoGeometry, slot);
    ShownEntry n;
    n.mode = f.mode;
    n.cmd_seq = f.seq;
    n.first_binary_frame = effect * per;
    n.sequence_start_binary_frame =
        f.mode == p.entry.mode ? p.entry.sequence_start_binary_frame
                               : static_cast<int64_t>(sequenceStartBinaryFrame(
                                     f.mode, static_cast<uint64_t>(n.first_binary_frame), per));
    if (f.mode == BoardMode::kTrack) n.fiducial = f.fiducial;
    p.entry = n;
  }
  if (newest_loop < slot - c_.effect_slots) return waitFor(WaitReason::kCommandNotSeen, slot);
  p.certain = true;
  p.pattern = patternInSlot(p.entry, slot, per);
  return p;
}

void ShownPredictor::onPublished(const Prediction& p) {
  if (!p.certain) return;
  ++predicted_;
  published_.push_back(p);
  if (published_.size() > kKeepLog) {  // never reported: cannot be checked
    ++unconfirmable_;
    fallback_until_ = std::max(fallback_until_, (published_.front().slot + c_.fallback_slots) * c_.binary_per_camera);
    published_.erase(published_.begin());
  }
}

std::array<int64_t, 3> ShownPredictor::check(const ShownHistory& h) {
  std::array<int64_t, 3> n{0, 0, 0};
  ExposureMapConfig mc;
  mc.binary_per_camera = c_.binary_per_camera;
  size_t done = 0;
  for (; done < published_.size(); ++done) {
    const Prediction& p = published_[done];
    if (p.slot * c_.binary_per_camera >= h.known_to) break;
    const MapResult r = mapExposure(h, Exposure{p.slot, std::nullopt}, mc);
    CheckOutcome o = CheckOutcome::kUnconfirmable;
    if (r.status == MapStatus::kShown)
      o = (r.entry.cmd_seq == p.entry.cmd_seq && r.entry.mode == p.entry.mode && r.pattern == p.pattern)
              ? CheckOutcome::kConfirmed
              : CheckOutcome::kContradicted;
    ++n[static_cast<size_t>(o)];
    if (o == CheckOutcome::kConfirmed) {
      ++confirmed_;
      continue;
    }
    if (o == CheckOutcome::kContradicted) ++contradicted_;
    else ++unconfirmable_;
    fallback_until_ = std::max(fallback_until_, (p.slot + c_.fallback_slots) * c_.binary_per_camera);
  }
  published_.erase(published_.begin(), published_.begin() + static_cast<std::ptrdiff_t>(done));
  return n;
}

}  // namespace stickies::device
