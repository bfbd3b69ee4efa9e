#include "loop_analysis.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>

#include <spdlog/spdlog.h>

#include "frame_images.h"
#include "stickies/fiducial_t.hpp"
#include "stickies/frame_t.hpp"
#include "stickies/heartbeat_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/projector_cmd_t.hpp"
#include "stickies/projector_state_t.hpp"
#include "stickies/run_t.hpp"
#include "stickies/supervisor_t.hpp"
#include "stickies/surface_t.hpp"
#include "stickies/templates_t.hpp"
#include "stickies/tracking_status_t.hpp"
#include "stickies/truth_t.hpp"
#include "support/lcm_decode.h"
#include "support/publish_counts.h"

namespace stickies::analyze {

using nlohmann::json;

double percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(sorted.size() - 1, lo + 1);
  const double w = pos - static_cast<double>(lo);
  return sorted[lo] + w * (sorted[hi] - sorted[lo]);
}

Stats computeStats(std::vector<double> v) {
  Stats s;
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  s.n = v.size();
  if (v.empty()) {
    s.mean = s.p50 = s.p95 = s.p99 = s.max = NAN;
    return s;
  }
  std::sort(v.begin(), v.end());  // sorted sum: the same mean whatever the arrival order
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  s.p50 = percentile(v, 0.50);
  s.p95 = percentile(v, 0.95);
  s.p99 = percentile(v, 0.99);
  s.max = v.back();
  return s;
}

namespace {

int64_t fingerprint(const uint8_t* d, int size) {
  if (size < 8) return 0;
  uint64_t h = 0;
  for (int i = 0; i < 8; ++i) h = (h << 8) | d[i];
  return static_cast<int64_t>(h);
}

template <typename M>
bool decodeExact(M& m, const uint8_t* data, int size) {
  return size >= 0 && svc::decodeMessage(m, data, static_cast<size_t>(size)) == size;
}

bool finite4x2(const double q[4][2]) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j)
      if (!std::isfinite(q[i][j])) return false;
  return true;
}

void copy4x2(double dst[4][2], const double src[4][2]) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) dst[i][j] = src[i][j];
}

double rms4(const double a[4][2], const double b[4][2]) {
  double s = 0;
  for (int i = 0; i < 4; ++i) {
    const double dx = a[i][0] - b[i][0], dy = a[i][1] - b[i][1];
    s += dx * dx + dy * dy;
  }
  return std::sqrt(s / 4.0);
}

double ms(int64_t later, int64_t earlier) {
  if (later <= 0 || earlier <= 0) return NAN;
  return static_cast<double>(later - earlier) / 1000.0;
}

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json rmsJson(const Stats& s) {
  return {{"n", s.n}, {"mean", num(s.mean)}, {"p50", num(s.p50)}, {"p95", num(s.p95)}, {"max", num(s.max)}};
}
json latJson(const Stats& s) { return {{"n", s.n}, {"p50", num(s.p50)}, {"p99", num(s.p99)}, {"max", num(s.max)}}; }

bool isFiducialPattern(int8_t p) { return p == frame_t::PATTERN_F || p == frame_t::PATTERN_NOT_F; }

}  // namespace

LoopAnalysis::LoopAnalysis(Options opt)
    : opt_(std::move(opt)), images_(std::make_unique<FrameImages>(opt_.max_video_frames, opt_.snapshot_pool)) {}

LoopAnalysis::~LoopAnalysis() = default;

void LoopAnalysis::addEvent(const std::string& channel, int64_t recv_utime, const void* data, size_t size) {
  // LCM's own start-up probe: not the loop's, and whether a live subscriber
  // sees another process's probe depends on timing.
  if (channel == "LCM_SELF_TEST") return;
  ChannelCount& c = counts_[channel];
  ++c.count;
  if (size > static_cast<size_t>(std::numeric_limits<int>::max())) {
    ++c.malformed;
    return;
  }
  try {
    handle(channel, static_cast<const uint8_t*>(data), static_cast<int>(size), recv_utime);
  } catch (const std::exception& e) {  // e.g. bad_alloc for an absurd array size
    ++c.malformed;
    spdlog::warn("{}: message dropped: {}", channel, e.what());
  }
}

