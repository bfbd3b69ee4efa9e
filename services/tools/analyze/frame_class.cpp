#include "frame_class.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stickies/fiducial_t.hpp"
#include "stickies/frame_t.hpp"
#include "stickies/surface_t.hpp"

namespace stickies::analyze {

namespace {

int64_t exposureOf(const FrameRecord& f) {
  if (f.truth) return f.truth->exposure_utime;
  return f.capture ? f.capture->exposure_utime : 0;
}

FrameClass classify(const RunRecords& r, int64_t seq, const FrameRecord& f, std::optional<int64_t> first_tracking,
                    int64_t first_exposure, double gap_threshold_px) {
  FrameClass c;
  c.tracking = first_tracking && seq >= *first_tracking;
  if (f.truth && f.truth->sim_time_us >= 0)
    c.t_s = static_cast<double>(f.truth->sim_time_us) * 1e-6;
  else if (f.capture && f.capture->sim_time_us >= 0)
    c.t_s = static_cast<double>(f.capture->sim_time_us) * 1e-6;
  else
    c.t_s = static_cast<double>(exposureOf(f) - first_exposure) * 1e-6;
  if (!c.tracking) return c;
  const SurfaceRecord* s = f.surface ? &*f.surface : nullptr;
  const FiducialRecord* fi = f.fiducial ? &*f.fiducial : nullptr;
  // The loop's own answers, not the log's completeness: the fiducial
  // tracker's or the controller's record of this seq means every stage
  // before it handled the frame, whichever records the logger missed.
  c.dropped = (s && s->status == surface_t::STATUS_FRAME_DROPPED) ||
              (fi && fi->status == fiducial_t::STATUS_FRAME_DROPPED) || (!fi && !f.command);
  c.lost = (fi && (fi->tracking_state == fiducial_t::TRACKING_LOST || fi->status == fiducial_t::STATUS_FAILED)) ||
           (s && (s->status == surface_t::STATUS_FAILED || s->status == surface_t::STATUS_LOST));
  const bool misaligned_now = f.truth && f.truth->alignment_rms_px > gap_threshold_px;
  c.gap = misaligned_now || !f.track_shown;
  c.tracked = fi && fi->tracked() && fi->tracking_state != fiducial_t::TRACKING_LOST;
  // What was shown at this exposure is the command truth_t names; its own
  // record says whether it was TRACK content. A command missing from the
  // log counts as TRACK: the figure may be too high, never too low. Off
  // means off at the exposure instant or over the command's display
  // (alignment_shown, measured only for TRACK content).
  const ShownRecord* shown = shownAt(r, f);
  const bool shown_off = shown && shown->rms >= 0 && shown->rms > gap_threshold_px;
  if (f.truth && f.truth->cmd_seq >= 0 && (misaligned_now || shown_off)) {
    const auto it = r.frames.find(f.truth->cmd_seq);
    c.misaligned_shown = it == r.frames.end() || !it->second.command || it->second.track_shown;
  }
  return c;
}

}  // namespace

bool isFiducialPattern(int8_t p) { return p == frame_t::PATTERN_F || p == frame_t::PATTERN_NOT_F; }

bool hasTruth(const RunRecords& r) {
  return std::any_of(r.frames.begin(), r.frames.end(), [](const auto& e) { return e.second.truth.has_value(); });
}

std::vector<int64_t> runSeqs(const RunRecords& r) {
  const bool any_truth = hasTruth(r);
  std::vector<int64_t> out;
  for (const auto& [seq, f] : r.frames)
    if (any_truth ? f.truth.has_value() : f.capture.has_value()) out.push_back(seq);
  return out;
}

std::optional<int64_t> firstTrackingSeq(const RunRecords& r, const std::vector<int64_t>& seqs) {
  for (int64_t s : seqs)
    if (isFiducialPattern(r.frames.at(s).pattern())) return s;
  return std::nullopt;
}

const ShownRecord* shownAt(const RunRecords& r, const FrameRecord& f) {
  if (!f.truth) return nullptr;
  const auto it = r.shown.find(f.truth->cmd_seq);
  return it == r.shown.end() ? nullptr : &it->second;
}

std::vector<std::pair<int64_t, FrameClass>> classifyRun(const RunRecords& r, double gap_threshold_px) {
  const std::vector<int64_t> seqs = runSeqs(r);
  const auto first = firstTrackingSeq(r, seqs);
  int64_t first_exposure = std::numeric_limits<int64_t>::max();
  for (int64_t s : seqs) first_exposure = std::min(first_exposure, exposureOf(r.frames.at(s)));
  std::vector<std::pair<int64_t, FrameClass>> out;
  out.reserve(seqs.size());
  for (int64_t s : seqs) out.emplace_back(s, classify(r, s, r.frames.at(s), first, first_exposure, gap_threshold_px));
  return out;
}

}  // namespace stickies::analyze
