#include "aravis_pattern.h"

#include <array>
#include <cmath>
#include <cstring>

#include <spdlog/spdlog.h>

#include "device/shown_prediction.h"
#include "stickies/projector_cmd_t.hpp"
#include "support/convert.h"
#include "support/shown_msg.h"

namespace stickies::capture {

namespace {

/// The projector's shown-state history (merged into a longer one of our
/// own) and device/exposure_map.h on it.
class ProjectorStateMapper : public PatternMapper {
 public:
  ProjectorStateMapper(const AravisConfig& c, support::LcmEndpoint& lcm, const Channels& ch)
      : from_(c.slot_from), offset_(c.slot_offset), wait_ms_(c.report_wait_ms) {
    map_cfg_.binary_per_camera = c.binary_per_camera;
    map_cfg_.binary_fps = c.binary_fps;
    map_cfg_.max_slot_disagreement = c.max_slot_disagreement;
    if (c.predict) {
      device::PredictionConfig pc;
      pc.binary_per_camera = c.binary_per_camera;
      pc.effect_slots = c.predict_effect_slots;
      pc.horizon_slots = c.predict_horizon_slots;
      pc.fallback_slots = c.predict_fallback_slots;
      predictor_.emplace(pc);
    }
    lcm.subscribe<projector_state_t>(ch.projector_state, [this](const projector_state_t& m, int64_t) { onState(m); });
  }

  bool map(const FrameFacts& f, frame_t& meta, bool* retry) override {
    if (from_ != AravisConfig::SlotFrom::kTime && history_.known_to < 0) {
      // The frame id becomes a slot only against a report: the first frames
      // can beat the first one (they were marked unknown at once).
      *retry = true;
      return false;
    }
    last_ = device::mapExposure(history_, exposureOf(f), map_cfg_);
    if (last_.status == device::MapStatus::kNotYet && predictor_) {
      const device::Prediction p = predictor_->predict(history_, last_.slot);
      if (p.certain) {
        predictor_->onPublished(p);
        last_.status = device::MapStatus::kShown;
        last_.entry = p.entry;
        last_.pattern = p.pattern;
      } else if (f.seq != last_wait_seq_) {
        last_wait_seq_ = f.seq;
        ++waits_[static_cast<size_t>(p.wait)];
      }
    }
    *retry = last_.status == device::MapStatus::kNotYet;
    if (*retry) return false;
    fill(meta);
    return true;
  }
  Predictions predictions() const override {
    if (!predictor_) return {};
    return {static_cast<uint64_t>(predictor_->predicted()), static_cast<uint64_t>(predictor_->confirmed()),
            static_cast<uint64_t>(predictor_->contradicted()), static_cast<uint64_t>(predictor_->unconfirmable())};
  }
  std::string predictionWaits() const override {
    std::string r;
    for (size_t i = 0; i < waits_.size(); ++i)
      if (waits_[i] > 0)
        r += (r.empty() ? "" : ", ") + std::string(device::toString(static_cast<device::WaitReason>(i))) + " " +
             std::to_string(waits_[i]);
    return r;
  }
  bool giveUp(const FrameFacts& f, frame_t& meta) override {
    // Waited for a report of this exposure's slot in vain.
    last_ = device::mapExposure(history_, exposureOf(f), map_cfg_);
    if (from_ != AravisConfig::SlotFrom::kTime && history_.known_to < 0) {
      last_ = device::MapResult{};
      last_.reason = device::UnknownReason::kNoReport;
    } else if (last_.status == device::MapStatus::kNotYet) {
      last_.status = device::MapStatus::kUnknown;
      last_.reason = device::UnknownReason::kNotReported;
    }
    fill(meta);
    return true;
  }
  int waitMs() const override { return wait_ms_; }
  uint64_t unknown() const override { return unknown_; }
  uint64_t badStates() const override { return bad_states_; }

 protected:
  /// The mode of the state the last exposure saw (meaningful after map()).
  bool lastShownTrack() const {
    return last_.status == device::MapStatus::kShown && last_.entry.mode == device::BoardMode::kTrack;
  }

 private:
  /// The exposure's slot from its frame id (anchored to the reports so far) and / or its time stamp.
  device::Exposure exposureOf(const FrameFacts& f) const {
    device::Exposure x;
    if (from_ != AravisConfig::SlotFrom::kTime)
      x.slot = device::slotFromFrameId(f.frame_id & 0xffff, offset_, history_, map_cfg_);
    if (from_ != AravisConfig::SlotFrom::kCounter) x.utime = f.exposure_utime;
    return x;
  }

  void onState(const projector_state_t& m) {
    device::ShownHistory in;
    if (const char* why = support::shownHistoryOf(m, in)) {
      if (bad_states_++ % 1000 == 0)
        spdlog::warn("capture: aravis: a projector state with a malformed shown history ignored: {} ({} so far)", why,
                     bad_states_);
      return;
    }
    if (in.known_to < history_.known_to - kRestartDrop) {
      // The device's counter started again (a power-cycled board, a new
      // rig): what we kept is of another count.
      spdlog::warn("capture: aravis: the projector's binary frame counter went back from {} to {}: history restarted",
                   history_.known_to, in.known_to);
      history_ = device::ShownHistory{};
    }
    device::mergeShown(history_, in, kKeep);  // an older publication (reordered) changes nothing
    if (predictor_) onForwardLog(m);
  }

