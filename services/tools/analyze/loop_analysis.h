#pragma once
// The closed loop's analysis (stickies-analyze): one class fed with raw LCM
// events (channel, receive time, bytes), from a log file or from a live
// subscription, so that both give the same report. Every number in the
// report comes from message contents (seq, utimes written by the
// publishers, ground truth); receive times only order the events.
//
// Events are joined by the camera frame seq every message carries
// (records.h), decoded by the channel's decoder (decoders.h). Which frames
// belong to the run and what happened to each: frame_class.h. The numbers
// per frame (frames.csv) and their summaries (report.json): frame_metrics.h.
// The rest of report.json: report.h.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "options.h"
#include "records.h"
#include "clock_alignment.h"
#include "report.h"
#include "util/channels.h"

namespace stickies::analyze {

class FrameImages;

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
  bool ended() const { return run_.ended; }
  const Channels& channels() const { return opt_.channels; }

  nlohmann::json report() const;
  /// report.json, frames.csv, observer video and snapshots, camera snapshots.
  void writeOutputs(const std::filesystem::path& dir) const;
  void writeCsv(const std::filesystem::path& file) const;

 private:
  void onRun(const std::string& channel, const uint8_t* data, int size);
  /// The records with every host's stamps in capture's host's clock (clock_alignment.h).
  RunRecords aligned(ClockAlignment* how = nullptr) const;

  Options opt_;
  RunRecords records_;
  RunInfo run_;
  bool has_run_ = false;
  std::unique_ptr<FrameImages> images_;
};

}  // namespace stickies::analyze
