#pragma once
// stickies-replay: the surface and fiducial trackers re-run offline on a
// recorded loop (control log + recorded frames), their corners compared with
// the ones the services logged.
//
// Inputs::kLogged: every tracker call gets the inputs the service used, taken
// from the log: the previous surface pose (last logged TRACKED surface_t, or
// the init corners), the previous fiducial pose (last logged TRACKED
// fiducial_t of the same templates, or the init corners), and for the
// fiducial tracker the logged surface pose of the same frame. The code is
// deterministic, so the corners agree to rounding (~1e-9 px) or not at all.
// Inputs::kReplayed: each tracker chains its own replayed outputs from the
// logged initialisations on: a true offline re-run (other tracker settings
// with --set), compared with the logged poses. Both modes chain the poses
// with tracking/surface_chain.h, as the surface tracker service does.
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "geometry/quad.h"
#include "stickies/fiducial_t.hpp"
#include "stickies/frame_t.hpp"
#include "stickies/surface_t.hpp"
#include "stickies/templates_t.hpp"
#include "support/frame_inbox.h"
#include "tracking/fiducial_tracker.h"
#include "tracking/frame_roi.h"
#include "tracking/surface_chain.h"
#include "tracking/surface_tracker.h"
#include "tracking/tracking_config.h"
#include "util/channels.h"
#include "util/config.h"

namespace stickies::replay {

enum class Inputs { kLogged, kReplayed };
const char* toString(Inputs i);

/// What the two tracker services read from the config, read the same way
/// (parseTrackingConfig, surface_tracker.roi_margin_px, fiducial_tracker.roi_margin_px).
struct Settings {
  TrackingConfig tracking;
  int surface_margin_px = 24;
  int fiducial_margin_px = 24;
  Channels channels;
};
/// Throws ConfigError naming the file and the key.
Settings parseSettings(const Config& root);

/// The config_yaml of the first run_t in the control log: on `run_channel`,
/// or on any channel whose message decodes as run_t (the LCM fingerprint
/// tells). nullopt when the log has none. Throws std::runtime_error when the
/// log cannot be opened.
std::optional<std::string> findRunConfig(const std::string& path, const std::string& run_channel);

/// What replay needs of the control log, by seq.
struct ControlLog {
  std::map<int64_t, surface_t> surface;      ///< by seq (a repeated seq: the last one)
  std::map<int64_t, fiducial_t> fiducial;    ///< by seq
  std::map<int64_t, templates_t> templates;  ///< by id
  std::map<int64_t, int8_t> frame_pattern;   ///< STICKIES_FRAME notifications: seq -> pattern
  uint64_t events = 0;
  uint64_t malformed = 0;  ///< messages of our channels that did not decode
};
/// Throws std::runtime_error when the log cannot be opened.
ControlLog readControlLog(const std::string& path, const Channels& ch);

/// One tracker's outcome on one frame.
struct TrackRow {
  int8_t logged_status = -1;  ///< surface_t / fiducial_t STATUS_*, -1 = no message for this frame
  bool logged_tracked = false;
  Quad logged{};
  /// "" = not run; "tracked", "failed", "missing" (no recorded pixels),
  /// "no_templates" (templates_t not in the log or rejected).
  std::string replayed;
  Quad replayed_corners{};
  double diff_px = std::numeric_limits<double>::quiet_NaN();  ///< max corner distance, both tracked
  int iterations = 0;
};

struct FrameRow {
  int64_t seq = -1;
  int pattern = -1;  ///< frame_t.PATTERN_*, -1 unknown
  bool recorded = false;
  TrackRow surface, fiducial;
};

struct TrackerStats {
  int64_t logged_attempts = 0;  ///< frames the service ran this tracker on (logged TRACKED or FAILED)
  int64_t logged_tracked = 0;   ///< of those, TRACKED in the log
  int64_t missing = 0;          ///< logged attempts whose frame is not in the recording
  int64_t no_templates = 0;
  int64_t run = 0;              ///< replayed tracker calls
  int64_t replayed_tracked = 0;
  int64_t logged_tracked_present = 0;  ///< logged TRACKED frames with recorded pixels
  int64_t compared = 0;                ///< both tracked
  int64_t status_mismatch = 0;         ///< run, and tracked in exactly one of log and replay
  std::vector<double> diffs;
};

class Replayer {
 public:
  Replayer(const ControlLog& log, const Settings& settings, Inputs inputs);