  /// The publication's newest forwarded command into the predictor's log,
  /// and every published prediction the reports now cover checked.
  void onForwardLog(const projector_state_t& m) {
    if (m.forwarded > 0) {
      const bool mode_ok = m.forwarded_mode >= 0 && m.forwarded_mode < static_cast<int8_t>(device::kModeCount);
      const Quad q = support::toQuad(m.forwarded_fiducial);
      bool finite = true;
      for (const Vec2& v : q) finite = finite && v.allFinite();
      if (mode_ok && finite) {
        device::ForwardedCommand fc;
        fc.index = m.forwarded;
        fc.seq = m.forwarded_seq;
        fc.mode = static_cast<device::BoardMode>(m.forwarded_mode);
        fc.fiducial = q;
        predictor_->onForwarded(fc);
      } else if (bad_states_++ % 1000 == 0) {
        spdlog::warn("capture: aravis: a projector state naming a malformed forwarded command ignored ({} so far)",
                     bad_states_);
      }
    }
    const std::array<int64_t, 3> n = predictor_->check(history_);
    if (n[1] + n[2] > 0 && (check_logs_++ < 20 || check_logs_ % 1000 == 0))
      spdlog::warn("capture: aravis: {} published prediction(s) contradicted, {} not checkable (reports lost), by the "
                   "device's report ({} and {} so far): waiting for reports up to binary frame {}",
                   n[1], n[2], predictor_->contradicted(), predictor_->unconfirmable(), predictor_->fallbackUntil());
  }

  void fill(frame_t& meta) {
    if (last_.status != device::MapStatus::kShown) {
      meta.pattern = frame_t::PATTERN_UNKNOWN;
      meta.projector_cmd_seq = -1;
      std::memset(meta.projector_corners, 0, sizeof meta.projector_corners);
      if (unknown_++ % 1000 == 0)
        spdlog::warn("capture: aravis: frame {}: what the projector showed is unknown: {} ({} so far)", meta.seq,
                     device::toString(last_.reason), unknown_);
      return;
    }
    meta.pattern = codeOf(last_.pattern);
    meta.projector_cmd_seq = last_.entry.cmd_seq;
    support::fromQuad(last_.entry.mode == device::BoardMode::kInit ? last_.entry.init_rect : last_.entry.fiducial,
                      meta.projector_corners);
  }

  static constexpr size_t kKeep = 256;  ///< entries: > 0.5 s of TRACK commands at 400 Hz
  static constexpr int64_t kRestartDrop = 2400;  ///< binary frames back (1 s at 2400 Hz) = a restarted counter, not reordering
  AravisConfig::SlotFrom from_;
  int64_t offset_;
  int wait_ms_;
  device::ExposureMapConfig map_cfg_;
  device::ShownHistory history_;
  device::MapResult last_;
  std::optional<device::ShownPredictor> predictor_;  ///< with capture.aravis.projector_state.predict
  std::array<uint64_t, static_cast<size_t>(device::WaitReason::kNoGeometry) + 1> waits_{};  ///< by WaitReason
  int64_t last_wait_seq_ = -1;  ///< a frame's retries are not counted again
  uint64_t unknown_ = 0, bad_states_ = 0, check_logs_ = 0;
};

/// F/~F from a line in the frame's chunk data; the rest as projector_state.
class LineStatusMapper final : public ProjectorStateMapper {
 public:
  LineStatusMapper(const AravisConfig& c, support::LcmEndpoint& lcm, const Channels& ch)
      : ProjectorStateMapper(c, lcm, ch), bit_(c.line_bit) {}

  bool map(const FrameFacts& f, frame_t& meta, bool* retry) override {
    if (!ProjectorStateMapper::map(f, meta, retry)) return false;
    return line(f, meta);
  }
  bool giveUp(const FrameFacts& f, frame_t& meta) override {
    ProjectorStateMapper::giveUp(f, meta);
    return line(f, meta);
  }
  uint64_t unmatched() const override { return no_chunk_; }

 private:
  bool line(const FrameFacts& f, frame_t& meta) {
    if (!f.lines) {
      if (no_chunk_++ % 1000 == 0)
        spdlog::warn("capture: aravis: frame {} carries no line status chunk ({} so far): pattern from the "
                     "projector state", f.seq, no_chunk_);
      return true;
    }
    // The line says F or ~F; only a TRACK state the devices reported has one.
    if (lastShownTrack()) meta.pattern = patternFromLine(*f.lines, bit_);
    return true;
  }
  int bit_;
  uint64_t no_chunk_ = 0;
};

/// rig_sim's metadata of the frame whose GigE id the sim bridge derived from its seq.
class SimMapper final : public PatternMapper {
 public:
  SimMapper(support::LcmEndpoint& lcm, const Channels& ch, int wait_ms) : wait_ms_(wait_ms) {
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
  int waitMs() const override { return wait_ms_; }

 private:
  static constexpr size_t kKeep = 512;
  std::deque<frame_t> recent_;
  uint64_t unmatched_ = 0;
  int wait_ms_;
};

}  // namespace

std::unique_ptr<PatternMapper> makePatternMapper(const AravisConfig& c, support::LcmEndpoint& lcm, const Channels& ch) {
  switch (c.pattern_source) {
    case PatternSource::kProjectorState: return std::make_unique<ProjectorStateMapper>(c, lcm, ch);
    case PatternSource::kLineStatus: return std::make_unique<LineStatusMapper>(c, lcm, ch);
    case PatternSource::kSim: return std::make_unique<SimMapper>(lcm, ch, c.sim_match_wait_ms);
  }
  return nullptr;
}

}  // namespace stickies::capture
