#pragma once
// Tracker settings from YAML (configs/tracking.yaml), every key optional
// with the defaults of the config structs, every bad value or unknown key a
// ConfigError naming the file and the key.
//
//   fiducial_layout: [0, 0.1667, 0.5, 0.8333, 1]   # grid lines, quad-normalised
//   surface:  {iterations: 8, pixel_selection: true, gain: true, erosion_px: 4, ...}
//   fiducial: {template_size: 48, iterations: 5, low_ambient_threshold: 16,
//              low_ambient_mode: divide_by_iplus | gain_adapted, ...}
//   init:     {dictionary: DICT_4X4_50, marker_id: 0, template_size: 112, min_contrast: 8,
//              motion_compensation: true, max_motion_inconsistency_px: 1.5}
//   loss:     {max_residual: 40, max_disagreement_px: 12, frames: 5, min_area: 64}
//   lock:     {min_ncc: 0.8, frames: 3}   # the surface tracker's wrong-lock check
#include "tracking/fiducial_tracker.h"
#include "tracking/initialiser.h"
#include "tracking/lock_check.h"
#include "tracking/loss_detector.h"
#include "tracking/surface_tracker.h"
#include "util/config.h"

namespace stickies {

struct TrackingConfig {
  SurfaceTrackerConfig surface;
  FiducialTrackerConfig fiducial;
  InitConfig init;
  LossConfig loss;
  LockCheckConfig lock;
};

/// `root` holds the sections above (missing sections: defaults).
TrackingConfig parseTrackingConfig(const Config& root);

}  // namespace stickies