  /// A recorded frame (STICKIES_FRAME_RECORD); call in increasing seq order.
  /// False (counted) for a malformed or out-of-order frame.
  bool onFrame(const frame_t& rec);
  /// Processes the logged frames after the last recorded one.
  void finish();

  const std::vector<FrameRow>& rows() const { return rows_; }
  const TrackerStats& surfaceStats() const { return surface_; }
  const TrackerStats& fiducialStats() const { return fiducial_; }
  int64_t recordedFrames() const { return recorded_; }
  int64_t malformedFrames() const { return malformed_frames_; }
  int64_t outOfOrderFrames() const { return out_of_order_; }
  int64_t initialisations() const { return inits_; }
  /// Frames the services ran a tracker on, and those of them not recorded.
  int64_t attemptedFrames() const { return attempted_rows_; }
  int64_t missingFrames() const { return missing_rows_; }
  /// Logged mode: surface frames whose fiducial input was older than the
  /// last tracked fiducial (it was published after the surface tracker took
  /// its inputs: realtime clock, wait timed out).
  int64_t olderFiducialInputs() const { return older_fiducial_; }

 private:
  /// What the trackers start each frame from: SurfaceChain, the surface
  /// tracker service's own chaining, from the initialisation of `init_seq` on.
  struct Chain {
    bool initialised = false;
    int64_t templates_id = -1;
    int64_t init_seq = -1;
    Quad init{};
    SurfaceChain poses;
  };
  void advanceTo(int64_t seq_exclusive);
  void process(int64_t seq, const cv::Mat* px, int pattern);
  bool ensureTemplates(int64_t id);
  Quad fiducialForSurface(int64_t seq, int64_t input_utime);
  bool runSurface(const cv::Mat& px, int pattern, const Quad& surface_prev, const Quad& fiducial_prev, TrackRow& row,
                  TrackerStats& st);
  bool runFiducial(const cv::Mat& px, int pattern, const Quad& surface_now, const Quad& fiducial_prev, TrackRow& row,
                   TrackerStats& st);
  /// Records a tracker's result (nullopt: the ROI could not be built) in the
  /// row and the statistics; true when it tracked.
  bool compare(const std::optional<esm::Result>& r, TrackRow& row, TrackerStats& st);

  const ControlLog& log_;
  Settings settings_;
  Inputs inputs_;
  support::FrameInbox inbox_;
  FrameRoi roi_;
  SurfaceTracker surface_tracker_;
  FiducialTracker fiducial_tracker_;
  int64_t loaded_templates_ = -1;
  std::map<int64_t, bool> templates_ok_;  ///< id -> accepted

  Chain logged_, replayed_;
  std::map<int64_t, surface_t>::const_iterator next_logged_;
  int64_t last_seq_ = std::numeric_limits<int64_t>::min();
  std::vector<FrameRow> rows_;
  TrackerStats surface_, fiducial_;
  int64_t recorded_ = 0, malformed_frames_ = 0, out_of_order_ = 0, inits_ = 0, older_fiducial_ = 0;
  int64_t attempted_rows_ = 0, missing_rows_ = 0;
};

struct FramesReadStats {
  int64_t events = 0;
  int64_t frames = 0;     ///< STICKIES_FRAME_RECORD messages
  int64_t malformed = 0;  ///< of those, not decodable
  int64_t duplicates = 0; ///< a seq seen again within the reorder window (skipped)
};
/// Feeds the recorded frames of `path` (channel ch.frame_record) to `r` in
/// seq order (the log is reordered within a small window), then r.finish().
/// Throws std::runtime_error when the log cannot be opened or has no
/// recorded frame (the message names the channel and how to record it).
FramesReadStats feedFrames(const std::string& path, const Channels& ch, Replayer& r);

/// replay.json content.
nlohmann::json summaryJson(const Replayer& r, const FramesReadStats& fs, const ControlLog& log, Inputs inputs);
/// replay.csv: one row per frame.
void writeCsv(const Replayer& r, const std::string& path);

}  // namespace stickies::replay
