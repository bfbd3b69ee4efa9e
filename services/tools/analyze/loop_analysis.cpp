#include "loop_analysis.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>

#include <spdlog/spdlog.h>

#include "decoders.h"
#include "frame_class.h"
#include "frame_images.h"
#include "frames_csv.h"
#include "stickies/run_t.hpp"
#include "support/lcm_decode.h"
#include "util/config.h"

namespace stickies::analyze {

using nlohmann::json;

LoopAnalysis::LoopAnalysis(Options opt)
    : opt_(std::move(opt)), images_(std::make_unique<FrameImages>(opt_.max_video_frames, opt_.snapshot_pool)) {
  records_.images = images_.get();
}

LoopAnalysis::~LoopAnalysis() = default;

void LoopAnalysis::addEvent(const std::string& channel, int64_t /*recv_utime*/, const void* data, size_t size) {
  // LCM's own start-up probe: not the loop's, and whether a live subscriber
  // sees another process's probe depends on timing.
  if (channel == "LCM_SELF_TEST") return;
  ChannelCount& c = records_.received[channel];
  ++c.count;
  if (size > static_cast<size_t>(std::numeric_limits<int>::max())) {
    ++c.malformed;
    return;
  }
  const auto* d = static_cast<const uint8_t*>(data);
  const int n = static_cast<int>(size);
  try {
    // run_t is recognised by its fingerprint on any channel: it says what
    // the other channels are called.
    if (fingerprint(d, n) == run_t::getHash()) {
      onRun(channel, d, n);
      return;
    }
    const Decoder decode = decoderFor(opt_.channels, channel);
    if (decode && !decode(d, n, DecodeContext{channel, c.malformed}, records_)) ++c.malformed;
    // Any other channel: counted only.
  } catch (const std::exception& e) {  // e.g. bad_alloc for an absurd array size
    ++c.malformed;
    spdlog::warn("{}: message dropped: {}", channel, e.what());
  }
}

void LoopAnalysis::onRun(const std::string& channel, const uint8_t* d, int n) {
  run_t m{};
  if (!(n >= 0 && support::decodeMessage(m, d, static_cast<size_t>(n)) == n) || !std::isfinite(m.camera_fps) ||
      !std::isfinite(m.binary_fps) || !std::isfinite(m.latency_frames)) {
    ++records_.received[channel].malformed;
    return;
  }
  json& f = run_.fields;
  if (!has_run_ || m.state == run_t::STATE_START) {
    f["clock"] = m.clock;
    f["camera_fps"] = m.camera_fps;
    f["binary_fps"] = m.binary_fps;
    f["latency_frames"] = m.latency_frames;
    f["seed"] = m.seed;
    f["content_width"] = m.content_width;
    f["content_height"] = m.content_height;
  }
  if (m.state == run_t::STATE_END) {
    run_.ended = true;
    f["frames_at_end"] = m.frames;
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

RunRecords LoopAnalysis::aligned(ClockAlignment* how) const {
  RunRecords r = records_;
  const ClockAlignment a = alignClocks(r);
  if (how) *how = a;
  return r;
}

json LoopAnalysis::report() const {
  ClockAlignment a;
  const RunRecords r = aligned(&a);
  json rep = buildReport(r, run_, opt_);
  json clocks = {{"reference_host", a.reference_host}, {"shift_ms", json::object()}, {"error_bound_ms", json::object()},
                 {"hosts_without_offset", a.unknown_hosts}};
  for (const auto& [host, us] : a.shift_us) clocks["shift_ms"][host] = static_cast<double>(us) / 1e3;
  for (const auto& [host, us] : a.error_bound_us) clocks["error_bound_ms"][host] = static_cast<double>(us) / 1e3;
  rep["clocks"] = clocks;
  return rep;
}

void LoopAnalysis::writeCsv(const std::filesystem::path& file) const {
  const RunRecords r = aligned();
  writeFramesCsv(file, r, classifyRun(r, opt_.gap_threshold_px));
}

void LoopAnalysis::writeOutputs(const std::filesystem::path& dir) const {
  std::filesystem::create_directories(dir);
  const json r = report();
  {
    std::ofstream out(dir / "report.json");
    out << r.dump(2) << '\n';
  }
  const RunRecords records = aligned();
  const auto frames = classifyRun(records, opt_.gap_threshold_px);
  writeFramesCsv(dir / "frames.csv", records, frames);
  std::map<int64_t, bool> tracking;
  for (const auto& [seq, c] : frames) tracking[seq] = c.tracking;
  const auto prefer = [&](int64_t s) {
    const auto it = tracking.find(s);
    return it != tracking.end() && it->second;
  };
  const auto quads = [&](int64_t s) {
    FrameImages::Quads q;
    const auto it = records_.frames.find(s);
    if (it == records_.frames.end()) return q;
    const FrameRecord& f = it->second;
    auto copy = [](double dst[4][2], const double src[4][2]) {
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 2; ++j) dst[i][j] = src[i][j];
    };
    q.surface = f.surface && f.surface->hasCorners();
    q.fiducial = f.fiducial && f.fiducial->tracked();
    q.truth = f.truth && f.truth->surface_valid;
    if (f.surface) copy(q.surface_px, f.surface->corners);
    if (f.fiducial) copy(q.fiducial_px, f.fiducial->corners);
    if (f.truth) copy(q.truth_px, f.truth->surface);
    return q;
  };
  const auto files = images_->write(dir, opt_.snapshots, prefer, quads);
  spdlog::info("wrote report.json, frames.csv and {} images/videos to {} ({} observer, {} camera frames received)",
               files.size(), dir.string(), images_->observerFrames(), images_->cameraFrames());
}

}  // namespace stickies::analyze