void LoopAnalysis::onRun(const std::string& channel, const uint8_t* d, int n) {
  run_t m{};
  if (!decodeExact(m, d, n) || !std::isfinite(m.camera_fps) || !std::isfinite(m.binary_fps) ||
      !std::isfinite(m.latency_frames)) {
    ++counts_[channel].malformed;
    return;
  }
  if (!has_run_ || m.state == run_t::STATE_START) {
    run_["clock"] = m.clock;
    run_["camera_fps"] = m.camera_fps;
    run_["binary_fps"] = m.binary_fps;
    run_["latency_frames"] = m.latency_frames;
    run_["seed"] = m.seed;
    run_["content_width"] = m.content_width;
    run_["content_height"] = m.content_height;
  }
  if (m.state == run_t::STATE_END) {
    ended_ = true;
    run_["frames_at_end"] = m.frames;
  }
  if (!has_run_ && opt_.channels_from_run && !m.config_yaml.empty()) {
    try {
      Config cfg = Config::parse(m.config_yaml, "run_t.config_yaml");
      for (const auto& o : opt_.overrides) cfg.applyOverride(o);
      opt_.channels = parseChannels(cfg);
    } catch (const ConfigError& e) {
      spdlog::warn("channel names from the run's config_yaml ignored: {}", e.what());
    }
  }
  has_run_ = true;
}

