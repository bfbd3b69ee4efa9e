#include "decoders.h"

#include <cmath>

#include <spdlog/spdlog.h>

#include "frame_images.h"
#include "stickies/clock_offset_t.hpp"
#include "stickies/clock_sync_t.hpp"
#include "stickies/fiducial_t.hpp"
#include "stickies/frame_t.hpp"
#include "stickies/heartbeat_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/projector_cmd_t.hpp"
#include "stickies/projector_device_status_t.hpp"
#include "stickies/projector_state_t.hpp"
#include "stickies/supervisor_request_t.hpp"
#include "stickies/supervisor_t.hpp"
#include "stickies/surface_t.hpp"
#include "stickies/templates_t.hpp"
#include "stickies/tracking_status_t.hpp"
#include "stickies/truth_t.hpp"
#include "support/lcm_decode.h"

namespace stickies::analyze {

namespace {

template <typename M>
bool decodeExact(M& m, const uint8_t* data, int size) {
  return size >= 0 && support::decodeMessage(m, data, static_cast<size_t>(size)) == size;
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

/// Decodes an M and checks it: the messages that are only counted.
template <typename M>
bool decodeOnly(const uint8_t* d, int n, const DecodeContext&, RunRecords&) {
  M m{};
  return decodeExact(m, d, n);
}

bool rejectOnRunChannel(const uint8_t*, int, const DecodeContext&, RunRecords&) { return false; }

bool decodeTruth(const uint8_t* d, int n, const DecodeContext&, RunRecords& out) {
  truth_t m{};
  if (!decodeExact(m, d, n) || !std::isfinite(m.alignment_rms_px) ||
      (m.surface_valid && !finite4x2(m.surface_corners)) || (m.fiducial_valid && !finite4x2(m.fiducial_corners)))
    return false;
  FrameRecord& f = out.frames[m.seq];
  if (f.truth) return true;
  TruthRecord& t = f.truth.emplace();
  t.sim_time_us = m.sim_time_us;
  t.exposure_utime = m.exposure_utime;
  t.pattern = m.pattern;
  t.cmd_seq = m.projector_cmd_seq;
  t.surface_valid = m.surface_valid;
  t.fiducial_valid = m.fiducial_valid;
  copy4x2(t.surface, m.surface_corners);
  copy4x2(t.fiducial, m.fiducial_corners);
  t.alignment_rms_px = m.alignment_rms_px;
  // Display intervals by command seq; the projector's own commands (seq < 0)
  // can repeat a seq, so they cannot be told apart and are left out.
  for (int i = 0; i < m.shown_n; ++i) {
    const size_t k = static_cast<size_t>(i);
    if (m.shown_cmd_seq[k] < 0 || !std::isfinite(m.shown_alignment_rms_px[k]) ||
        !std::isfinite(m.shown_alignment_max_px[k]))
      continue;
    out.shown.try_emplace(m.shown_cmd_seq[k], ShownRecord{m.shown_binary_frames[k], m.shown_alignment_rms_px[k],
                                                          m.shown_alignment_max_px[k]});
  }
  return true;
}

bool decodeCapture(const uint8_t* d, int n, const DecodeContext&, RunRecords& out) {
  frame_t m{};
  if (!decodeExact(m, d, n) || !finite4x2(m.projector_corners) || !std::isfinite(m.exposure_us) ||
      !std::isfinite(m.gain))
    return false;
  FrameRecord& f = out.frames[m.seq];
  if (f.capture) return true;
  f.capture = CaptureRecord{m.exposure_utime, m.publish_utime, m.sim_time_us, m.pattern};
  return true;
}

/// A frame_t with inline pixels on a bulk channel; false (malformed) without usable pixels.
bool decodePixels(const uint8_t* d, int n, const DecodeContext& ctx, frame_t& m, cv::Mat& img) {
  if (!decodeExact(m, d, n)) return false;
  std::string why;
  img = inlineImage(m, &why);
  if (img.empty()) {
    if (ctx.malformed_so_far < 5) spdlog::warn("{}: frame {} without usable pixels: {}", ctx.channel, m.seq, why);
    return false;
  }
  return true;
}

bool decodeObserver(const uint8_t* d, int n, const DecodeContext& ctx, RunRecords& out) {
  frame_t m{};
  cv::Mat img;
  if (!decodePixels(d, n, ctx, m, img)) return false;
  if (out.images) out.images->addObserver(m.seq, m.sim_time_us, img);
  return true;
}

bool decodeFrameRecord(const uint8_t* d, int n, const DecodeContext& ctx, RunRecords& out) {
  frame_t m{};
  cv::Mat img;
  if (!decodePixels(d, n, ctx, m, img)) return false;
  if (out.images) out.images->addCamera(m.seq, img);
  return true;
}

bool decodeSurface(const uint8_t* d, int n, const DecodeContext&, RunRecords& out) {
  surface_t m{};
  if (!decodeExact(m, d, n)) return false;
  const bool valid = m.status == surface_t::STATUS_TRACKED || m.status == surface_t::STATUS_INIT_OK;
  if (valid && !finite4x2(m.corners)) return false;
  FrameRecord& f = out.frames[m.seq];
  if (f.surface) return true;
  SurfaceRecord& s = f.surface.emplace();
  s.status = m.status;
  s.input_utime = m.input_utime;
  s.publish_utime = m.publish_utime;
  copy4x2(s.corners, m.corners);
  return true;
}

bool decodeFiducial(const uint8_t* d, int n, const DecodeContext&, RunRecords& out) {
  fiducial_t m{};
  if (!decodeExact(m, d, n)) return false;
  if (m.status == fiducial_t::STATUS_TRACKED && (!finite4x2(m.corners) || !finite4x2(m.surface_corners)))
    return false;
  FrameRecord& f = out.frames[m.seq];
  if (f.fiducial) return true;
  FiducialRecord& r = f.fiducial.emplace();
  r.status = m.status;
  r.tracking_state = m.tracking_state;
  r.converged = m.converged;
  r.input_utime = m.input_utime;
  r.publish_utime = m.publish_utime;
  copy4x2(r.corners, m.corners);
  copy4x2(r.surface_corners, m.surface_corners);
  return true;
}

bool decodeCommandMessage(const uint8_t* d, int n, projector_cmd_t& m) {
  if (!decodeExact(m, d, n)) return false;
  return m.mode != projector_cmd_t::MODE_TRACK || finite4x2(m.fiducial_corners);
}

bool decodeCommand(const uint8_t* d, int n, const DecodeContext&, RunRecords& out) {
  projector_cmd_t m{};
  if (!decodeCommandMessage(d, n, m)) return false;
  FrameRecord& f = out.frames[m.seq];
  if (m.mode == projector_cmd_t::MODE_TRACK) (m.content_hidden ? f.track_hidden : f.track_shown) = true;
  if (!f.command) f.command = CommandRecord{m.exposure_utime, m.input_utime, m.publish_utime, m.forward_utime};
  return true;
}

bool decodeSimForward(const uint8_t* d, int n, const DecodeContext&, RunRecords& out) {
  projector_cmd_t m{};
  if (!decodeCommandMessage(d, n, m)) return false;
  FrameRecord& f = out.frames[m.seq];
  if (!f.sim_forward) f.sim_forward = ForwardRecord{m.exposure_utime, m.forward_utime};
  return true;
}

bool decodeProjectorState(const uint8_t* d, int n, const DecodeContext&, RunRecords& out) {
  projector_state_t m{};
  if (!decodeExact(m, d, n)) return false;
  if (m.cmd_seq < 0) return true;
  FrameRecord& f = out.frames[m.cmd_seq];
  // The first state naming a command: later ones are idle repeats.
  if (!f.state_forward) f.state_forward = ForwardRecord{m.cmd_exposure_utime, m.cmd_forward_utime};
  return true;
}

bool decodeTemplates(const uint8_t* d, int n, const DecodeContext&, RunRecords& out) {
  templates_t m{};
  if (!decodeExact(m, d, n)) return false;
  if (m.resume) {
    ++out.resumes;  // a supervisor's republication after a restart, not an initialisation
  } else {
    out.templates.push_back(TemplatesRecord{m.id, m.seq});
    out.reacquired += m.reacquired;
  }
  return true;
}

bool decodeHeartbeat(const uint8_t* d, int n, const DecodeContext&, RunRecords& out) {
  heartbeat_t m{};
  if (!decodeExact(m, d, n)) return false;
  out.beats[m.service].push_back(
      BeatRecord{m.utime, m.progress, m.last_seq, m.heap_allocs, m.cpu_us, m.pid, m.rss_kb, m.state});
  return true;
}

bool decodeMode(const uint8_t* d, int n, const DecodeContext&, RunRecords&) {
  mode_t m{};
  return decodeExact(m, d, n) && finite4x2(m.rect);
}

bool decodeSupervisor(const uint8_t* d, int n, const DecodeContext&, RunRecords& out) {
  supervisor_t m{};
  if (!decodeExact(m, d, n)) return false;
  for (const child_status_t& c : m.children) out.service_hosts[c.name] = m.host;
  return true;
}

bool decodeClockOffset(const uint8_t* d, int n, const DecodeContext&, RunRecords& out) {
  clock_offset_t m{};
  if (!decodeExact(m, d, n) || m.error_bound_us < 0) return false;
  out.clock_offsets[{m.host, m.peer}] = ClockOffsetRecord{m.offset_us, m.error_bound_us, m.samples};
  return true;
}

struct Route {
  std::string Channels::*channel;
  Decoder decode;
};

// First match wins; the names are distinct (parseChannels checks), so the
// order only mirrors Channels.
const Route kRoutes[] = {
    {&Channels::run, rejectOnRunChannel},
    {&Channels::truth, decodeTruth},
    {&Channels::frame, decodeCapture},
    {&Channels::observer, decodeObserver},
    {&Channels::frame_record, decodeFrameRecord},
    {&Channels::sim_camera, decodeOnly<frame_t>},
    {&Channels::surface, decodeSurface},
    {&Channels::fiducial, decodeFiducial},
    {&Channels::projector_cmd, decodeCommand},
    {&Channels::sim_projector, decodeSimForward},
    {&Channels::sim_projector_status, decodeOnly<projector_device_status_t>},
    {&Channels::projector_state, decodeProjectorState},
    {&Channels::templates, decodeTemplates},
    {&Channels::heartbeat, decodeHeartbeat},
    {&Channels::tracking_status, decodeOnly<tracking_status_t>},
    {&Channels::mode, decodeMode},
    {&Channels::mode_request, decodeMode},
    {&Channels::supervisor, decodeSupervisor},
    {&Channels::supervisor_request, decodeOnly<supervisor_request_t>},
    {&Channels::clock_sync, decodeOnly<clock_sync_t>},
    {&Channels::clock_offset, decodeClockOffset},
};

}  // namespace

Decoder decoderFor(const Channels& ch, const std::string& channel) {
  for (const Route& r : kRoutes)
    if (ch.*r.channel == channel) return r.decode;
  return nullptr;
}

int64_t fingerprint(const uint8_t* d, int size) {
  if (size < 8) return 0;
  uint64_t h = 0;
  for (int i = 0; i < 8; ++i) h = (h << 8) | d[i];
  return static_cast<int64_t>(h);
}

}  // namespace stickies::analyze
