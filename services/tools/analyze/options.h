#pragma once
// What stickies-analyze is told besides the events (the CLI, main.cpp).
#include <string>
#include <vector>

#include "util/channels.h"

namespace stickies::analyze {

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

}  // namespace stickies::analyze