void LoopAnalysis::handle(const std::string& channel, const uint8_t* d, int n, int64_t /*recv_utime*/) {
  const Channels& ch = opt_.channels;
  auto bad = [&] { ++counts_[channel].malformed; };
  // run_t is recognised by its fingerprint on any channel: it says what the
  // other channels are called.
  if (fingerprint(d, n) == run_t::getHash()) {
    onRun(channel, d, n);
    return;
  }
  if (channel == ch.run) {
    bad();
  } else if (channel == ch.truth) {
    truth_t m{};
    if (!decodeExact(m, d, n) || !std::isfinite(m.alignment_rms_px) ||
        (m.surface_valid && !finite4x2(m.surface_corners)) || (m.fiducial_valid && !finite4x2(m.fiducial_corners)))
      return bad();
    Frame& f = at(m.seq);
    if (f.has_truth) return;
    f.has_truth = true;
    f.t_sim_us = m.sim_time_us;
    f.t_exposure = m.exposure_utime;
    f.t_pattern = m.pattern;
    f.t_cmd_seq = m.projector_cmd_seq;
    f.t_surface_valid = m.surface_valid;
    f.t_fiducial_valid = m.fiducial_valid;
    copy4x2(f.t_surface, m.surface_corners);
    copy4x2(f.t_fiducial, m.fiducial_corners);
    f.t_alignment = m.alignment_rms_px;
    // Display intervals by command seq; the projector's own commands (seq < 0)
    // can repeat a seq, so they cannot be told apart and are left out.
    for (int i = 0; i < m.shown_n; ++i) {
      const size_t k = static_cast<size_t>(i);
      if (m.shown_cmd_seq[k] < 0 || !std::isfinite(m.shown_alignment_rms_px[k]) ||
          !std::isfinite(m.shown_alignment_max_px[k]))
        continue;
      shown_.try_emplace(m.shown_cmd_seq[k],
                         Shown{m.shown_binary_frames[k], m.shown_alignment_rms_px[k], m.shown_alignment_max_px[k]});
    }
  } else if (channel == ch.frame) {
    frame_t m{};
    if (!decodeExact(m, d, n) || !finite4x2(m.projector_corners) || !std::isfinite(m.exposure_us) ||
        !std::isfinite(m.gain))
      return bad();
    Frame& f = at(m.seq);
    if (f.has_frame) return;
    f.has_frame = true;
    f.f_exposure = m.exposure_utime;
    f.f_publish = m.publish_utime;
    f.f_sim_us = m.sim_time_us;
    f.f_pattern = m.pattern;
  } else if (channel == ch.observer || channel == ch.frame_record) {
    frame_t m{};
    if (!decodeExact(m, d, n)) return bad();
    std::string why;
    const cv::Mat img = inlineImage(m, &why);
    if (img.empty()) {
      if (counts_[channel].malformed < 5) spdlog::warn("{}: frame {} without usable pixels: {}", channel, m.seq, why);
      return bad();
    }
    if (channel == ch.observer)
      images_->addObserver(m.seq, m.sim_time_us, img);
    else
      images_->addCamera(m.seq, img);
  } else if (channel == ch.sim_camera) {
    frame_t m{};
    if (!decodeExact(m, d, n)) return bad();
  } else if (channel == ch.surface) {
    surface_t m{};
    if (!decodeExact(m, d, n)) return bad();
    const bool valid = m.status == surface_t::STATUS_TRACKED || m.status == surface_t::STATUS_INIT_OK;
    if (valid && !finite4x2(m.corners)) return bad();
    Frame& f = at(m.seq);
    if (f.has_surface) return;
    f.has_surface = true;
    f.s_status = m.status;
    f.s_input = m.input_utime;
    f.s_publish = m.publish_utime;
    copy4x2(f.s_corners, m.corners);
  } else if (channel == ch.fiducial) {
    fiducial_t m{};
    if (!decodeExact(m, d, n)) return bad();
    if (m.status == fiducial_t::STATUS_TRACKED && (!finite4x2(m.corners) || !finite4x2(m.surface_corners)))
      return bad();
    Frame& f = at(m.seq);
    if (f.has_fiducial) return;
    f.has_fiducial = true;
    f.fi_status = m.status;
    f.fi_state = m.tracking_state;
    f.fi_converged = m.converged;
    f.fi_input = m.input_utime;
    f.fi_publish = m.publish_utime;
    copy4x2(f.fi_corners, m.corners);
    copy4x2(f.fi_surface, m.surface_corners);
  } else if (channel == ch.projector_cmd || channel == ch.sim_projector) {
    projector_cmd_t m{};
    if (!decodeExact(m, d, n)) return bad();
    if (m.mode == projector_cmd_t::MODE_TRACK && !finite4x2(m.fiducial_corners)) return bad();
    Frame& f = at(m.seq);
    if (channel == ch.projector_cmd) {
      // TRACK with its content hidden shows the fiducial only: no content, a gap.
      if (m.mode == projector_cmd_t::MODE_TRACK) (m.content_hidden ? f.cmd_hidden : f.cmd_track) = true;
      if (f.has_cmd) return;
      f.has_cmd = true;
      f.c_exposure = m.exposure_utime;
      f.c_input = m.input_utime;
      f.c_publish = m.publish_utime;
      f.c_forward = m.forward_utime;
    } else {
      if (f.has_sim_cmd) return;
      f.has_sim_cmd = true;
      f.sp_exposure = m.exposure_utime;
      f.sp_forward = m.forward_utime;
    }
  } else if (channel == ch.projector_state) {
    projector_state_t m{};
    if (!decodeExact(m, d, n)) return bad();
    if (m.cmd_seq < 0) return;
    Frame& f = at(m.cmd_seq);
    if (f.has_state) return;  // idle repeats of the same command
    f.has_state = true;
    f.st_exposure = m.cmd_exposure_utime;
    f.st_forward = m.cmd_forward_utime;
  } else if (channel == ch.templates) {
    templates_t m{};
    if (!decodeExact(m, d, n)) return bad();
    if (m.resume) {
      ++resumes_;  // a supervisor's republication after a restart, not an initialisation
    } else {
      templates_.emplace_back(m.id, m.seq);
      reacquired_ += m.reacquired;
    }
  } else if (channel == ch.heartbeat) {
    heartbeat_t m{};
    if (!decodeExact(m, d, n)) return bad();
    beats_[m.service].push_back(Beat{m.utime, m.progress, m.last_seq, m.heap_allocs, m.cpu_us, m.pid, m.rss_kb, m.state});
  } else if (channel == ch.tracking_status) {
    tracking_status_t m{};
    if (!decodeExact(m, d, n)) return bad();
  } else if (channel == ch.mode || channel == ch.mode_request) {
    mode_t m{};
    if (!decodeExact(m, d, n) || !finite4x2(m.rect)) return bad();
  } else if (channel == ch.supervisor) {
    supervisor_t m{};
    if (!decodeExact(m, d, n)) return bad();
  }
  // Any other channel: counted only.
}

