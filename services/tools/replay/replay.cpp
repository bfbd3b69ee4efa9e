#include <optional>
#include "replay.h"

#include "support/tracker_config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <lcm/lcm-cpp.hpp>
#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "stickies/run_t.hpp"
#include "support/convert.h"
#include "support/lcm_decode.h"
#include "support/templates_msg.h"
#include "util/stats.h"

namespace stickies::replay {
namespace {

// The services' inbox and ROI limits (surface_tracker, fiducial_tracker).
constexpr int kMaxW = 1280, kMaxH = 1024;

template <typename Msg>
bool decodeEvent(const lcm::LogEvent& e, Msg& m) {
  return e.datalen >= 0 && support::decodeMessage(m, e.data, static_cast<size_t>(e.datalen)) >= 0;
}

void noTemplates(TrackRow& row, TrackerStats& st) {
  row.replayed = "no_templates";
  ++st.no_templates;
}

bool attempted(int8_t surface_status) {
  return surface_status == surface_t::STATUS_TRACKED || surface_status == surface_t::STATUS_FAILED;
}
bool fiducialAttempted(int8_t status) {
  return status == fiducial_t::STATUS_TRACKED || status == fiducial_t::STATUS_FAILED;
}

}  // namespace

const char* toString(Inputs i) { return i == Inputs::kLogged ? "logged" : "replayed"; }

Settings parseSettings(const Config& root) {
  Settings s;
  s.tracking = parseTrackingConfig(root.sectionOr("tracking"));
  s.channels = parseChannels(root);
  s.surface_margin_px = support::parseRoiMargin(root, "surface_tracker");
  s.fiducial_margin_px = support::parseRoiMargin(root, "fiducial_tracker");
  return s;
}

std::optional<std::string> findRunConfig(const std::string& path, const std::string& run_channel) {
  lcm::LogFile f(path, "r");
  if (!f.good()) throw std::runtime_error(path + ": cannot open the log");
  std::optional<std::string> other;
  run_t m;
  while (const lcm::LogEvent* e = f.readNextEvent()) {
    // Decoding checks the fingerprint first: a message of another type fails at once.
    if (!decodeEvent(*e, m) || m.config_yaml.empty()) continue;
    if (e->channel == run_channel) return m.config_yaml;
    if (!other) other = m.config_yaml;
  }
  return other;
}

ControlLog readControlLog(const std::string& path, const Channels& ch) {
  lcm::LogFile f(path, "r");
  if (!f.good()) throw std::runtime_error(path + ": cannot open the log");
  ControlLog out;
  surface_t s;
  fiducial_t fd;
  templates_t t{};
  frame_t fr;
  auto bad = [&](const lcm::LogEvent& e) {
    ++out.malformed;
    if (out.malformed < 10) spdlog::warn("{}: malformed {} message ({} bytes) skipped", path, e.channel, e.datalen);
  };
  while (const lcm::LogEvent* e = f.readNextEvent()) {
    ++out.events;
    if (e->channel == ch.surface) {
      if (decodeEvent(*e, s)) out.surface[s.seq] = s;
      else bad(*e);
    } else if (e->channel == ch.fiducial) {
      if (decodeEvent(*e, fd)) out.fiducial[fd.seq] = fd;
      else bad(*e);
    } else if (e->channel == ch.templates) {
      if (decodeEvent(*e, t)) out.templates[t.id] = t;
      else bad(*e);
    } else if (e->channel == ch.frame) {
      if (decodeEvent(*e, fr)) out.frame_pattern[fr.seq] = fr.pattern;
      else bad(*e);
    }
  }
  return out;
}

// ---- Replayer -----------------------------------------------------------

Replayer::Replayer(const ControlLog& log, const Settings& settings, Inputs inputs)
    : log_(log),
      settings_(settings),
      inputs_(inputs),
      inbox_(kMaxW, kMaxH),
      roi_(kMaxW, kMaxH),
      surface_tracker_(settings.tracking.surface),
      fiducial_tracker_(settings.tracking.fiducial),
      next_logged_(log.surface.begin()) {}

bool Replayer::onFrame(const frame_t& rec) {
  if (rec.seq <= last_seq_) {
    ++out_of_order_;
    return false;
  }
  // Only inline pixels are self-contained; FrameInbox::add would look for a ring.
  if (rec.transport != frame_t::TRANSPORT_INLINE || !inbox_.add(rec, 0)) {
    ++malformed_frames_;
    if (malformed_frames_ < 10) spdlog::warn("recorded frame {}: malformed, skipped", rec.seq);
    return false;
  }
  cv::Mat px = inbox_.acquire(rec.seq);
  if (px.empty()) {
    ++malformed_frames_;
    return false;
  }
  advanceTo(rec.seq);
  ++recorded_;
  process(rec.seq, &px, rec.pattern);
  inbox_.release(rec.seq);
  last_seq_ = rec.seq;
  return true;
}

void Replayer::finish() { advanceTo(std::numeric_limits<int64_t>::max()); }

void Replayer::advanceTo(int64_t seq_exclusive) {
  for (; next_logged_ != log_.surface.end() && next_logged_->first < seq_exclusive; ++next_logged_) {
    if (next_logged_->first <= last_seq_) continue;
    process(next_logged_->first, nullptr, -1);
    last_seq_ = next_logged_->first;
  }
}

bool Replayer::ensureTemplates(int64_t id) {
  if (id == loaded_templates_) return true;
  if (auto known = templates_ok_.find(id); known != templates_ok_.end() && !known->second) return false;
  auto it = log_.templates.find(id);
  if (it == log_.templates.end()) {
    spdlog::warn("templates {} are not in the log: the frames tracked with them are not replayed", id);
    templates_ok_[id] = false;
    return false;
  }
  std::string why;
  const auto t = support::templatesFromMessage(it->second, &why);
  const bool ok = t && surface_tracker_.setTemplates(*t) && fiducial_tracker_.setTemplates(*t);
  templates_ok_[id] = ok;
  loaded_templates_ = ok ? id : -1;
  if (!ok) spdlog::warn("templates {} rejected: {}", id, why.empty() ? "a tracker refused them" : why);
  return ok;
}

// The surface tracker's previous fiducial pose: the newest TRACKED fiducial
// of the current templates since the initialisation that it can have had
// when it took its inputs (published before surface_t.input_utime; in
// lock-step runs it waits for the fiducial of t-1, so that is always the
// newest one), else the init corners.
Quad Replayer::fiducialForSurface(int64_t seq, int64_t input_utime) {
  bool newer_skipped = false;
  for (auto it = log_.fiducial.lower_bound(seq); it != log_.fiducial.begin();) {
    --it;
    if (it->first <= logged_.init_seq) break;
    const fiducial_t& f = it->second;
    if (f.status != fiducial_t::STATUS_TRACKED || f.templates_id != logged_.templates_id) continue;
    const Quad q = support::toQuad(f.corners);
    if (!support::allFinite(q)) continue;
    if (f.publish_utime <= input_utime) {
      if (newer_skipped) ++older_fiducial_;
      return q;
    }
    newer_skipped = true;
  }
  if (newer_skipped) ++older_fiducial_;
  return logged_.init;
}

bool Replayer::runSurface(const cv::Mat& px, int pattern, const Quad& surface_prev, const Quad& fiducial_prev,
                          TrackRow& row, TrackerStats& st) {
  ++st.run;
  std::optional<esm::Result> r;
  if (roi_.build(px, {&surface_prev, &fiducial_prev}, settings_.surface_margin_px))
    r = surface_tracker_.track(roi_, support::polarityOf(static_cast<int8_t>(pattern)), surface_prev, fiducial_prev);
  return compare(r, row, st);
}

bool Replayer::runFiducial(const cv::Mat& px, int pattern, const Quad& surface_now, const Quad& fiducial_prev,
                           TrackRow& row, TrackerStats& st) {
  ++st.run;
  std::optional<esm::Result> r;
  if (roi_.build(px, {&surface_now, &fiducial_prev}, settings_.fiducial_margin_px))
    r = fiducial_tracker_.track(roi_, support::polarityOf(static_cast<int8_t>(pattern)), surface_now, fiducial_prev);
  return compare(r, row, st);
}

bool Replayer::compare(const std::optional<esm::Result>& r, TrackRow& row, TrackerStats& st) {
  const bool ok = r && r->ok() && support::allFinite(r->corners);
  if (r) row.iterations = r->iterations;
  if (ok) row.replayed_corners = r->corners;
  row.replayed = ok ? "tracked" : "failed";
  if (ok) ++st.replayed_tracked;
  if (ok != row.logged_tracked) ++st.status_mismatch;
  if (ok && row.logged_tracked) {
    row.diff_px = maxCornerDistance(row.replayed_corners, row.logged);
    st.diffs.push_back(row.diff_px);
    ++st.compared;
  }
  return ok;
}

void Replayer::process(int64_t seq, const cv::Mat* px, int pattern) {
  FrameRow row;
  row.seq = seq;
  row.recorded = px != nullptr;
  if (pattern < 0)
    if (auto it = log_.frame_pattern.find(seq); it != log_.frame_pattern.end()) pattern = it->second;
  row.pattern = pattern;
  const auto sit = log_.surface.find(seq);
  const auto fit = log_.fiducial.find(seq);
  const surface_t* S = sit != log_.surface.end() ? &sit->second : nullptr;
  const fiducial_t* F = fit != log_.fiducial.end() ? &fit->second : nullptr;
  if (S) {
    row.surface.logged_status = S->status;
    row.surface.logged_tracked = S->status == surface_t::STATUS_TRACKED;
    row.surface.logged = support::toQuad(S->corners);
  }
  if (F) {
    row.fiducial.logged_status = F->status;
    row.fiducial.logged_tracked = F->status == fiducial_t::STATUS_TRACKED;
    row.fiducial.logged = support::toQuad(F->corners);
  }

  // Initialisation: both services start from the detected corners
  // (surface_prev = fiducial_prev = init corners; the fiducial tracker gets
  // the same corners from templates_t and from the INIT_OK surface_t).
  if (S && S->status == surface_t::STATUS_INIT_OK) {
    const Quad q = support::toQuad(S->corners);
    for (Chain* c : {&logged_, &replayed_}) {
      c->initialised = true;
      c->templates_id = S->templates_id;
      c->init_seq = seq;
      c->init = q;
      c->poses.start(seq, q);
    }
    ++inits_;
    rows_.push_back(std::move(row));
    return;
  }
  if (S && (S->status == surface_t::STATUS_INIT_WAITING || S->status == surface_t::STATUS_INIT_FAILED))
    logged_.initialised = replayed_.initialised = false;  // (re-)initialising: nothing is tracked

  // What the services did with this frame (for both modes' counts).
  const bool s_logged = S && attempted(S->status) && logged_.initialised && S->templates_id == logged_.templates_id;
  const bool f_logged = s_logged && F && S->status == surface_t::STATUS_TRACKED && fiducialAttempted(F->status) &&
                        F->templates_id == logged_.templates_id;
  if (s_logged) {
    ++surface_.logged_attempts;
    if (row.surface.logged_tracked) ++surface_.logged_tracked;
    if (!px) ++surface_.missing;
    else if (row.surface.logged_tracked) ++surface_.logged_tracked_present;
  }
  if (f_logged) {
    ++fiducial_.logged_attempts;
    if (row.fiducial.logged_tracked) ++fiducial_.logged_tracked;
    if (!px) ++fiducial_.missing;
    else if (row.fiducial.logged_tracked) ++fiducial_.logged_tracked_present;
  }
  if (s_logged || f_logged) {
    ++attempted_rows_;
    if (!px) ++missing_rows_;
  }

  if (inputs_ == Inputs::kLogged) {
    if (s_logged) {
      if (!px) row.surface.replayed = "missing";
      else if (!ensureTemplates(S->templates_id)) noTemplates(row.surface, surface_);
      else runSurface(*px, pattern, logged_.poses.surface(), fiducialForSurface(seq, S->input_utime), row.surface,
                      surface_);
    }
    if (f_logged) {
      if (!px) row.fiducial.replayed = "missing";
      else if (!ensureTemplates(F->templates_id)) noTemplates(row.fiducial, fiducial_);
      else runFiducial(*px, pattern, row.surface.logged, logged_.poses.fiducialPose(), row.fiducial, fiducial_);
    }
  } else if (replayed_.initialised && support::isFiducialPattern(static_cast<int8_t>(pattern))) {
    // A true re-run: a frame lost from the recording is a dropped frame
    // (the poses are held, as the services hold them).
    bool s_ok = false;
    if (!px) row.surface.replayed = "missing";
    else if (!ensureTemplates(replayed_.templates_id)) noTemplates(row.surface, surface_);
    else
      s_ok = runSurface(*px, pattern, replayed_.poses.surface(), replayed_.poses.fiducialPose(), row.surface, surface_);
    if (s_ok) {
      replayed_.poses.tracked(seq, row.surface.replayed_corners);
      if (runFiducial(*px, pattern, row.surface.replayed_corners, replayed_.poses.fiducialPose(), row.fiducial,
                      fiducial_))
        replayed_.poses.fiducial(seq, row.fiducial.replayed_corners);
    }
  }

  // The logged chain: what the services kept for the next frame.
  if (s_logged && row.surface.logged_tracked && support::allFinite(row.surface.logged))
    logged_.poses.tracked(seq, row.surface.logged);
  if (f_logged && row.fiducial.logged_tracked) logged_.poses.fiducial(seq, row.fiducial.logged);
  rows_.push_back(std::move(row));
}

// ---- reading the frames log ---------------------------------------------

FramesReadStats feedFrames(const std::string& path, const Channels& ch, Replayer& r) {
  lcm::LogFile f(path, "r");
  if (!f.good()) throw std::runtime_error(path + ": cannot open the log");
  FramesReadStats st;
  // The logger writes in arrival order, which is seq order but for the odd
  // swap: a small window puts them back in order.
  constexpr size_t kWindow = 16;
  std::map<int64_t, frame_t> window;
  while (const lcm::LogEvent* e = f.readNextEvent()) {
    ++st.events;
    if (e->channel != ch.frame_record) continue;
    ++st.frames;
    frame_t m;
    if (!decodeEvent(*e, m)) {
      ++st.malformed;
      if (st.malformed < 10) spdlog::warn("{}: malformed {} message ({} bytes) skipped", path, e->channel, e->datalen);
      continue;
    }
    const int64_t seq = m.seq;
    if (window.count(seq) > 0) {
      ++st.duplicates;  // the same frame twice: the first one counts
      continue;
    }
    window.emplace(seq, std::move(m));
    while (window.size() > kWindow) {
      r.onFrame(window.begin()->second);
      window.erase(window.begin());
    }
  }
  if (st.frames == 0)
    throw std::runtime_error(path + ": no " + ch.frame_record +
                             " messages (the recorded frames) in this log. Record a run with stickies-supervisor "
                             "--set run.out=DIR --set capture.record.enabled=true --set capture.record.every=1 and "
                             "replay DIR/loop.lcmlog with --frames DIR/frames.lcmlog");
  for (auto& [seq, m] : window) r.onFrame(m);
  r.finish();
  return st;
}

// ---- outputs --------------------------------------------------------------

namespace {

nlohmann::json trackerJson(const TrackerStats& s) {
  nlohmann::json j;
  j["logged_attempts"] = s.logged_attempts;
  j["logged_tracked"] = s.logged_tracked;
  j["missing_frames"] = s.missing;
  j["no_templates"] = s.no_templates;
  j["replayed_runs"] = s.run;
  j["tracked_logged"] = s.logged_tracked_present;  // logged TRACKED, pixels recorded
  j["tracked_replayed"] = s.replayed_tracked;
  j["compared"] = s.compared;
  j["status_mismatch"] = s.status_mismatch;
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  j["max_diff_px"] = num(s.diffs.empty() ? std::numeric_limits<double>::quiet_NaN()
                                         : *std::max_element(s.diffs.begin(), s.diffs.end()));
  j["p95_diff_px"] = num(stats::percentile(s.diffs, 0.95));
  j["median_diff_px"] = num(stats::median(s.diffs));
  return j;
}

}  // namespace

nlohmann::json summaryJson(const Replayer& r, const FramesReadStats& fs, const ControlLog& log, Inputs inputs) {
  nlohmann::json j;
  j["inputs"] = toString(inputs);
  j["frames"] = r.rows().size();
  j["frames_recorded"] = r.recordedFrames();
  j["frames_attempted"] = r.attemptedFrames();
  j["frames_missing"] = r.missingFrames();
  j["present_fraction"] = r.attemptedFrames() > 0
                              ? static_cast<double>(r.attemptedFrames() - r.missingFrames()) / r.attemptedFrames()
                              : 1.0;
  j["frames_malformed"] = r.malformedFrames() + fs.malformed;
  j["frames_out_of_order"] = r.outOfOrderFrames();
  j["initialisations"] = r.initialisations();
  j["older_fiducial_inputs"] = r.olderFiducialInputs();
  j["control_log"] = {{"events", log.events}, {"malformed", log.malformed}, {"surface", log.surface.size()},
                      {"fiducial", log.fiducial.size()}, {"templates", log.templates.size()}};
  j["frames_log"] = {{"events", fs.events}, {"frames", fs.frames}, {"malformed", fs.malformed},
                     {"duplicates", fs.duplicates}};
  j["tracked"] = {{"surface", r.surfaceStats().replayed_tracked}, {"fiducial", r.fiducialStats().replayed_tracked}};
  j["surface"] = trackerJson(r.surfaceStats());
  j["fiducial"] = trackerJson(r.fiducialStats());
  return j;
}

void writeCsv(const Replayer& r, const std::string& path) {
  std::ofstream o(path);
  if (!o) throw std::runtime_error(path + ": cannot write");
  o << "seq,pattern,recorded";
  for (const char* t : {"surface", "fiducial"}) {
    o << ',' << t << "_logged_status," << t << "_replayed";
    for (const char* k : {"logged", "replayed"})
      for (int i = 0; i < 4; ++i) o << ',' << t << '_' << k << "_x" << i << ',' << t << '_' << k << "_y" << i;
    o << ',' << t << "_diff_px," << t << "_iterations";
  }
  o << '\n';
  const auto num = [&](double v) {
    if (std::isfinite(v)) o << fmt::format("{}", v);  // shortest representation that round-trips
  };
  for (const FrameRow& f : r.rows()) {
    o << f.seq << ',' << f.pattern << ',' << (f.recorded ? 1 : 0);
    for (const TrackRow* t : {&f.surface, &f.fiducial}) {
      o << ',' << static_cast<int>(t->logged_status) << ',' << t->replayed;
      for (int i = 0; i < 4; ++i) {
        o << ',';
        if (t->logged_status >= 0) num(t->logged[i].x());
        o << ',';
        if (t->logged_status >= 0) num(t->logged[i].y());
      }
      const bool rep = t->replayed == "tracked";
      for (int i = 0; i < 4; ++i) {
        o << ',';
        if (rep) num(t->replayed_corners[i].x());
        o << ',';
        if (rep) num(t->replayed_corners[i].y());
      }
      o << ',';
      num(t->diff_px);
      o << ',' << t->iterations;
    }
    o << '\n';
  }
  if (!o) throw std::runtime_error(path + ": write failed");
}

}  // namespace stickies::replay
