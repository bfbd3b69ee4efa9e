#pragma once
// The closed loop's analysis (stickies-analyze): one class fed with raw LCM
// events (channel, receive time, bytes), from a log file or from a live
// subscription, so that both give the same report. Every number in the
// report comes from message contents (seq, utimes written by the
// publishers, ground truth); receive times only order the events.
//
// Events are joined by the camera frame seq every message carries. The
// frames of the run are the truth_t seqs (the rig rendered them); without
// any truth_t (hardware) the frame_t seqs. The tracking phase is every frame
// from the first one whose pattern is F or ~F on; a frame is tracked when
// the fiducial tracker tracked it and its loss detector did not say LOST.
// A frame is dropped when the loop itself says so (a stage answered
// FRAME_DROPPED, or no stage after capture answered it): a record missing
// from the log is a log gap (log.records_missing), not a dropped frame.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "util/channels.h"
#include "util/config.h"

namespace stickies::analyze {

class FrameImages;

struct Options {
  Channels channels;
  /// When true (no --config given), a run_t's config_yaml (with the --set
  /// overrides applied) replaces `channels` from the moment it arrives.
  bool channels_from_run = true;
  std::vector<std::string> overrides;  // --set, applied to the run's config_yaml
  double gap_threshold_px = 2.0;       // a tracking frame with alignment RMS above this is in a gap
  /// ok: dropped + lost frames at most this fraction of the tracking frames.
  double ok_max_bad_fraction = 0.01;
  /// lcm.publish_counts_dir of the run (support/publish_counts.h): what each
  /// process published per channel, for log.records_missing; "" = unknown.
  std::string publish_counts_dir;
  /// Images (observer video, snapshots): frames kept in memory at most.
  int max_video_frames = 3000;
  int snapshot_pool = 24;
  int snapshots = 3;
};

/// Order statistics of one quantity; percentiles by linear interpolation
/// between closest ranks (numpy's default).
struct Stats {
  size_t n = 0;
  double mean = 0, p50 = 0, p95 = 0, p99 = 0, max = 0;
};
Stats computeStats(std::vector<double> v);
double percentile(const std::vector<double>& sorted, double q);

class LoopAnalysis {
 public:
  explicit LoopAnalysis(Options opt);
  ~LoopAnalysis();
  LoopAnalysis(const LoopAnalysis&) = delete;
  LoopAnalysis& operator=(const LoopAnalysis&) = delete;

  /// One LCM message as received. Never throws for bad contents: a message
  /// that does not decode, has the wrong fingerprint or non-finite numbers
  /// is counted as malformed on its channel and otherwise ignored.
  void addEvent(const std::string& channel, int64_t recv_utime, const void* data, size_t size);

  /// A run_t with state END has been received.
  bool ended() const { return ended_; }
  const Channels& channels() const { return opt_.channels; }

  nlohmann::json report() const;
  /// report.json, frames.csv, observer video and snapshots, camera snapshots.
  void writeOutputs(const std::filesystem::path& dir) const;
  void writeCsv(const std::filesystem::path& file) const;

  /// Per frame, joined from every message that descends from it.
  struct Frame {
    // truth_t
    bool has_truth = false;
    int64_t t_sim_us = -1, t_exposure = 0;
    int8_t t_pattern = -1;
    int64_t t_cmd_seq = -1;
    bool t_surface_valid = false, t_fiducial_valid = false;
    double t_surface[4][2]{}, t_fiducial[4][2]{};
    double t_alignment = -1;
    // frame_t (control channel)
    bool has_frame = false;
    int64_t f_exposure = 0, f_publish = 0, f_sim_us = -1;
    int8_t f_pattern = -1;
    // surface_t
    bool has_surface = false;
    int8_t s_status = -1;
    int64_t s_input = 0, s_publish = 0;
    double s_corners[4][2]{};
    // fiducial_t
    bool has_fiducial = false;
    int8_t fi_status = -1, fi_state = -1;
    bool fi_converged = false;
    int64_t fi_input = 0, fi_publish = 0;
    double fi_corners[4][2]{}, fi_surface[4][2]{};
    // projector_cmd_t answering this frame (first one; any_track over all)
    bool has_cmd = false, cmd_track = false, cmd_hidden = false;  // cmd_track: TRACK with its content shown
    int64_t c_exposure = 0, c_input = 0, c_publish = 0, c_forward = 0;
    // the projector's forward of that command: sim_projector copy, projector_state
    bool has_sim_cmd = false;
    int64_t sp_exposure = 0, sp_forward = 0;
    bool has_state = false;
    int64_t st_exposure = 0, st_forward = 0;