nlohmann::json LoopAnalysis::servicesJson(std::optional<int64_t> first_tracking) const {
  // Per service, over its last process (the pid of its last heartbeat): the
  // steady window runs from its first RUNNING heartbeat at least
  // kSettleFrames after the loop started tracking (start-up, templates and
  // the first frames' warm-up are over) to its last RUNNING heartbeat.
  // Allocations per frame = allocations / progress over that window.
  constexpr int64_t kSettleFrames = 100;
  json out = json::object();
  for (const auto& [name, arrived] : beats_) {
    if (arrived.empty()) continue;
    // In publication order, whatever order the log or a live subscriber saw.
    std::vector<Beat> beats = arrived;
    std::stable_sort(beats.begin(), beats.end(), [](const Beat& x, const Beat& y) { return x.utime < y.utime; });
    const int32_t pid = beats.back().pid;
    int64_t pids = 0;
    for (size_t i = 0; i < beats.size(); ++i)
      if (i == 0 || beats[i].pid != beats[i - 1].pid) ++pids;
    const Beat* a = nullptr;
    const Beat* b = nullptr;
    for (const Beat& x : beats) {
      if (x.pid != pid || x.state != heartbeat_t::RUNNING) continue;
      if (!a) {
        const bool settled = first_tracking ? x.last_seq >= *first_tracking + kSettleFrames : true;
        if (settled) a = &x;
      }
      b = &x;
    }
    json j = {{"heartbeats", static_cast<int64_t>(beats.size())}, {"processes", pids}, {"steady", nullptr}};
    if (a && b && b->utime > a->utime) {
      const double secs = static_cast<double>(b->utime - a->utime) * 1e-6;
      const int64_t frames = b->progress - a->progress;
      json st = {{"seconds", secs}, {"progress", frames}, {"cpu_pct", static_cast<double>(b->cpu_us - a->cpu_us) * 1e-4 / secs},
                 {"rss_kb_start", a->rss_kb}, {"rss_kb_end", b->rss_kb}};
      if (a->heap_allocs >= 0 && b->heap_allocs >= 0) {
        const int64_t allocs = b->heap_allocs - a->heap_allocs;
        st["allocations"] = allocs;
        st["allocations_per_s"] = static_cast<double>(allocs) / secs;
        st["allocations_per_frame"] = frames > 0 ? json(static_cast<double>(allocs) / static_cast<double>(frames)) : json(nullptr);
      } else {
        st["allocations"] = nullptr;  // not counted (sanitizer build)
        st["allocations_per_s"] = nullptr;
        st["allocations_per_frame"] = nullptr;
      }
      j["steady"] = st;
    }
    out[name] = j;
  }
  return out;
}

json LoopAnalysis::logJson() const {
  json j = {{"publish_counts", nullptr}, {"records_missing", nullptr}, {"records_missing_total", nullptr}};
  if (opt_.publish_counts_dir.empty()) return j;
  std::vector<svc::PublishCounts::Count> counts;
  try {
    counts = svc::PublishCounts::readDir(opt_.publish_counts_dir);
  } catch (const std::exception& e) {
    spdlog::warn("log completeness not known: {}", e.what());
    return j;
  }
  // Per URL: a URL none of whose channels is in the logs read was not
  // recorded here (the bulk URL without frames.lcmlog), so it is left out.
  std::map<std::string, std::map<std::string, uint64_t>> by_url;
  for (const auto& c : counts) by_url[c.url][c.channel] += c.count;
  std::map<std::string, int64_t> published;
  for (const auto& [url, chans] : by_url) {
    bool recorded = false;
    for (const auto& [ch, n] : chans) recorded |= counts_.count(ch) > 0;
    if (!recorded) continue;
    for (const auto& [ch, n] : chans) published[ch] += static_cast<int64_t>(n);
  }
  json pub = json::object(), missing = json::object();
  int64_t total = 0;
  for (const auto& [ch, n] : published) {
    const auto it = counts_.find(ch);
    const int64_t logged = it == counts_.end() ? 0 : it->second.count;
    pub[ch] = n;
    // More in the log than published: a second publisher outside the counts
    // (lcm-logplayer, a tool); not a loss.
    const int64_t m = std::max<int64_t>(0, n - logged);
    missing[ch] = m;
    total += m;
  }
  j["publish_counts"] = pub;
  j["records_missing"] = missing;
  j["records_missing_total"] = total;
  return j;
}

double LoopAnalysis::shownPx(const Frame& f) const {
  const auto it = f.has_truth ? shown_.find(f.t_cmd_seq) : shown_.end();
  return it != shown_.end() && it->second.rms >= 0 ? it->second.rms : NAN;
}

