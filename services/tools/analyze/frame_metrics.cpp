#include "frame_metrics.h"

#include <cmath>

namespace stickies::analyze {

namespace {

constexpr double kNaN = NAN;

double rms4(const double a[4][2], const double b[4][2]) {
  double s = 0;
  for (int i = 0; i < 4; ++i) {
    const double dx = a[i][0] - b[i][0], dy = a[i][1] - b[i][1];
    s += dx * dx + dy * dy;
  }
  return std::sqrt(s / 4.0);
}

/// later - earlier in ms; NaN when either utime is unset (<= 0).
double ms(int64_t later, int64_t earlier) {
  if (later <= 0 || earlier <= 0) return kNaN;
  return static_cast<double>(later - earlier) / 1000.0;
}

bool fiducialTracked(const FrameRecord& f) { return f.fiducial && f.fiducial->tracked(); }
bool surfaceTracked(const FrameRecord& f) { return f.surface && f.surface->tracked(); }
bool surfaceHasCorners(const FrameRecord& f) { return f.surface && f.surface->hasCorners(); }

/// The projector's forward time of the frame's command: its state, else its sim copy, else the command's own.
int64_t forwardUtime(const FrameRecord& f) {
  if (f.state_forward) return f.state_forward->forward_utime;
  if (f.sim_forward) return f.sim_forward->forward_utime;
  return f.command->forward_utime;
}

MetricValue flag(bool b) { return int64_t{b}; }

const std::vector<FrameMetric> kMetrics = {
    {"seq", "id", Summary::kNone, "", [](const FrameContext& c) -> MetricValue { return c.seq; }},
    {"t_s", "s", Summary::kNone, "", [](const FrameContext& c) -> MetricValue { return c.cls.t_s; }},
    {"pattern", "id", Summary::kNone, "",
     [](const FrameContext& c) -> MetricValue { return int64_t{c.record.pattern()}; }},
    {"tracking", "flag", Summary::kNone, "", [](const FrameContext& c) { return flag(c.cls.tracking); }},
    // Top-left corners: the true surface and fiducial, the trackers' answers.
    {"truth_surface_tl_x", "px", Summary::kNone, "",
     [](const FrameContext& c) -> MetricValue {
       const auto& t = c.record.truth;
       return t && t->surface_valid ? t->surface[0][0] : kNaN;
     }},
    {"truth_surface_tl_y", "px", Summary::kNone, "",
     [](const FrameContext& c) -> MetricValue {
       const auto& t = c.record.truth;
       return t && t->surface_valid ? t->surface[0][1] : kNaN;
     }},
    {"truth_fiducial_tl_x", "px", Summary::kNone, "",
     [](const FrameContext& c) -> MetricValue {
       const auto& t = c.record.truth;
       return t && t->fiducial_valid ? t->fiducial[0][0] : kNaN;
     }},
    {"truth_fiducial_tl_y", "px", Summary::kNone, "",
     [](const FrameContext& c) -> MetricValue {
       const auto& t = c.record.truth;
       return t && t->fiducial_valid ? t->fiducial[0][1] : kNaN;
     }},
    {"surface_tl_x", "px", Summary::kNone, "",
     [](const FrameContext& c) -> MetricValue {
       return surfaceHasCorners(c.record) ? c.record.surface->corners[0][0] : kNaN;
     }},
    {"surface_tl_y", "px", Summary::kNone, "",
     [](const FrameContext& c) -> MetricValue {
       return surfaceHasCorners(c.record) ? c.record.surface->corners[0][1] : kNaN;
     }},
    {"fiducial_tl_x", "px", Summary::kNone, "",
     [](const FrameContext& c) -> MetricValue {
       return fiducialTracked(c.record) ? c.record.fiducial->corners[0][0] : kNaN;
     }},
    {"fiducial_tl_y", "px", Summary::kNone, "",
     [](const FrameContext& c) -> MetricValue {
       return fiducialTracked(c.record) ? c.record.fiducial->corners[0][1] : kNaN;
     }},
    // The true alignment of the projected fiducial with the surface at the exposure (truth_t).
    {"alignment_rms", "px", Summary::kError, "/alignment_rms_px",
     [](const FrameContext& c) -> MetricValue {
       const auto& t = c.record.truth;
       return t && t->alignment_rms_px >= 0 ? t->alignment_rms_px : kNaN;
     }},
    // The paper's measure: the tracked fiducial against the tracked surface.
    {"visual_rms", "px", Summary::kError, "/visual_rms_px",
     [](const FrameContext& c) -> MetricValue {
       const auto& f = c.record;
       return fiducialTracked(f) ? rms4(f.fiducial->corners, f.fiducial->surface_corners) : kNaN;
     }},
    {"surface_err", "px", Summary::kError, "/tracking_rms_px/surface",
     [](const FrameContext& c) -> MetricValue {
       const auto& f = c.record;
       return surfaceTracked(f) && f.truth && f.truth->surface_valid ? rms4(f.surface->corners, f.truth->surface)
                                                                      : kNaN;
     }},
    {"fiducial_err", "px", Summary::kError, "/tracking_rms_px/fiducial",
     [](const FrameContext& c) -> MetricValue {
       const auto& f = c.record;
       return fiducialTracked(f) && f.truth && f.truth->fiducial_valid
                  ? rms4(f.fiducial->corners, f.truth->fiducial)
                  : kNaN;
     }},
    // Latencies: *_in is the wait between a stage's input and the previous
    // stage's publication; the others are a stage's own time, input to publish.
    {"capture_ms", "ms", Summary::kLatency, "/latency_ms/capture",
     [](const FrameContext& c) -> MetricValue {
       const auto& f = c.record.capture;
       return f ? ms(f->publish_utime, f->exposure_utime) : kNaN;
     }},
    {"surface_in_ms", "ms", Summary::kLatency, "/latency_ms/surface_in",
     [](const FrameContext& c) -> MetricValue {
       const auto& f = c.record;
       return f.surface && f.capture ? ms(f.surface->input_utime, f.capture->publish_utime) : kNaN;
     }},
    {"surface_ms", "ms", Summary::kLatency, "/latency_ms/surface",
     [](const FrameContext& c) -> MetricValue {
       const auto& s = c.record.surface;
       return s ? ms(s->publish_utime, s->input_utime) : kNaN;
     }},
    {"fiducial_in_ms", "ms", Summary::kLatency, "/latency_ms/fiducial_in",
     [](const FrameContext& c) -> MetricValue {
       const auto& f = c.record;
       return f.fiducial && f.surface ? ms(f.fiducial->input_utime, f.surface->publish_utime) : kNaN;
     }},
    {"fiducial_ms", "ms", Summary::kLatency, "/latency_ms/fiducial",
     [](const FrameContext& c) -> MetricValue {
       const auto& fi = c.record.fiducial;
       return fi ? ms(fi->publish_utime, fi->input_utime) : kNaN;
     }},
    {"controller_in_ms", "ms", Summary::kLatency, "/latency_ms/controller_in",
     [](const FrameContext& c) -> MetricValue {
       const auto& f = c.record;
       return f.command && f.fiducial ? ms(f.command->input_utime, f.fiducial->publish_utime) : kNaN;
     }},
    {"controller_ms", "ms", Summary::kLatency, "/latency_ms/controller",
     [](const FrameContext& c) -> MetricValue {
       const auto& cmd = c.record.command;
       return cmd ? ms(cmd->publish_utime, cmd->input_utime) : kNaN;
     }},
    {"projector_ms", "ms", Summary::kLatency, "/latency_ms/projector",
     [](const FrameContext& c) -> MetricValue {
       const auto& f = c.record;
       return f.command ? ms(forwardUtime(f), f.command->publish_utime) : kNaN;
     }},
    // Exposure to the projector's forward of the command answering it.
    {"capture_to_command_ms", "ms", Summary::kLatency, "/latency_ms/capture_to_command",
     [](const FrameContext& c) -> MetricValue {
       const auto& f = c.record;
       if (f.state_forward) return ms(f.state_forward->forward_utime, f.state_forward->exposure_utime);
       if (f.sim_forward) return ms(f.sim_forward->forward_utime, f.sim_forward->exposure_utime);
       return kNaN;
     }},
    {"track_cmd", "flag", Summary::kNone, "", [](const FrameContext& c) { return flag(c.record.track_shown); }},
    {"dropped", "flag", Summary::kNone, "", [](const FrameContext& c) { return flag(c.cls.dropped); }},
    {"lost", "flag", Summary::kNone, "", [](const FrameContext& c) { return flag(c.cls.lost); }},
    {"gap", "flag", Summary::kNone, "", [](const FrameContext& c) { return flag(c.cls.gap); }},
    {"exposure_utime", "us", Summary::kNone, "",
     [](const FrameContext& c) -> MetricValue {
       const auto& f = c.record;
       return f.truth ? f.truth->exposure_utime : f.capture ? f.capture->exposure_utime : int64_t{0};
     }},
    // The alignment as a person sees it: over the display interval of the command this exposure saw.
    {"alignment_shown", "px", Summary::kError, "/alignment_shown_px",
     [](const FrameContext& c) -> MetricValue { return c.shown && c.shown->rms >= 0 ? c.shown->rms : kNaN; }},
    {"alignment_shown_max", "px", Summary::kNone, "",
     [](const FrameContext& c) -> MetricValue { return c.shown && c.shown->max >= 0 ? c.shown->max : kNaN; }},
    {"tracked", "flag", Summary::kNone, "", [](const FrameContext& c) { return flag(c.cls.tracked); }},
    {"misaligned_shown", "flag", Summary::kNone, "",
     [](const FrameContext& c) { return flag(c.cls.misaligned_shown); }},
    // Which command this exposure saw: how many frames older than the
    // exposure its own frame is (-1 unknown), and for how many binary frames
    // it was shown (a late command is shown fewer, the one before it more).
    {"shown_cmd_age", "frames", Summary::kNone, "",
     [](const FrameContext& c) -> MetricValue {
       const auto& t = c.record.truth;
       return t && t->cmd_seq >= 0 ? c.seq - t->cmd_seq : int64_t{-1};
     }},
    {"shown_binary_frames", "binary frames", Summary::kNone, "",
     [](const FrameContext& c) -> MetricValue { return c.shown ? int64_t{c.shown->binary_frames} : int64_t{-1}; }},
};

}  // namespace

const std::vector<FrameMetric>& frameMetrics() { return kMetrics; }

std::map<std::string, stats::Summary> summarizeMetrics(const RunRecords& r,
                                                        const std::vector<std::pair<int64_t, FrameClass>>& frames) {
  std::map<std::string, stats::Summary> out;
  for (const FrameMetric& m : kMetrics) {
    if (m.summary == Summary::kNone) continue;
    std::vector<double> values;
    for (const auto& [seq, cls] : frames) {
      if (!cls.tracking) continue;
      const FrameRecord& f = r.frames.at(seq);
      values.push_back(std::get<double>(m.value(FrameContext{seq, f, cls, shownAt(r, f)})));
    }
    out[m.column] = stats::summarize(std::move(values));
  }
  return out;
}

}  // namespace stickies::analyze
