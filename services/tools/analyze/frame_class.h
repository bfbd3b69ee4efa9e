#pragma once
// Which frames make up the run and what happened to each of them.
//
// The frames of the run are the truth_t seqs (the rig rendered them);
// without any truth_t (hardware) the frame_t seqs. The tracking phase is
// every frame from the first one whose pattern is F or ~F on.
//
// In the tracking phase a frame is
//   dropped  when the loop itself says so: a stage answered FRAME_DROPPED,
//            or no stage after capture answered it (neither a fiducial_t
//            nor a command). A record missing from the log is a log gap
//            (log.records_missing), not a dropped frame;
//   lost     when the fiducial tracker's loss detector said LOST or a
//            tracker FAILED (the surface tracker also on LOST);
//   tracked  when the fiducial tracker tracked it and its loss detector
//            trusts it;
//   in a gap when its true alignment is above the gap threshold or no TRACK
//            with content shown answered it;
//   misaligned_shown when the TRACK content shown at its exposure was more
//            than the gap threshold off (at the exposure instant or over the
//            command's display interval).
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "records.h"

namespace stickies::analyze {

struct FrameClass {
  bool tracking = false;  ///< in the tracking phase
  double t_s = 0;         ///< simulated time, else exposure time since the first frame, s
  bool dropped = false, lost = false, gap = false, tracked = false, misaligned_shown = false;
};

/// The seqs of the run, ascending.
std::vector<int64_t> runSeqs(const RunRecords& r);
/// True when any frame has a truth_t (the simulator).
bool hasTruth(const RunRecords& r);
/// The first seq of `seqs` whose pattern is F or ~F.
std::optional<int64_t> firstTrackingSeq(const RunRecords& r, const std::vector<int64_t>& seqs);
bool isFiducialPattern(int8_t pattern);

/// The display interval of the command `f`'s exposure saw; nullptr if unknown.
const ShownRecord* shownAt(const RunRecords& r, const FrameRecord& f);

/// Every frame of the run, in seq order, classified. gap_threshold_px: px.
std::vector<std::pair<int64_t, FrameClass>> classifyRun(const RunRecords& r, double gap_threshold_px);

}  // namespace stickies::analyze