double LoopAnalysis::shownMaxPx(const Frame& f) const {
  const auto it = f.has_truth ? shown_.find(f.t_cmd_seq) : shown_.end();
  return it != shown_.end() && it->second.max >= 0 ? it->second.max : NAN;
}

std::vector<int64_t> LoopAnalysis::universe() const {
  bool any_truth = false;
  for (const auto& [seq, f] : frames_) any_truth |= f.has_truth;
  std::vector<int64_t> out;
  for (const auto& [seq, f] : frames_)
    if (any_truth ? f.has_truth : f.has_frame) out.push_back(seq);
  return out;
}

std::optional<int64_t> LoopAnalysis::firstTrackingSeq(const std::vector<int64_t>& seqs) const {
  for (int64_t s : seqs)
    if (isFiducialPattern(frames_.at(s).pattern())) return s;
  return std::nullopt;
}

LoopAnalysis::Derived LoopAnalysis::derive(int64_t seq, const Frame& f, std::optional<int64_t> first_tracking,
                                           int64_t first_exposure) const {
  Derived d;
  d.tracking = first_tracking && seq >= *first_tracking;
  if (f.has_truth && f.t_sim_us >= 0)
    d.t_s = static_cast<double>(f.t_sim_us) * 1e-6;
  else if (f.has_frame && f.f_sim_us >= 0)
    d.t_s = static_cast<double>(f.f_sim_us) * 1e-6;
  else {
    const int64_t e = f.has_truth ? f.t_exposure : f.f_exposure;
    d.t_s = static_cast<double>(e - first_exposure) * 1e-6;
  }
  const bool s_ok = f.has_surface && f.s_status == surface_t::STATUS_TRACKED;
  const bool fi_ok = f.has_fiducial && f.fi_status == fiducial_t::STATUS_TRACKED;
  if (fi_ok) d.visual_rms = rms4(f.fi_corners, f.fi_surface);
  if (s_ok && f.has_truth && f.t_surface_valid) d.surface_err = rms4(f.s_corners, f.t_surface);
  if (fi_ok && f.has_truth && f.t_fiducial_valid) d.fiducial_err = rms4(f.fi_corners, f.t_fiducial);
  if (f.has_frame) d.capture = ms(f.f_publish, f.f_exposure);
  if (f.has_surface) {
    d.surface = ms(f.s_publish, f.s_input);
    if (f.has_frame) d.surface_in = ms(f.s_input, f.f_publish);
  }
  if (f.has_fiducial) {
    d.fiducial = ms(f.fi_publish, f.fi_input);
    if (f.has_surface) d.fiducial_in = ms(f.fi_input, f.s_publish);
  }
  if (f.has_cmd) {
    d.controller = ms(f.c_publish, f.c_input);
    if (f.has_fiducial) d.controller_in = ms(f.c_input, f.fi_publish);
    const int64_t forward = f.has_state ? f.st_forward : f.has_sim_cmd ? f.sp_forward : f.c_forward;
    d.projector = ms(forward, f.c_publish);
  }
  if (f.has_state)
    d.capture_to_command = ms(f.st_forward, f.st_exposure);
  else if (f.has_sim_cmd)
    d.capture_to_command = ms(f.sp_forward, f.sp_exposure);
  if (d.tracking) {
    // The loop's own answers, not the log's completeness: the fiducial
    // tracker's or the controller's record of this seq means every stage
    // before it handled the frame, whichever records the logger missed.
    d.dropped = (f.has_surface && f.s_status == surface_t::STATUS_FRAME_DROPPED) ||
                (f.has_fiducial && f.fi_status == fiducial_t::STATUS_FRAME_DROPPED) || (!f.has_fiducial && !f.has_cmd);
    d.lost = (f.has_fiducial &&
              (f.fi_state == fiducial_t::TRACKING_LOST || f.fi_status == fiducial_t::STATUS_FAILED)) ||
             (f.has_surface && (f.s_status == surface_t::STATUS_FAILED || f.s_status == surface_t::STATUS_LOST));
    d.bad = (f.has_truth && f.t_alignment > opt_.gap_threshold_px) || !f.cmd_track;
    d.tracked = fi_ok && f.fi_state != fiducial_t::TRACKING_LOST;
    // What was shown at this exposure is the command truth_t names; its own
    // record says whether it was TRACK content. A command missing from the
    // log counts as TRACK: the figure may be too high, never too low. Off
    // means off at the exposure instant or over the command's display
    // (alignment_shown, measured only for TRACK content).
    const double shown = shownPx(f);
    if (f.has_truth && f.t_cmd_seq >= 0 &&
        (f.t_alignment > opt_.gap_threshold_px || (std::isfinite(shown) && shown > opt_.gap_threshold_px))) {
      const auto it = frames_.find(f.t_cmd_seq);
      d.misaligned_shown = it == frames_.end() || !it->second.has_cmd || it->second.cmd_track;
    }
  }
  return d;
}

