#include "rig/projector_timeline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stickies::rig {
namespace {
constexpr size_t kWindow = 4096;  // seqs of arrival marks kept (>> frames in flight)
}  // namespace

ProjectorTimeline::ProjectorTimeline(double latency_frames) : latency_(latency_frames), window_(kWindow, -1) {
  if (!(latency_frames >= 0.0) || !std::isfinite(latency_frames))
    throw std::invalid_argument("latency_frames must be finite and >= 0");
  pending_.reserve(64);
}

bool ProjectorTimeline::arrived(int64_t seq) const { return window_[static_cast<size_t>(seq) % kWindow] == seq; }
void ProjectorTimeline::setArrived(int64_t seq) { window_[static_cast<size_t>(seq) % kWindow] = seq; }

bool ProjectorTimeline::add(const ProjectorCommand& c, double effective) {
  if (device::isLoopCommand(c.seq)) {
    // A late command whose gate already timed out is still applied (at the
    // next exposure), but a seq is never applied twice.
    if (arrived(c.seq)) return false;
    setArrived(c.seq);
  }
  ++received_;
  if (!c.hold) {
    // The projector's own commands (INIT, BLANK, a hide) take effect after
    // every loop command that came before them, as a device applies what
    // it is sent in order. Without this a TRACK forwarded just before the
    // projector's INIT (a loop command, due 1.5 frames later) took effect
    // after it: the init frames were cut after one WHITE and that TRACK's
    // content stayed up, frozen on the moving sheet, until the attempt
    // timed out. Loop commands are ordered by their effect, whatever the
    // arrival order (lock-step: by seq); equal effects keep arrival order.
    if (!device::isLoopCommand(c.seq) && !pending_.empty())
      effective = std::max(effective, pending_.back().effective);
    Pending p{c, effective};
    auto it = std::upper_bound(pending_.begin(), pending_.end(), p,
                               [](const Pending& a, const Pending& b) { return a.effective < b.effective; });
    pending_.insert(it, p);
  }
  return true;
}

const ShownState& ProjectorTimeline::atTime(double frame) {
  // A change between exposures shows from the next exposure on in the
  // camera (init frames cycle from there), the same as when only the
  // exposures were asked for.
  const int64_t exposure = static_cast<int64_t>(std::ceil(frame - 1e-9));
  last_frame_ = exposure;
  size_t applied = 0;
  while (applied < pending_.size() && pending_[applied].effective <= frame + 1e-9) {
    const ProjectorCommand& c = pending_[applied].cmd;
    ++applied;
    // A late command (its gate timed out) never replaces a newer one that is
    // already shown; it still counted as arrived.
    if (device::isLoopCommand(c.seq) && c.seq < state_.cmd_seq) continue;
    if (c.mode != state_.mode) state_.mode_since = exposure;
    state_.mode = c.mode;
    state_.cmd_seq = c.seq;
    state_.cmd_since = exposure;
    if (c.mode == ProjectorMode::kTrack) {
      state_.fiducial = c.fiducial;
      state_.content_h = c.content_h;
      state_.content_hidden = c.content_hidden;
    } else if (c.mode == ProjectorMode::kInit) {
      state_.init_rect = c.init_rect;
    }
  }
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<ptrdiff_t>(applied));
  return state_;
}

int64_t ProjectorTimeline::dueSeq(int64_t frame) const {
  return static_cast<int64_t>(std::floor(static_cast<double>(frame) - latency_ + 1e-9));
}

bool ProjectorTimeline::ready(int64_t frame) {
  const int64_t due = dueSeq(frame);
  while (gate_done_ < due && arrived(gate_done_ + 1)) ++gate_done_;
  return gate_done_ >= due;
}

int ProjectorTimeline::markTimedOut(int64_t frame) {
  const int64_t due = dueSeq(frame);
  int missing = 0;
  for (int64_t s = gate_done_ + 1; s <= due; ++s)
    if (!arrived(s)) ++missing;
  gate_done_ = std::max(gate_done_, due);
  timed_out_ += missing;
  return missing;
}

FramePattern patternAt(const ShownState& s, int64_t frame) {
  switch (s.mode) {
    case ProjectorMode::kTrack: return (frame % 2 == 0) ? FramePattern::kF : FramePattern::kNotF;
    case ProjectorMode::kInit: {
      static constexpr FramePattern kCycle[4] = {FramePattern::kWhite, FramePattern::kBlack, FramePattern::kAruco,
                                                 FramePattern::kArucoInv};
      return kCycle[static_cast<size_t>((frame - s.mode_since) % 4)];
    }
    case ProjectorMode::kBlank: break;
  }
  return FramePattern::kBlank;
}

}  // namespace stickies::rig
