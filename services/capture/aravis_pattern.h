#pragma once
// What the projector showed during a camera exposure. A camera does not
// know: each frame's pattern (F, ~F, the init frames), the projector command
// in effect and the pattern's corners come from one of
//   projector_state  STICKIES_PROJECTOR_STATE: the DMD's binary frame
//                    counter, mode and fiducial corners (the rig's choice)
//   line_status      a GPIO line carrying the F/~F phase, read per frame
//                    from chunk data; mode and corners as projector_state
//   sim              rig_sim's own metadata of the frame (STICKIES_SIM_CAMERA),
//                    matched by the GigE frame id: the sim-through-Aravis loop
// (docs/camera.md: which, why, and the assumptions.)
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>

#include "aravis_config.h"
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

/// projector_state: the fiducial slot (camera frame index in the DMD's
/// schedule) exposed at `exposure_utime`, from a state that reported binary
/// frame `binary_frame` at `state_utime`.
int64_t fiducialSlot(int64_t binary_frame, int64_t state_utime, int64_t exposure_utime, double binary_fps,
                     int binary_per_camera);
/// The pattern of fiducial slot `slot` in projector mode `mode`
/// (projector_cmd_t.MODE_*): TRACK alternates F (even slots) and ~F, INIT
/// cycles WHITE, BLACK, ARUCO, ARUCO_INV from `init_slot0`, else BLANK.
int8_t patternForSlot(int8_t mode, int64_t slot, int64_t init_slot0);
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
  virtual uint64_t unmatched() const { return 0; }
};

/// The mapper named by cfg.pattern_source; subscribes on `lcm`.
std::unique_ptr<PatternMapper> makePatternMapper(const AravisConfig& cfg, support::LcmEndpoint& lcm,
                                                 const Channels& ch);

}  // namespace stickies::capture