std::vector<std::pair<int64_t, LoopAnalysis::Derived>> LoopAnalysis::deriveAll() const {
  const std::vector<int64_t> seqs = universe();
  const auto first = firstTrackingSeq(seqs);
  int64_t first_exposure = std::numeric_limits<int64_t>::max();
  for (int64_t s : seqs) {
    const Frame& f = frames_.at(s);
    first_exposure = std::min(first_exposure, f.has_truth ? f.t_exposure : f.f_exposure);
  }
  std::vector<std::pair<int64_t, Derived>> out;
  out.reserve(seqs.size());
  for (int64_t s : seqs) out.emplace_back(s, derive(s, frames_.at(s), first, first_exposure));
  return out;
}

json LoopAnalysis::report() const {
  const auto all = deriveAll();
  const std::vector<int64_t> seqs = universe();
  const auto first = firstTrackingSeq(seqs);
  bool any_truth = false;
  for (const auto& [seq, f] : frames_) any_truth |= f.has_truth;

  int64_t phase = 0, tracked = 0, dropped = 0, lost = 0, reinit = 0, misaligned_shown = 0, hidden = 0;
  std::vector<double> align, visual, surf_err, fid_err, c2c, capture, surface, fiducial, controller, projector,
      surface_in, fiducial_in, controller_in;
  json gaps = json::array();
  struct Run {
    int64_t start_seq = 0, end_seq = 0, frames = 0;
    double start_s = 0, end_s = 0;
  };
  std::optional<Run> cur;
  auto closeGap = [&] {
    if (!cur) return;
    gaps.push_back({{"start_s", cur->start_s},
                    {"end_s", cur->end_s},
                    {"frames", cur->frames},
                    {"start_seq", cur->start_seq},
                    {"end_seq", cur->end_seq}});
    cur.reset();
  };
  for (const auto& [seq, d] : all) {
    if (!d.tracking) continue;
    const Frame& f = frames_.at(seq);
    ++phase;
    tracked += d.tracked;
    misaligned_shown += d.misaligned_shown;
    hidden += f.cmd_hidden;
    if (!isFiducialPattern(f.pattern())) ++reinit;
    dropped += d.dropped;
    lost += d.lost;
    if (f.has_truth && f.t_alignment >= 0) align.push_back(f.t_alignment);
    visual.push_back(d.visual_rms);
    surf_err.push_back(d.surface_err);
    fid_err.push_back(d.fiducial_err);
    c2c.push_back(d.capture_to_command);
    capture.push_back(d.capture);
    surface.push_back(d.surface);
    fiducial.push_back(d.fiducial);
    controller.push_back(d.controller);
    projector.push_back(d.projector);
    surface_in.push_back(d.surface_in);
    fiducial_in.push_back(d.fiducial_in);
    controller_in.push_back(d.controller_in);
    if (d.bad) {
      if (!cur) cur = Run{seq, seq, 0, d.t_s, d.t_s};
      cur->end_seq = seq;
      cur->end_s = d.t_s;
      ++cur->frames;
    } else {
      closeGap();
    }
  }
  closeGap();

  json r;
  r["frames"] = static_cast<int64_t>(seqs.size());
  // Seqs absent between the first and last frame: messages lost on the way
  // (a live subscriber or logger that could not keep up).
  r["missing_seqs"] = seqs.empty() ? 0 : (seqs.back() - seqs.front() + 1) - static_cast<int64_t>(seqs.size());
  r["has_truth"] = any_truth;
  r["tracking_phase_frames"] = phase;
  r["tracked_frames"] = tracked;
  r["misaligned_shown_frames"] = misaligned_shown;
  r["content_hidden_frames"] = hidden;  // answered by a TRACK with its content hidden (not trusted)
  r["dropped_frames"] = dropped;
  r["lost_frames"] = lost;
  r["reinit_frames"] = reinit;
  const Stats align_s = computeStats(align);
  r["alignment_rms_px"] = rmsJson(align_s);
  std::vector<double> shown;  // as a person sees it: over the display interval of each tracking frame's command
  for (const auto& [seq, d] : all)
    if (d.tracking) shown.push_back(shownPx(frames_.at(seq)));
  r["alignment_shown_px"] = rmsJson(computeStats(shown));
  r["visual_rms_px"] = rmsJson(computeStats(visual));
  r["tracking_rms_px"] = {{"surface", rmsJson(computeStats(surf_err))}, {"fiducial", rmsJson(computeStats(fid_err))}};
  r["latency_ms"] = {
      {"capture_to_command", latJson(computeStats(c2c))},
      {"capture", latJson(computeStats(capture))},
      {"surface", latJson(computeStats(surface))},
      {"fiducial", latJson(computeStats(fiducial))},
      {"controller", latJson(computeStats(controller))},
      {"projector", latJson(computeStats(projector))},
      {"surface_in", latJson(computeStats(surface_in))},
      {"fiducial_in", latJson(computeStats(fiducial_in))},
      {"controller_in", latJson(computeStats(controller_in))},
  };
  r["gap_threshold_px"] = opt_.gap_threshold_px;
  r["gaps"] = gaps;

  int64_t init_frames = 0;
  for (int64_t s : seqs)
    if (!first || s < *first) ++init_frames;
  int64_t first_templates_seq = -1, best_id = std::numeric_limits<int64_t>::max();
  for (const auto& [id, seq] : templates_)
    if (id < best_id) best_id = id, first_templates_seq = seq;
  r["init"] = {{"frames", init_frames},
               {"attempts", static_cast<int64_t>(templates_.size())},
               {"first_templates_seq", first_templates_seq},
               {"resumes", resumes_},
               {"reacquisitions", reacquired_},  // of the attempts: the last surface found again
               {"first_tracking_seq", first ? json(*first) : json(nullptr)}};

  r["services"] = servicesJson(first);

  json msgs = json::object();
  int64_t malformed = 0;
  for (const auto& [key, member] : Channels::table()) msgs[opt_.channels.*member] = {{"count", 0}, {"malformed", 0}};
  for (const auto& [name, c] : counts_) {
    msgs[name] = {{"count", c.count}, {"malformed", c.malformed}};
    malformed += c.malformed;
  }
  r["messages"] = msgs;
  r["log"] = logJson();

  json run = {{"clock", nullptr}, {"camera_fps", nullptr}, {"latency_frames", nullptr}, {"seed", nullptr}};
  for (const auto& [k, v] : run_.items()) run[k] = v;
  run["ended"] = ended_;
  r["run"] = run;

  json reasons = json::array();
  if (phase == 0) reasons.push_back("no tracking-phase frames");
  if (r["missing_seqs"].get<int64_t>() > 0)
    reasons.push_back(std::to_string(r["missing_seqs"].get<int64_t>()) + " frames missing from the log (lost messages)");
  if (malformed > 0) reasons.push_back(std::to_string(malformed) + " malformed messages");
  const double bad_frac = phase > 0 ? static_cast<double>(dropped + lost) / static_cast<double>(phase) : 0.0;
  if (bad_frac > opt_.ok_max_bad_fraction)
    reasons.push_back("dropped + lost frames are " + std::to_string(dropped + lost) + " of " +
                      std::to_string(phase));
  const int64_t log_missing = r["log"]["records_missing_total"].is_number() ? r["log"]["records_missing_total"].get<int64_t>() : 0;
  if (log_missing > 0) reasons.push_back(std::to_string(log_missing) + " records published but not in the log");
  if (align_s.n > 0 && align_s.p95 > opt_.gap_threshold_px)
    reasons.push_back("alignment RMS p95 above " + formatNumber(opt_.gap_threshold_px) + " px");
  if (any_truth && phase > 0 && align_s.n == 0) reasons.push_back("no valid alignment measurement");
  r["ok"] = reasons.empty();
  r["ok_reasons"] = reasons;
  return r;
}

