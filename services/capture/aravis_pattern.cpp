#include "aravis_pattern.h"

#include <cmath>
#include <cstring>

#include <spdlog/spdlog.h>

#include "stickies/projector_cmd_t.hpp"

namespace stickies::capture {

int64_t fiducialSlot(int64_t binary_frame, int64_t state_utime, int64_t exposure_utime, double binary_fps,
                     int binary_per_camera) {
  const double frames = static_cast<double>(binary_frame) +
                        static_cast<double>(exposure_utime - state_utime) * 1e-6 * binary_fps;
  return static_cast<int64_t>(std::floor(std::round(frames * 1e3) * 1e-3 / binary_per_camera));
}

int8_t patternForSlot(int8_t mode, int64_t slot, int64_t init_slot0) {
  if (mode == projector_cmd_t::MODE_TRACK) return (slot % 2 == 0) ? +frame_t::PATTERN_F : +frame_t::PATTERN_NOT_F;
  if (mode == projector_cmd_t::MODE_INIT) {
    static constexpr int8_t kCycle[4] = {frame_t::PATTERN_WHITE, frame_t::PATTERN_BLACK, frame_t::PATTERN_ARUCO,
                                         frame_t::PATTERN_ARUCO_INV};
    return kCycle[static_cast<size_t>(((slot - init_slot0) % 4 + 4) % 4)];
  }
  return frame_t::PATTERN_BLANK;
}

namespace {

/// The projector's last reported state and the slot arithmetic on it.
class ProjectorStateMapper : public PatternMapper {
 public:
  ProjectorStateMapper(const AravisConfig& c, support::LcmEndpoint& lcm, const Channels& ch)
      : binary_fps_(c.binary_fps), per_camera_(c.binary_per_camera) {
    lcm.subscribe<projector_state_t>(ch.projector_state, [this](const projector_state_t& m, int64_t) {
      if (!have_ || m.mode != state_.mode) mode_changed_ = true;
      state_ = m;
      have_ = true;
    });
  }

  bool map(const FrameFacts& f, frame_t& meta, bool* retry) override {
    *retry = false;
    if (!have_) {  // no projector heard yet: it shows nothing the trackers could use
      meta.pattern = frame_t::PATTERN_BLANK;
      meta.projector_cmd_seq = -1;
      std::memset(meta.projector_corners, 0, sizeof meta.projector_corners);
      return true;
    }
    // A board that reports no counter: the camera's own frame count stands in
    // (right only while no trigger is missed).
    const int64_t slot = state_.binary_frame >= 0
                             ? fiducialSlot(state_.binary_frame, state_.utime, f.exposure_utime, binary_fps_,
                                            per_camera_)
                             : f.seq;
    if (mode_changed_) {
      init_slot0_ = slot;
      mode_changed_ = false;
    }
    meta.pattern = patternForSlot(state_.mode, slot, init_slot0_);
    meta.projector_cmd_seq = state_.cmd_seq;
    std::memcpy(meta.projector_corners, state_.fiducial_corners, sizeof meta.projector_corners);
    return true;
  }

 protected:
  projector_state_t state_{};
  bool have_ = false;

 private:
  double binary_fps_;
  int per_camera_;
  bool mode_changed_ = true;
  int64_t init_slot0_ = 0;
};

/// F/~F from a line in the frame's chunk data; the rest as projector_state.
class LineStatusMapper final : public ProjectorStateMapper {
 public:
  LineStatusMapper(const AravisConfig& c, support::LcmEndpoint& lcm, const Channels& ch)
      : ProjectorStateMapper(c, lcm, ch), bit_(c.line_bit) {}

  bool map(const FrameFacts& f, frame_t& meta, bool* retry) override {
    ProjectorStateMapper::map(f, meta, retry);
    if (!f.lines) {
      if (no_chunk_++ % 1000 == 0)
        spdlog::warn("capture: aravis: frame {} carries no line status chunk ({} so far): pattern from the "
                     "projector state", f.seq, no_chunk_);
      return true;
    }
    if (!have_ || state_.mode == projector_cmd_t::MODE_TRACK) meta.pattern = patternFromLine(*f.lines, bit_);
    return true;
  }
  uint64_t unmatched() const override { return no_chunk_; }

 private:
  int bit_;
  uint64_t no_chunk_ = 0;
};

/// rig_sim's metadata of the frame whose GigE id the sim bridge derived from its seq.
class SimMapper final : public PatternMapper {
 public:
  SimMapper(support::LcmEndpoint& lcm, const Channels& ch) {
    lcm.subscribe<frame_t>(ch.sim_camera, [this](const frame_t& m, int64_t) {
      recent_.push_back(m);
      recent_.back().ring.clear();
      recent_.back().data.clear();
      if (recent_.size() > kKeep) recent_.pop_front();
    });
  }

  bool map(const FrameFacts& f, frame_t& meta, bool* retry) override {
    for (auto it = recent_.rbegin(); it != recent_.rend(); ++it) {
      if (simFrameId(it->seq) != (f.frame_id & 0xffff)) continue;
      meta.seq = it->seq;
      meta.exposure_utime = it->exposure_utime;
      meta.sim_time_us = it->sim_time_us;
      meta.pattern = it->pattern;
      meta.projector_cmd_seq = it->projector_cmd_seq;
      std::memcpy(meta.projector_corners, it->projector_corners, sizeof meta.projector_corners);
      meta.exposure_us = it->exposure_us;
      meta.gain = it->gain;
      return true;
    }
    *retry = true;
    ++unmatched_;
    return false;
  }
  uint64_t unmatched() const override { return unmatched_; }

 private:
  static constexpr size_t kKeep = 512;
  std::deque<frame_t> recent_;
  uint64_t unmatched_ = 0;
};

}  // namespace

std::unique_ptr<PatternMapper> makePatternMapper(const AravisConfig& c, support::LcmEndpoint& lcm, const Channels& ch) {
  switch (c.pattern_source) {
    case PatternSource::kProjectorState: return std::make_unique<ProjectorStateMapper>(c, lcm, ch);
    case PatternSource::kLineStatus: return std::make_unique<LineStatusMapper>(c, lcm, ch);
    case PatternSource::kSim: return std::make_unique<SimMapper>(lcm, ch);
  }
  return nullptr;
}

}  // namespace stickies::capture
