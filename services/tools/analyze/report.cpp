#include "report.h"

#include <cmath>
#include <limits>
#include <optional>

#include "frame_class.h"
#include "frame_metrics.h"
#include "service_report.h"
#include "util/config.h"

namespace stickies::analyze {

using nlohmann::json;

namespace {

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json summaryJson(Summary kind, const stats::Summary& s) {
  if (kind == Summary::kLatency) return {{"n", s.n}, {"p50", num(s.p50)}, {"p99", num(s.p99)}, {"max", num(s.max)}};
  return {{"n", s.n}, {"mean", num(s.mean)}, {"p50", num(s.p50)}, {"p95", num(s.p95)}, {"max", num(s.max)}};
}

/// Runs of consecutive tracking-phase frames in a gap.
json gapsJson(const std::vector<std::pair<int64_t, FrameClass>>& frames) {
  json gaps = json::array();
  struct Run {
    int64_t start_seq = 0, end_seq = 0, frames = 0;
    double start_s = 0, end_s = 0;
  };
  std::optional<Run> cur;
  auto close = [&] {
    if (!cur) return;
    gaps.push_back({{"start_s", cur->start_s},
                    {"end_s", cur->end_s},
                    {"frames", cur->frames},
                    {"start_seq", cur->start_seq},
                    {"end_seq", cur->end_seq}});
    cur.reset();
  };
  for (const auto& [seq, c] : frames) {
    if (!c.tracking) continue;
    if (c.gap) {
      if (!cur) cur = Run{seq, seq, 0, c.t_s, c.t_s};
      cur->end_seq = seq;
      cur->end_s = c.t_s;
      ++cur->frames;
    } else {
      close();
    }
  }
  close();
  return gaps;
}

json initJson(const RunRecords& r, const std::vector<int64_t>& seqs, std::optional<int64_t> first) {
  int64_t init_frames = 0;
  for (int64_t s : seqs)
    if (!first || s < *first) ++init_frames;
  int64_t first_templates_seq = -1, best_id = std::numeric_limits<int64_t>::max();
  for (const auto& t : r.templates)
    if (t.id < best_id) best_id = t.id, first_templates_seq = t.seq;
  return {{"frames", init_frames},
          {"attempts", static_cast<int64_t>(r.templates.size())},
          {"first_templates_seq", first_templates_seq},
          {"resumes", r.resumes},
          {"reacquisitions", r.reacquired},  // of the attempts: the last surface found again
          {"first_tracking_seq", first ? json(*first) : json(nullptr)}};
}

}  // namespace

json buildReport(const RunRecords& r, const RunInfo& run_info, const Options& opt) {
  const auto frames = classifyRun(r, opt.gap_threshold_px);
  const std::vector<int64_t> seqs = runSeqs(r);
  const auto first = firstTrackingSeq(r, seqs);
  const bool any_truth = hasTruth(r);

  int64_t phase = 0, tracked = 0, dropped = 0, lost = 0, reinit = 0, misaligned_shown = 0, hidden = 0;
  for (const auto& [seq, c] : frames) {
    if (!c.tracking) continue;
    const FrameRecord& f = r.frames.at(seq);
    ++phase;
    tracked += c.tracked;
    misaligned_shown += c.misaligned_shown;
    hidden += f.track_hidden;
    if (!isFiducialPattern(f.pattern())) ++reinit;
    dropped += c.dropped;
    lost += c.lost;
  }

  json rep;
  rep["frames"] = static_cast<int64_t>(seqs.size());
  // Seqs absent between the first and last frame: messages lost on the way
  // (a live subscriber or logger that could not keep up).
  const int64_t missing_seqs =
      seqs.empty() ? 0 : (seqs.back() - seqs.front() + 1) - static_cast<int64_t>(seqs.size());
  rep["missing_seqs"] = missing_seqs;
  rep["has_truth"] = any_truth;
  // Frames capture published with the simulator's time on them: only the
  // sim paths do (the sim backend, pattern_source sim); a twin run has none.
  int64_t captured = 0, with_sim_time = 0;
  for (const auto& [seq, f] : r.frames)
    if (f.capture) {
      ++captured;
      with_sim_time += f.capture->sim_time_us != -1;
    }
  rep["captured_frames"] = captured;
  rep["frames_with_sim_time"] = with_sim_time;
  rep["tracking_phase_frames"] = phase;
  rep["tracked_frames"] = tracked;
  rep["misaligned_shown_frames"] = misaligned_shown;
  rep["content_hidden_frames"] = hidden;  // answered by a TRACK with its content hidden (not trusted)
  rep["dropped_frames"] = dropped;
  rep["lost_frames"] = lost;
  rep["reinit_frames"] = reinit;
  const auto summaries = summarizeMetrics(r, frames);
  for (const FrameMetric& m : frameMetrics())
    if (m.summary != Summary::kNone)
      rep[json::json_pointer(m.report_key)] = summaryJson(m.summary, summaries.at(m.column));
  rep["gap_threshold_px"] = opt.gap_threshold_px;
  rep["gaps"] = gapsJson(frames);
  rep["init"] = initJson(r, seqs, first);
  rep["services"] = servicesJson(r.beats, first);

  json msgs = json::object();
  int64_t malformed = 0;
  for (const auto& [key, member] : Channels::table()) msgs[opt.channels.*member] = {{"count", 0}, {"malformed", 0}};
  for (const auto& [name, c] : r.received) {
    msgs[name] = {{"count", c.count}, {"malformed", c.malformed}};
    malformed += c.malformed;
  }
  rep["messages"] = msgs;
  rep["log"] = logJson(opt.publish_counts_dir, r.received);

  json run = {{"clock", nullptr}, {"camera_fps", nullptr}, {"latency_frames", nullptr}, {"seed", nullptr}};
  for (const auto& [k, v] : run_info.fields.items()) run[k] = v;
  run["ended"] = run_info.ended;
  rep["run"] = run;

  const stats::Summary& align = summaries.at("alignment_rms");
  json reasons = json::array();
  if (phase == 0) reasons.push_back("no tracking-phase frames");
  if (missing_seqs > 0)
    reasons.push_back(std::to_string(missing_seqs) + " frames missing from the log (lost messages)");
  if (malformed > 0) reasons.push_back(std::to_string(malformed) + " malformed messages");
  const double bad_frac = phase > 0 ? static_cast<double>(dropped + lost) / static_cast<double>(phase) : 0.0;
  if (bad_frac > opt.ok_max_bad_fraction)
    reasons.push_back("dropped + lost frames are " + std::to_string(dropped + lost) + " of " + std::to_string(phase));
  const int64_t log_missing =
      rep["log"]["records_missing_total"].is_number() ? rep["log"]["records_missing_total"].get<int64_t>() : 0;
  if (log_missing > 0) reasons.push_back(std::to_string(log_missing) + " records published but not in the log");
  if (align.n > 0 && align.p95 > opt.gap_threshold_px)
    reasons.push_back("alignment RMS p95 above " + formatNumber(opt.gap_threshold_px) + " px");
  if (any_truth && phase > 0 && align.n == 0) reasons.push_back("no valid alignment measurement");
  rep["ok"] = reasons.empty();
  rep["ok_reasons"] = reasons;
  return rep;
}

}  // namespace stickies::analyze