void LoopAnalysis::writeCsv(const std::filesystem::path& file) const {
  std::ofstream out(file);
  out << "seq,t_s,pattern,tracking,truth_surface_tl_x,truth_surface_tl_y,truth_fiducial_tl_x,truth_fiducial_tl_y,"
         "surface_tl_x,surface_tl_y,fiducial_tl_x,fiducial_tl_y,alignment_rms,visual_rms,surface_err,fiducial_err,"
         "capture_ms,surface_in_ms,surface_ms,fiducial_in_ms,fiducial_ms,controller_in_ms,controller_ms,projector_ms,"
         "capture_to_command_ms,track_cmd,dropped,lost,gap,exposure_utime"
         ",alignment_shown,alignment_shown_max,tracked,misaligned_shown\n";
  auto v = [&](double x) {
    if (std::isfinite(x)) {
      char b[32];
      std::snprintf(b, sizeof b, "%.6g", x);
      out << b;
    } else {
      out << "nan";
    }
  };
  for (const auto& [seq, d] : deriveAll()) {
    const Frame& f = frames_.at(seq);
    const bool ts = f.has_truth && f.t_surface_valid, tf = f.has_truth && f.t_fiducial_valid;
    const bool s = f.has_surface && (f.s_status == surface_t::STATUS_TRACKED || f.s_status == surface_t::STATUS_INIT_OK);
    const bool fi = f.has_fiducial && f.fi_status == fiducial_t::STATUS_TRACKED;
    out << seq << ',';
    v(d.t_s);
    out << ',' << int(f.pattern()) << ',' << int(d.tracking);
    const double vals[] = {ts ? f.t_surface[0][0] : NAN,
                           ts ? f.t_surface[0][1] : NAN,
                           tf ? f.t_fiducial[0][0] : NAN,
                           tf ? f.t_fiducial[0][1] : NAN,
                           s ? f.s_corners[0][0] : NAN,
                           s ? f.s_corners[0][1] : NAN,
                           fi ? f.fi_corners[0][0] : NAN,
                           fi ? f.fi_corners[0][1] : NAN,
                           (f.has_truth && f.t_alignment >= 0) ? f.t_alignment : NAN,
                           d.visual_rms,
                           d.surface_err,
                           d.fiducial_err,
                           d.capture,
                           d.surface_in,
                           d.surface,
                           d.fiducial_in,
                           d.fiducial,
                           d.controller_in,
                           d.controller,
                           d.projector,
                           d.capture_to_command};
    for (double x : vals) {
      out << ',';
      v(x);
    }
    out << ',' << int(f.cmd_track) << ',' << int(d.dropped) << ',' << int(d.lost) << ',' << int(d.bad) << ','
        << (f.has_truth ? f.t_exposure : f.has_frame ? f.f_exposure : 0);
    out << ',';
    v(shownPx(f));
    out << ',';
    v(shownMaxPx(f));
    out << ',' << int(d.tracked) << ',' << int(d.misaligned_shown) << '\n';
  }
}

