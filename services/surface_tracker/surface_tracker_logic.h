#pragma once
// The surface tracker's decisions without LCM or a clock (main.cpp wires
// them to LCM; tests/services/surface_tracker feeds them frames and garbage). Every
// STICKIES_FRAME is answered with one surface_t, handed to the output.
// Time is an argument (Now): `mono_us` for the fiducial wait's deadline,
// `utime` stamped as the answer's input time.
//   INIT: four consecutive init exposures (WHITE, BLACK, ARUCO, ARUCO_INV,
//     consecutive seqs; anything else restarts the set) go to the
//     initialiser with the rectangle the projector reports for the ARUCO
//     frame. Failure: STATUS_INIT_FAILED, the next four are tried. Success:
//     templates_t (a new id), then STATUS_INIT_OK at the surface corners.
//   RE-ACQUISITION (a MODE_INIT request with reacquire, after a full
//     initialisation): each WHITE init frame is first searched for the
//     surface of the last full initialisation: first near where the poses
//     tracked before predict it now (tracking/reacquire_near.h, a few ms),
//     then over the whole frame (tracking/reacquire.h, 20-40 ms). A find
//     older than reacquire_fresh_ms once made (the frame's age when handled,
//     utime - exposure_utime, plus the search) is stale (the sheet moved on): it becomes the start of the search in the next
//     WHITE frames, up to kMaxStaleFinds times, and the poses found give the
//     sheet's velocity for the first tracked frame. Found,
//     and the fiducial (the found corners through the last trusted
//     fiducial's H_pc, else the templates') inside the projector: templates_t
//     with reacquired = true, STATUS_INIT_OK, tracking from the next frame.
//   TRACKING: ESM on the fiducial frames (F / ~F) from the SurfaceChain
//     (tracking/surface_chain.h), whose fiducial pose comes from
//     STICKIES_FIDUCIAL of the current templates; a fiducial drawn somewhere
//     new in this frame starts where its drawn corners put it
//     (tracking/drawn_fiducial.h), and the first frame after a gap of more
//     than kGapFrames starts where the sheet's speed puts the surface. A frame right after one
//     this tracker tracked waits for that frame's fiducial (at most
//     wait_fiducial_ms, 0 = never; a newer frame ends the wait). Skipped
//     (STATUS_SKIPPED): frames that are not fiducial frames, and frames whose
//     projector_cmd_seq is older than the frame the templates were made at
//     (they show the fiducial of a command from before). Lost pixels:
//     STATUS_FRAME_DROPPED; ROI outside the image or ESM diverged or not
//     finite: STATUS_FAILED, the chain keeps its last poses. A lock whose
//     patch does not correlate with the template for tracking.lock.frames
//     frames (tracking/lock_check.h) is a wrong lock: STATUS_FAILED until
//     new templates or a resume, and status() LOST ("wrong lock"), so the
//     supervisor sees a loss at once.
//   RESUME: templates republished with resume = true (after a restart) and
//     finite poses make an uninitialised tracker track at once.
// Nothing non-finite ever enters the chain or a TRACKED answer.
#include <cstdint>
#include <optional>
#include <string>

#include "stickies/fiducial_t.hpp"
#include "stickies/frame_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/surface_t.hpp"
#include "stickies/templates_t.hpp"
#include "stickies/tracking_status_t.hpp"
#include "support/frame_inbox.h"
#include "tracking/drawn_fiducial.h"
#include "tracking/frame_roi.h"
#include "tracking/initialiser.h"
#include "tracking/lock_check.h"
#include "tracking/reacquire.h"
#include "tracking/reacquire_near.h"
#include "tracking/surface_chain.h"
#include "tracking/surface_prediction.h"
#include "tracking/surface_tracker.h"
#include "tracking/tracking_config.h"
#include "util/config.h"

namespace stickies::surface_tracker {

struct SurfaceTrackerConfig {
  TrackingConfig tracking;          ///< the tracking section
  double wait_fiducial_ms = 1000.0; ///< surface_tracker.wait_fiducial_ms: lock-step 1000, real time 2
  int roi_margin_px = 24;
  std::string save_init_dir;        ///< write the init frames of failed attempts here (PGM), "" = off
  int max_width = 1280, max_height = 1024;
  double projector_width = 1024, projector_height = 768;  ///< a re-acquired fiducial must be drawn inside
  /// surface_tracker.reacquire_fresh_ms: a re-acquired pose older than this (ms) is one the sheet has left;
  /// real time 8, lock-step 0 (= off: the rig waits for the search, so no find is stale)
  double reacquire_fresh_ms = 0.0;
  /// surface_tracker.reacquire_near_levels: pyramid levels of the search near the prediction (0 = no such
  /// search, the whole frame only; at most 6)
  int reacquire_near_levels = 4;
};
/// ConfigError naming the file and the key for a bad value.
SurfaceTrackerConfig parseSurfaceTrackerConfig(const Config& root);

/// A moment, in the two clocks (microseconds).
struct Now {
  int64_t mono_us = 0;
  int64_t utime = 0;
};

/// Where the answers go (the service stamps publish_utime and publishes).
class SurfaceTrackerOutput {
 public:
  virtual ~SurfaceTrackerOutput() = default;
  virtual void surface(surface_t& m) = 0;
  virtual void templates(templates_t& m) = 0;
};

class SurfaceTrackerLogic {
 public:
  /// `templates_id_base`: new templates get ids base + 1, base + 2, ...
  /// (unique across restarts: the service passes its start time).
  /// `stopwatch_us`: a monotonic clock for the durations the log reports;
  /// no decision reads it (null: durations are logged as 0).
  SurfaceTrackerLogic(const SurfaceTrackerConfig& config, SurfaceTrackerOutput& out, int64_t templates_id_base,
                      int64_t (*stopwatch_us)() = nullptr);

