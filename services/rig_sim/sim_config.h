#pragma once
// The rig_sim process's own settings (section "rig", next to the rig
// model's sub-sections that common/rig/rig_config.h parses) and the
// shorthands a user types on the command line:
//   --set rig.motion=shake            -> rig.plane.motion = {type: shake}
//   --set rig.motion={type: circular, radius_mm: 30}
//   --set rig.trajectory=/path.csv    -> rig.plane.motion = {type: csv, path: ...}
//   --set rig.camera_motion=shake     -> rig.camera.motion = {type: shake}
//   --set rig.texture=/path/img.png   -> rig.plane.texture
#include <string>
#include <vector>

#include "rig/lockstep_outage.h"
#include "rig/rig_config.h"
#include "util/config.h"
#include "util/loop_mode.h"

namespace stickies::rig_sim {

struct SimConfig {
  rig::RigConfig rig;
  LoopMode loop = LoopMode::kLockstep;  ///< rig.clock, parsed once (util/loop_mode.h)
  std::string clock = "lockstep";   ///< its name, for the log and run_t.clock
  double camera_fps = 400.0;        ///< Hz
  int binary_per_camera = 6;        ///< binary frames per camera frame (fiducial every 6th: 2400 Hz)
  double latency_frames = 1.5;      ///< projector delay from the answered exposure, frames, both clocks (paper: 1-2)
  double device_latency_us = 0.0;   ///< realtime: from the command's arrival to the device (rig/realtime_clock.h)
  /// realtime: the device's own dead-man, as a DMD board has one: no command
  /// for this long hides the content and keeps the fiducial (0 = off). It
  /// covers the projector service itself dying, which its watchdogs cannot.
  double device_hide_after_ms = 20.0;
  double lockstep_timeout_ms = 1000.0;  ///< give up on a missing command after this (wall) time
  /// rig.outage: {service, at_frame, frames}, lock-step only: the service is
  /// away for that many frames while the sheet moves (rig/lockstep_outage.h);
  /// the device's dead-man then runs on the simulated clock. Absent: none.
  rig::OutageConfig outage;
  double start_timeout_s = 20.0;    ///< lock-step: wait this long for the peers at start
  std::vector<std::string> wait_for = {"capture", "surface_tracker", "fiducial_tracker", "controller", "projector"};
  /// The sheet (and camera) hold still for this long before their motion
  /// starts: a user holds the sheet still while it is initialised (the four
  /// init captures span 10 ms; under a 4 Hz circle the marker smears and the
  /// corners come out several px off: docs/loop.md).
  double hold_s = 0.1;
  double duration_s = 5.0;          ///< simulated time (run.duration_s)
  int64_t seed = 1;                 ///< run.seed: noise and random motion
  std::string camera_ring = "/stickies_sim_camera";
  int ring_slots = 8;
  int observer_every = 13;          ///< camera frames per observer-view frame (0 = none): ~30 fps at 400 Hz
  double content_share = 5.0 / 6.0; ///< share of the binary frames that show content
  std::string content_image;        ///< projector.content.image ("" = test card)
  int content_width = 512, content_height = 512;
  /// The observer view's exposure (a person's eye adapts: the colour
  /// sequences put out less light than the grey path) and ambient light
  /// (a room darker than the camera's operating point); < 0: the camera's.
  double observer_gain = 1.6;
  double observer_ambient_dn = -1.0;
};

/// Applies the shorthands above to root["rig"], then parses. ConfigError
/// naming the file and the key for anything wrong.
SimConfig parseSimConfig(Config& root);

}  // namespace stickies::rig_sim
