#pragma once
// What the projector service reads from the config (projector section and
// the loop mode): the gate's limits, the init rectangle and the watchdogs.
#include "command_check.h"
#include "geometry/quad.h"
#include "util/config.h"

namespace stickies::projector {

struct ProjectorConfig {
  CommandLimits limits;
  Quad init_rect{};             ///< projector.init_rect_px (support/projector_geometry.h), projector px
  double watchdog_ms = 100;     ///< no command this long in TRACK: blank (0 = off)
  double hide_after_ms = 10;    ///< no command this long in TRACK: content hidden, fiducial kept (0 = off)
  /// The same, sooner, while the content moves: no command for this long (ms) after TRACK commands whose
  /// fiducial moved more than moving_px per camera frame hides the content (0 = off; never later than
  /// hide_after_ms). 4 projector px are ~1.8 camera px: content held 1.6 frames at that speed is ~3 camera
  /// px off the sheet, over the 2 px that count as misaligned, so such a hide is no false blank.
  double hide_moving_after_ms = 4;
  double moving_px = 4.0;       ///< projector px per camera frame, max over the fiducial's corners
  double startup_quiet_ms = 0;  ///< listen this long for commands before announcing the init frames
  /// Publish STICKIES_PROJECTOR_STATE after every device report that moved
  /// the shown history on, not only after every command: only a capture that
  /// maps exposures from the reports (aravis, pattern_source projector_state
  /// or line_status) waits for them.
  bool state_per_report = false;
};

/// projector.{margin_px, max_condition, max_corner_step_px, watchdog_ms,
/// hide_after_ms, hide_moving_after_ms, moving_px, startup_quiet_ms, state_per_report} and the projector
/// geometry (state_per_report defaults to true exactly when capture.backend
/// is aravis with a pattern_source other than sim); ConfigError
/// naming the key for a value out of range, and for projector.backend
/// window with such a capture (the window reports nothing it showed). In lock-step the watchdogs are
/// off (wall time means nothing there) and startup_quiet_ms defaults to 0,
/// in real time to 100.
ProjectorConfig parseProjectorConfig(const Config& root);

}  // namespace stickies::projector