  /// `receive_utime`: when the notification arrived (FrameInbox).
  void onFrame(const frame_t& m, int64_t receive_utime, const Now& now);
  /// A frame the service did not hand to onFrame() because a newer one came
  /// in the same drain (support/latest_frame.h): answered FRAME_DROPPED at
  /// once; a frame waiting for its fiducial is tracked first.
  void onFrameSuperseded(const frame_t& m, const Now& now);
  void onFiducial(const fiducial_t& m, const Now& now);
  void onMode(const mode_t& m);
  /// STICKIES_TEMPLATES: only a resume (resume = true) is acted on.
  void onTemplates(const templates_t& m);
  /// A turn of the service loop: a fiducial wait past its deadline tracks
  /// with what it has.
  void tick(const Now& now);

  /// A frame waits for the fiducial of the previous one.
  bool waiting() const { return pending_ >= 0; }
  bool initialised() const { return initialised_; }
  int64_t templatesId() const { return templates_id_; }
  const SurfaceChain& chain() const { return chain_; }
  /// STICKIES_TRACKING_STATUS as of the last answer (the service stamps utime and service).
  tracking_status_t status() const;
  /// True once after an answer changed the state (INIT / TRACKING): publish the status now.
  bool takeStatusChange();

  int64_t answered() const { return progress_; }
  int64_t lastSeq() const { return last_seq_; }
  int64_t initialisations() const { return inits_; }
  int64_t reacquired() const { return reacquired_; }
  int64_t reacquireMisses() const { return reacquire_misses_; }
  /// Re-acquisitions found near the prediction (the rest by the global search).
  int64_t reacquiredNear() const { return reacquired_near_; }
  /// Finds not answered because their search took too long (searched again near them).
  int64_t staleFinds() const { return stale_finds_total_; }
  int64_t fiducialWaitsTimedOut() const { return fiducial_waits_timed_out_; }
  int64_t wrongLocks() const { return wrong_locks_; }
  /// The lowest lock NCC of a converged frame, and the frames below tracking.lock.min_ncc.
  double minLockNcc() const { return min_ncc_; }
  int64_t doubtfulLockFrames() const { return doubtful_frames_; }
  uint64_t framesDropped() const { return inbox_.dropped(); }
  /// Frames whose region of interest did not hold the quads (inline crops).
  uint64_t framesOutsideCrop() const { return inbox_.outsideCrop(); }

 private:
  void handleInitFrame(const support::FrameMeta& f);
  void setAnchor(const TrackingTemplates& t);
  /// True when the WHITE frame was answered (found, or found stale).
  bool tryReacquire(const support::FrameMeta& f);
  void saveInitFrames(int64_t seq, const cv::Mat& binary) const;
  void publishTemplates(int64_t seq, const InitResult& r, const Quad& rect);
  void processTracking(int64_t seq);
  void answer(int64_t seq, int64_t exposure_utime, int8_t status, const std::string& detail);
  double elapsedMs(int64_t since_us) const;
  int64_t stopwatch() const { return stopwatch_us_ ? stopwatch_us_() : 0; }

  SurfaceTrackerConfig cfg_;
  SurfaceTrackerOutput& out_;
  int64_t (*stopwatch_us_)();
  support::FrameInbox inbox_;
  FrameRoi roi_;
  SurfaceTracker tracker_;
  LockCheck lock_;
  int64_t wrong_locks_ = 0, doubtful_frames_ = 0;
  double min_ncc_ = 1.0;
  surface_t msg_{};
  tracking_status_t status_{};
  bool status_changed_ = true;
  Now now_{};  ///< the time of the message being handled

  bool initialised_ = false;
  InitFrames init_;
  int init_next_ = 0;
  int64_t init_first_seq_ = -1;
  double init_rect_[4][2] = {};
  int64_t init_attempts_ = 0, inits_ = 0;
  int64_t templates_id_base_, templates_id_ = -1, request_id_ = -1;
  int64_t templates_seq_ = -1;  ///< the frame the templates in use were made (or found) at

  // Re-acquisition: the last full initialisation's surface, and what gives H_pc.
  ReacquireConfig rcfg_;
  NearSearchConfig near_cfg_;
  SurfacePrediction prediction_;  ///< the poses tracked (or resumed, found) with the templates in use
  std::optional<ReacquireReference> anchor_ref_;
  TrackingTemplates anchor_templates_;
  Mat3 h_pc_templates_ = Mat3::Identity();  ///< H_pc of the templates in use (init or resume)
  Quad last_ok_fiducial_cam_{}, last_ok_fiducial_proj_{};  ///< the last trusted fiducial of these templates
  bool have_last_ok_fiducial_ = false;
  DrawnFiducial drawn_;  ///< where a fiducial drawn somewhere is seen (H_pc of the trusted fiducials)
  std::optional<Quad> fiducial_drawn_;  ///< projector px where the chain's fiducial pose was drawn, if known
  /// More frames than this since the last tracked one (frames that never
  /// came: a stalled or restarted capture) is a gap the sheet moved across.
  static constexpr int64_t kGapFrames = 2;
  bool reacquire_ = false;  ///< the current request asks for a re-acquisition first
  int64_t reacquired_ = 0, reacquire_misses_ = 0, reacquired_near_ = 0, stale_finds_total_ = 0;
  static constexpr int kMaxStaleFinds = 3;
  int stale_finds_ = 0;  ///< stale finds in the current request

  SurfaceChain chain_;
  int64_t pending_ = -1, pending_deadline_us_ = 0;
  int64_t progress_ = 0, last_seq_ = -1, fiducial_waits_timed_out_ = 0;
};

}  // namespace stickies::surface_tracker