    int8_t pattern() const { return has_truth ? t_pattern : f_pattern; }
  };
  const std::map<int64_t, Frame>& frames() const { return frames_; }

  /// Derived per-frame values (NaN when not available).
  struct Derived {
    bool tracking = false;  // in the tracking phase
    double t_s = NAN;
    double visual_rms = NAN, surface_err = NAN, fiducial_err = NAN;
    double capture = NAN, surface_in = NAN, surface = NAN, fiducial_in = NAN, fiducial = NAN,
           controller_in = NAN, controller = NAN, projector = NAN, capture_to_command = NAN;
    bool dropped = false, lost = false, bad = false;
    bool tracked = false;         // the fiducial tracker tracked this frame and its loss detector trusts it
    bool misaligned_shown = false;  // TRACK content was shown at this exposure, more than gap_threshold_px off
  };
  /// Every frame of the run (see the top of this file), in seq order.
  std::vector<std::pair<int64_t, Derived>> deriveAll() const;

 private:
  struct ChannelCount {
    int64_t count = 0, malformed = 0;
  };
  void handle(const std::string& channel, const uint8_t* data, int size, int64_t recv_utime);
  Frame& at(int64_t seq) { return frames_[seq]; }
  void onRun(const std::string& channel, const uint8_t* data, int size);
  std::vector<int64_t> universe() const;
  std::optional<int64_t> firstTrackingSeq(const std::vector<int64_t>& seqs) const;
  Derived derive(int64_t seq, const Frame& f, std::optional<int64_t> first_tracking, int64_t first_exposure) const;

  /// One heartbeat, for the per-service resource table (report "services").
  struct Beat {
    int64_t utime = 0, progress = 0, last_seq = -1, heap_allocs = -1, cpu_us = 0;
    int32_t pid = 0, rss_kb = -1;
    int8_t state = 0;
  };
  nlohmann::json servicesJson(std::optional<int64_t> first_tracking) const;
  /// "log": what the publishers counted against what the log holds, per channel.
  nlohmann::json logJson() const;

  Options opt_;
  std::map<std::string, ChannelCount> counts_;
  std::map<std::string, std::vector<Beat>> beats_;  // by service name
  std::map<int64_t, Frame> frames_;
  /// truth_t.shown_*: each command's display interval by its seq (the
  /// alignment as a person sees it, over every binary frame it was shown).
  struct Shown {
    int32_t binary_frames = 0;
    double rms = -1, max = -1;
  };
  std::map<int64_t, Shown> shown_;
  /// RMS over the display interval of the command a frame's exposure saw; NaN if unknown or not measurable.
  double shownPx(const Frame& f) const;
  double shownMaxPx(const Frame& f) const;
  std::vector<std::pair<int64_t, int64_t>> templates_;  // (id, seq)
  int64_t resumes_ = 0;  // templates republished with resume = true
  int64_t reacquired_ = 0;  // templates that re-acquired the last initialisation's surface
  bool ended_ = false;
  bool has_run_ = false;
  nlohmann::json run_ = nlohmann::json::object();
  std::unique_ptr<FrameImages> images_;
};

}  // namespace stickies::analyze
