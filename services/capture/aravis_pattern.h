#pragma once
// What the projector showed during a camera exposure. A camera does not
// know: each frame's pattern (F, ~F, the init frames), the projector command
// in effect and the pattern's corners come from one of
//   projector_state  STICKIES_PROJECTOR_STATE's shown-state history (what the
//                    projector's device reported it showed since which binary
//                    frame), the exposure's slot from its frame counter or
//                    time stamp (common/device/exposure_map.h); an exposure
//                    no reported state covers is PATTERN_UNKNOWN. With
//                    `predict`, an exposure not reported yet goes out at once
//                    when the forward log makes its state certain
//                    (common/device/shown_prediction.h), else it waits
//                    for the report
//   line_status      a GPIO line carrying the F/~F phase, read per frame
//                    from chunk data; mode and corners as projector_state
//   sim              rig_sim's own metadata of the frame (STICKIES_SIM_CAMERA),
//                    matched by the GigE frame id: the sim-through-Aravis loop
// (docs/camera.md: which, why, and the assumptions.)
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "aravis_config.h"
#include "device/exposure_map.h"
#include "stickies/frame_t.hpp"
#include "stickies/projector_state_t.hpp"
#include "support/lcm_node.h"
#include "util/channels.h"

namespace stickies::capture {

/// What the backend knows of a frame before the mapping.
struct FrameFacts {
  uint64_t frame_id = 0;          ///< as the camera sent it (GigE Vision 1.x: 16 bit, never 0)
  int64_t seq = 0;                ///< the backend's camera frame number (unwrapped frame id)
  int64_t exposure_utime = 0;     ///< host clock, us since the epoch
  std::optional<int64_t> lines;   ///< line_status: the line bits from chunk data
};

/// The GigE frame id that carries rig_sim's frame `seq` (the sim bridge's
/// convention: ids are 16 bit and 0 is invalid).
inline uint64_t simFrameId(int64_t seq) { return static_cast<uint64_t>(seq % 65535) + 1; }

/// line_status: F when bit `bit` of `lines` is set, else ~F.
inline int8_t patternFromLine(int64_t lines, int bit) {
  return ((lines >> bit) & 1) ? +frame_t::PATTERN_F : +frame_t::PATTERN_NOT_F;
}

class PatternMapper {
 public:
  virtual ~PatternMapper() = default;
  /// Fills meta's pattern, projector_cmd_seq and projector_corners (sim:
  /// also seq, times, exposure and gain). False: the frame cannot be
  /// attributed (yet); `retry` says whether waiting for LCM may help.
  virtual bool map(const FrameFacts& f, frame_t& meta, bool* retry) = 0;
  /// map() again for the same frame after waiting for LCM.
  virtual bool retryMap(const FrameFacts& f, frame_t& meta, bool* retry) { return map(f, meta, retry); }
  /// The wait for a retry ran out: true when the frame is still published
  /// (marked PATTERN_UNKNOWN and counted), false to drop it.
  virtual bool giveUp(const FrameFacts&, frame_t&) { return false; }
  /// How long a retry may wait for LCM, ms.
  virtual int waitMs() const { return 0; }
  virtual uint64_t unmatched() const { return 0; }
  /// Frames published as PATTERN_UNKNOWN: nothing the devices reported says what was shown.
  virtual uint64_t unknown() const { return 0; }
  /// Projector states refused (a malformed shown history).
  virtual uint64_t badStates() const { return 0; }
  /// Frames published from a predicted shown state, and how the device's
  /// reports judged them (device/shown_prediction.h).
  struct Predictions {
    uint64_t published = 0, confirmed = 0, contradicted = 0, unconfirmable = 0;
  };
  virtual Predictions predictions() const { return {}; }
  /// Why the frames not predicted waited for their report: "reason n, ..."
  /// (each frame counted once); "" when none did. For the exit line.
  virtual std::string predictionWaits() const { return ""; }
};

/// The mapper named by cfg.pattern_source; subscribes on `lcm`.
std::unique_ptr<PatternMapper> makePatternMapper(const AravisConfig& cfg, support::LcmEndpoint& lcm,
                                                 const Channels& ch);

}  // namespace stickies::capture
