#pragma once
// report.json of a run: frame counts (frame_class.h), the summaries of the
// per-frame metrics (frame_metrics.h), the gaps (runs of consecutive
// tracking-phase frames in a gap), initialisation, per-service resources
// and log completeness (service_report.h), message counts per channel, the
// run_t fields, and ok with the reasons when not ok.
//
// ok: tracking-phase frames exist, no seq is missing between the first and
// the last frame, no message is malformed, dropped + lost frames are at most
// ok_max_bad_fraction of the tracking phase, no published record is missing
// from the log, alignment p95 is at most gap_threshold_px, and with truth at
// least one alignment was measured.
#include <nlohmann/json.hpp>

#include "options.h"
#include "records.h"

namespace stickies::analyze {

/// What the run_t messages said.
struct RunInfo {
  nlohmann::json fields = nlohmann::json::object();  ///< clock, camera_fps, ... frames_at_end
  bool ended = false;                                ///< a run_t with state END arrived
};

nlohmann::json buildReport(const RunRecords& r, const RunInfo& run, const Options& opt);

}  // namespace stickies::analyze
