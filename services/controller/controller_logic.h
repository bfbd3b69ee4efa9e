#pragma once
// The controller's decisions without LCM: what it answers to each
// STICKIES_FIDUCIAL, given the STICKIES_TEMPLATES and STICKIES_MODE seen so
// far (main.cpp wires it to LCM; tests/fuzz and tests/loop feed it garbage).
//   - after an initialisation (templates of that frame): TRACK with the
//     fiducial at the init rectangle, where the marker was shown;
//   - a tracked frame: H_pc from the tracked fiducial corners (camera) and
//     where they were drawn (projector), goal = H_pc(surface corners), next
//     corners from the control law, content homography to them: TRACK;
//   - templates republished after a restart (resume = true): the first
//     tracked frame with them restarts the law from where that fiducial was
//     drawn, then as above;
//   - anything else (init, lost, untracked, degenerate geometry): HOLD, so
//     the projector keeps the last good state and lock-step peers go on.
// Nothing non-finite or degenerate is ever commanded in TRACK.
//
// Frames are taken by seq: a frame older than (or the same as) the last one
// the law was updated with, i.e. one that arrived late, is answered with a
// HOLD and does not enter the law's history; a dropped frame is a gap of
// frames (the law's frames_since_last).
// A new seq origin: a frame (seq >= 0) more than seq_restart_frames (config,
// default 100) before the last one used is not late but from a camera whose
// count started again (a restarted capture counts from 0). It is taken as
// the next frame (a gap of 1): the law goes on from where it was, the
// sheet's speed and the learnt timing forget the old seqs. So a restart
// holds the projector for no frame, and a late frame is held however late,
// up to the window. seq is int64_t: it does not wrap (2.9e8 years at
// 1000 fps); a negative seq is never an origin (held, as any older frame).
//
// The horizon (config learn_horizon, on in real time): before each update
// the predictive law is told how far ahead its command will be seen, from
// the display delay learnt so far and how late this frame's command is being
// made (control/display_timing.h, with the service's `now_utime`).
//
// Content trust (config hide_content, on by default): content is shown only
// while the fiducial is known to sit on the sheet. It is hidden (a TRACK with
// content_hidden: the fiducial stays where it was drawn, the content slots go
// dark) from the frame that makes it untrustworthy:
//   - the loss detector says LOST;
//   - untracked frames while tracking, once the sheet's last measured speed
//     (max over corners, camera px/frame) times (frames since the last
//     update + 1) exceeds hide_drift_px: a still sheet keeps its content
//     through a few bad frames, a moving one loses it at once;
//   - a tracked frame whose fiducial is seen more than hide_misaligned_px
//     off the sheet (max over corners, camera px): a jump, or a law that
//     lost the sheet;
//   - every (re)start of the law: the first TRACK after an initialisation or
//     a resume, whose fiducial has not yet been seen on the sheet.
// It returns at the first tracked frame whose fiducial is seen within
// show_within_px of the sheet (max over corners, camera px: the paper's
// visual measure, in the units stickies-analyze counts misalignment in):
// the misalignment of this very frame, not a prediction.
#include <cstdint>
#include <memory>
#include <optional>

#include "control/corner_controller.h"
#include "control/display_timing.h"
#include "geometry/quad.h"
#include "stickies/fiducial_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/projector_cmd_t.hpp"
#include "stickies/templates_t.hpp"

namespace stickies::controller {

class ControllerLogic {
 public:
  /// `limits`: the projector image a commanded quad must stay inside.
  ControllerLogic(const control::ControllerConfig& config, const QuadLimits& limits);

  void onMode(const mode_t& m);
  void onTemplates(const templates_t& m);
  /// The command answering `f` (every field but the utimes, which the
  /// service fills in when it publishes), made at `now_utime` (us, the clock
  /// of f.exposure_utime; < 0: unknown, the command is taken to be made at
  /// the exposure).
  const projector_cmd_t& onFiducial(const fiducial_t& f, int64_t now_utime = -1);

  const control::CornerController& law() const { return *ctl_; }
  int64_t tracked() const { return tracked_; }
  int64_t heldBad() const { return held_bad_; }
  /// New seq origins taken (restarted camera counts).
  int64_t seqRestarts() const { return seq_restarts_; }
  bool contentHidden() const { return hidden_; }
  /// The learnt display timing; nullptr when learn_horizon is off.
  const control::DisplayTiming* timing() const { return timing_ ? &*timing_ : nullptr; }

 private:
  const projector_cmd_t& command(int8_t mode, const Quad& corners, const Quad& goal);
  /// An untracked frame while tracking: HOLD, or the fiducial alone once the
  /// content can no longer be trusted where it is.
  const projector_cmd_t& untrusted(const fiducial_t& f, const Quad& goal);
  void noteSurface(int64_t seq, const Quad& surface_cam);
  /// `seq` starts a new count: the frame after the last one used.
  void restartSeq(int64_t seq);

  struct Start {
    int64_t id = -1, seq = -1;
    Quad rect{};
    int64_t request_id = -1;
  };
  std::unique_ptr<control::CornerController> ctl_;
  std::optional<control::DisplayTiming> timing_;
  QuadLimits limits_;
  projector_cmd_t cmd_{};
  Start start_;
  bool tracking_ = false;
  int64_t templates_id_ = -1;
  int64_t latest_request_ = -1;  ///< newest MODE_INIT request id seen
  int64_t resume_id_ = -1;       ///< templates republished for a resume, until the first tracked frame
  Quad commanded_{};
  int64_t last_update_seq_ = -1, tracked_ = 0, held_bad_ = 0, seq_restarts_ = 0;
  bool hidden_ = false;            ///< the content is hidden until the fiducial is seen on the goal again
  Quad last_surface_{};
  int64_t last_surface_seq_ = -1;  ///< frame of last_surface_, -1 none since the law (re)started
  double surface_speed_px_ = 0;    ///< max corner speed of the sheet in the camera, last two frames, px/frame
  double hide_drift_px_, show_within_px_, hide_misaligned_px_;
  bool hide_content_;
  int64_t seq_restart_frames_;  ///< config seq_restart_frames
};

}  // namespace stickies::controller