void LoopAnalysis::writeOutputs(const std::filesystem::path& dir) const {
  std::filesystem::create_directories(dir);
  const json r = report();
  {
    std::ofstream out(dir / "report.json");
    out << r.dump(2) << '\n';
  }
  writeCsv(dir / "frames.csv");
  std::map<int64_t, bool> tracking;
  for (const auto& [seq, d] : deriveAll()) tracking[seq] = d.tracking;
  const auto prefer = [&](int64_t s) {
    const auto it = tracking.find(s);
    return it != tracking.end() && it->second;
  };
  const auto quads = [&](int64_t s) {
    FrameImages::Quads q;
    const auto it = frames_.find(s);
    if (it == frames_.end()) return q;
    const Frame& f = it->second;
    q.surface = f.has_surface && (f.s_status == surface_t::STATUS_TRACKED || f.s_status == surface_t::STATUS_INIT_OK);
    q.fiducial = f.has_fiducial && f.fi_status == fiducial_t::STATUS_TRACKED;
    q.truth = f.has_truth && f.t_surface_valid;
    copy4x2(q.surface_px, f.s_corners);
    copy4x2(q.fiducial_px, f.fi_corners);
    copy4x2(q.truth_px, f.t_surface);
    return q;
  };
  const auto files = images_->write(dir, opt_.snapshots, prefer, quads);
  spdlog::info("wrote report.json, frames.csv and {} images/videos to {} ({} observer, {} camera frames received)",
               files.size(), dir.string(), images_->observerFrames(), images_->cameraFrames());
}

}  // namespace stickies::analyze
