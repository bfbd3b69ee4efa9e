#pragma once
// Where the analysis gets its events: lcm-logger logs (offline) or the live
// LCM URLs. Both hand (channel, receive utime, bytes) to LoopAnalysis.
#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "loop_analysis.h"

namespace stickies::analyze {

/// Reads the control log and (optionally) the bulk log, interleaved by their
/// receive timestamps as a live subscriber would have seen them. Throws
/// std::runtime_error when a log cannot be opened. Returns the events read.
int64_t readLogs(LoopAnalysis& a, const std::filesystem::path& log,
                 const std::optional<std::filesystem::path>& frames_log);

struct LiveOptions {
  std::string url;       // control
  std::string bulk_url;  // observer / frame record; not opened twice when equal to url
  std::vector<std::string> group_urls;  // lcm.groups: the channels moved off the control URL
  double timeout_s = 5;  // finish after this much silence
  double linger_s = 1;   // keep collecting this long after run_t END (late replies of the last frames)
  const std::atomic<bool>* stop = nullptr;  // set from a signal handler or another thread
};

/// Subscribes to every channel of every URL (control, bulk, groups) and feeds `a` until run_t END
/// (+ linger), `*stop`, or silence. Throws std::runtime_error when LCM
/// cannot be opened. Returns why it finished ("end", "stopped", "timeout").
std::string runLive(LoopAnalysis& a, const LiveOptions& o);

}  // namespace stickies::analyze
