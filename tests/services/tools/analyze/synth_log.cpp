#include "synth_log.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgproc.hpp>

#include "stickies/fiducial_t.hpp"
#include "stickies/frame_t.hpp"
#include "stickies/heartbeat_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/projector_cmd_t.hpp"
#include "stickies/projector_state_t.hpp"
#include "stickies/run_t.hpp"
#include "stickies/surface_t.hpp"
#include "stickies/templates_t.hpp"
#include "stickies/tracking_status_t.hpp"
#include "stickies/truth_t.hpp"

namespace stickies::synth {

namespace {

constexpr int64_t kT0 = 1'700'000'000'000'000;  // us since the epoch
constexpr int64_t kPeriod = 2500;               // 400 Hz

template <typename M>
std::vector<uint8_t> enc(const M& m) {
  std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
  if (m.encode(b.data(), 0, static_cast<int>(b.size())) != static_cast<int>(b.size()))
    throw std::runtime_error("encode failed");
  return b;
}

struct Quad {
  double p[4][2];
};

Quad rect(double x, double y, double w, double h) { return {{{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}}; }
Quad shifted(const Quad& q, double dx, double dy) {
  Quad r = q;
  for (auto& c : r.p) c[0] += dx, c[1] += dy;
  return r;
}
void put(double dst[4][2], const Quad& q) {
  for (int i = 0; i < 4; ++i) dst[i][0] = q.p[i][0], dst[i][1] = q.p[i][1];
}

std::vector<cv::Point> pts(const Quad& q) {
  std::vector<cv::Point> v;
  for (const auto& c : q.p) v.emplace_back(static_cast<int>(std::lround(c[0])), static_cast<int>(std::lround(c[1])));
  return v;
}

/// A camera-like image: dim background, lit sheet with some texture, a
/// chessboard fiducial.
cv::Mat cameraImage(int w, int h, const Quad& sheet, const Quad& fid, bool inverse) {
  cv::Mat img(h, w, CV_8UC1, cv::Scalar(40));
  cv::fillConvexPoly(img, pts(sheet), cv::Scalar(150), cv::LINE_AA);
  for (int k = 1; k < 6; ++k) {
    const double t = k / 6.0;
    cv::line(img, cv::Point2d(sheet.p[0][0] + 10, sheet.p[0][1] + t * (sheet.p[3][1] - sheet.p[0][1])),
             cv::Point2d(sheet.p[1][0] - 10, sheet.p[1][1] + t * (sheet.p[2][1] - sheet.p[1][1])), cv::Scalar(90), 1,
             cv::LINE_AA);
  }
  // 4x4 chessboard in the fiducial quad (axis-aligned here)
  const double fx = fid.p[0][0] + 40, fy = fid.p[0][1] + 30, cs = 10;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (((i + j) % 2 == 0) != inverse)
        cv::rectangle(img, cv::Point2d(fx + i * cs, fy + j * cs), cv::Point2d(fx + (i + 1) * cs, fy + (j + 1) * cs),
                      cv::Scalar(230), cv::FILLED);
  return img;
}

frame_t inlineFrame(int64_t seq, int64_t exposure, int64_t sim_us, int8_t pattern, const cv::Mat& img,
                    cv::Rect roi) {
  frame_t f{};
  f.seq = seq;
  f.exposure_utime = exposure;
  f.sim_time_us = sim_us;
  f.publish_utime = exposure + 1000;
  f.pattern = pattern;
  f.projector_cmd_seq = seq - 2;
  f.exposure_us = 400;
  f.gain = 1;
  f.width = static_cast<int16_t>(img.cols);
  f.height = static_cast<int16_t>(img.rows);
  f.transport = frame_t::TRANSPORT_INLINE;
  f.roi_x = static_cast<int16_t>(roi.x);
  f.roi_y = static_cast<int16_t>(roi.y);
  f.roi_width = static_cast<int16_t>(roi.width);
  f.roi_height = static_cast<int16_t>(roi.height);
  cv::Mat r = img(roi).clone();
  f.data.assign(r.data, r.data + r.total());
  f.data_size = static_cast<int32_t>(f.data.size());
  return f;
}

}  // namespace

std::vector<Event> makeEvents(const Spec& spec, Truth* truth) {
  std::vector<Event> ev;
  Truth t;
  auto emit = [&](const std::string& ch, int64_t utime, std::vector<uint8_t> b, bool bulk = false) {
    ++t.count[ch];
    ev.push_back({ch, utime, std::move(b), bulk});
  };
  const int W = spec.image_width, H = spec.image_height;

  run_t run{};
  run.utime = kT0 - 1000;
  run.state = run_t::STATE_START;
  run.frames = 0;
  run.camera_fps = 400;
  run.binary_fps = 2400;
  run.latency_frames = 1.5;
  run.clock = "lockstep";
  run.seed = 42;
  run.content_width = 320;
  run.content_height = 240;
  run.config_yaml = "rig:\n  camera_fps: 400\nlcm:\n  channels:\n    truth: " + spec.truth_channel + "\n";
  emit("STICKIES_RUN", run.utime, enc(run));

  mode_t mode{};
  mode.utime = kT0 - 500;
  mode.request_id = 1;
  mode.source = "supervisor";
  mode.mode = mode_t::MODE_INIT;
  put(mode.rect, rect(300, 200, 400, 300));
  emit("STICKIES_MODE", mode.utime, enc(mode));

  for (int s = 0; s < spec.frames; ++s) {
    const int64_t E = kT0 + s * kPeriod;
    const int64_t sim_us = s * kPeriod;
    const double ts = sim_us * 1e-6;
    const bool tracking = s >= spec.init_frames;
    const int8_t pattern = tracking ? (s % 2 == 0 ? frame_t::PATTERN_F : frame_t::PATTERN_NOT_F)
                                    : static_cast<int8_t>(frame_t::PATTERN_WHITE + s % 4);
    const bool missing = s == 100 || s == 101;
    const bool dropped150 = s == 150;
    const bool lost = s >= 300 && s <= 304;

    // Truth.
    const double ang = 2 * M_PI * 4 * ts;
    const Quad surf = rect(80 + 10 * std::cos(ang), 60 + 10 * std::sin(ang), 160, 120);
    double a;
    if (!tracking)
      a = (s % 2 == 0) ? -1.0 : 10.0;
    else if (s >= 200 && s < 220)
      a = 3.0;
    else
      a = 0.5 + 0.125 * (s % 5);
    const Quad fid = shifted(surf, a > 0 ? a : 0, 0);
    truth_t tr{};
    tr.seq = s;
    tr.sim_time_us = sim_us;
    tr.exposure_utime = E;
    tr.pattern = pattern;
    tr.projector_cmd_seq = s - 2;
    tr.surface_valid = true;
    put(tr.surface_corners, surf);
    tr.fiducial_valid = a >= 0;
    put(tr.fiducial_corners, fid);
    put(tr.projector_corners, rect(400, 300, 200, 150));
    tr.alignment_rms_px = a;
    tr.plane_position_mm[2] = 1000;
    // As in lock-step with latency 1.5: command c is shown from c + 1.5 to
    // c + 2.5, so its display interval is reported by the truth of c + 3;
    // its RMS is the exposure alignment of the frame that saw it (c + 2)
    // plus 0.25 px. Frame 250 reports none, 251 both 247 and 248.
    auto shownOf = [&](int c) {  // -1 for a command seen in an init frame, as the rig has it
      const int f = c + 2;
      if (f < spec.init_frames) return -1.0;
      return (f >= 200 && f < 220 ? 3.0 : 0.5 + 0.125 * (f % 5)) + 0.25;
    };
    for (int c = s - 3 - (s == 251); c <= s - 3 && s != 250; ++c) {
      if (c < 0) continue;
      tr.shown_cmd_seq.push_back(c);
      tr.shown_binary_frames.push_back(6);
      tr.shown_alignment_rms_px.push_back(shownOf(c));
      tr.shown_alignment_max_px.push_back(shownOf(c) < 0 ? -1.0 : shownOf(c) + 0.1);
    }
    tr.shown_n = static_cast<int16_t>(tr.shown_cmd_seq.size());
    if (tracking) t.shown.push_back(s + 1 < spec.frames ? shownOf(s - 2) : NAN);
    if (s == 70) {  // a NaN twin first: malformed, the good one still counts
      truth_t bad = tr;
      bad.alignment_rms_px = NAN;
      emit(spec.truth_channel, E + 5, enc(bad));
      ++t.malformed[spec.truth_channel];
    }
    emit(spec.truth_channel, E + 10, enc(tr));
    if (tracking) t.alignment.push_back(a);

    // Camera frame notification (shm).
    const int64_t f_pub = E + 300 + 7 * (s % 3);
    frame_t fr{};
    fr.seq = s;
    fr.exposure_utime = E;
    fr.sim_time_us = sim_us;
    fr.publish_utime = f_pub;
    fr.pattern = pattern;
    fr.projector_cmd_seq = s - 2;
    put(fr.projector_corners, rect(400, 300, 200, 150));
    fr.exposure_us = 400;
    fr.gain = 1;
    fr.width = static_cast<int16_t>(W);
    fr.height = static_cast<int16_t>(H);
    fr.transport = frame_t::TRANSPORT_SHM;
    fr.ring = "/stickies_frames";
    fr.slot = s % 8;
    fr.generation = 2 * s;
    fr.data_size = 0;
    emit("STICKIES_FRAME", f_pub, enc(fr));
    if (tracking) t.stage_ms["capture"].push_back((f_pub - E) / 1000.0);

    // Bulk: recorded camera frames and the observer view.
    const Quad tracked_surf = shifted(surf, 0.3, 0.4);
    const double dy = 0.1 * (1 + s % 4);
    const Quad tracked_fid = shifted(fid, 0, dy);
    if (s % 10 == 0) {
      const cv::Mat img = cameraImage(W, H, surf, fid, pattern == frame_t::PATTERN_NOT_F);
      const cv::Rect roi = (s == 390) ? cv::Rect(60, 40, 200, 160) : cv::Rect(0, 0, W, H);
      emit("STICKIES_FRAME_RECORD", f_pub + 1, enc(inlineFrame(s, E, sim_us, pattern, img, roi)), true);
    }
    if (s % 4 == 0) {
      cv::Mat obs(H, W, CV_8UC1, cv::Scalar(30));
      cv::fillConvexPoly(obs, pts(surf), cv::Scalar(120), cv::LINE_AA);
      cv::circle(obs, cv::Point2d((surf.p[0][0] + surf.p[2][0]) / 2, (surf.p[0][1] + surf.p[2][1]) / 2), 30,
                 cv::Scalar(250), cv::FILLED, cv::LINE_AA);
      cv::putText(obs, std::to_string(s), cv::Point(10, 20), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255));
      emit("STICKIES_OBSERVER", E + 20, enc(inlineFrame(s, E, sim_us, frame_t::PATTERN_OBSERVER, obs, {0, 0, W, H})),
           true);
    }
    if (missing) continue;

    // Surface.
    const int64_t s_in = f_pub + 40;
    const int64_t s_pub = s_in + 200 + 10 * (s % 10);
    surface_t su{};
    su.seq = s;
    su.exposure_utime = E;
    su.input_utime = s_in;
    su.publish_utime = s_pub;
    su.templates_id = tracking ? 5002 : -1;
    if (!tracking)
      su.status = (s == spec.init_frames - 1) ? surface_t::STATUS_INIT_OK : surface_t::STATUS_INIT_WAITING;
    else
      su.status = dropped150 ? surface_t::STATUS_FRAME_DROPPED : surface_t::STATUS_TRACKED;
    put(su.corners, tracked_surf);
    su.iterations = 8;
    su.residual = 3.5f;
    su.gain = 1.0f;
    su.converged = true;
    emit("STICKIES_SURFACE", s_pub, enc(su));
    if (tracking) {
      t.stage_ms["surface_in"].push_back((s_in - f_pub) / 1000.0);
      t.stage_ms["surface"].push_back((s_pub - s_in) / 1000.0);
      if (su.status == surface_t::STATUS_TRACKED) t.surface_err.push_back(0.5);
    }
    if (s == 50) {  // wrong fingerprint
      auto b = enc(su);
      b[0] ^= 0xff;
      emit("STICKIES_SURFACE", s_pub + 1, std::move(b));
      ++t.malformed["STICKIES_SURFACE"];
    }
    if (s == spec.init_frames - 5 || s == spec.init_frames - 1) {
      templates_t tp{};
      tp.id = s == spec.init_frames - 5 ? 5001 : 5002;
      tp.seq = s;
      tp.publish_utime = s_pub + 2;
      tp.request_id = -1;
      put(tp.projector_rect, rect(300, 200, 400, 300));
      put(tp.surface_corners, tracked_surf);
      tp.h_pc[0][0] = tp.h_pc[1][1] = tp.h_pc[2][2] = 1;
      tp.size = 16;
      tp.iplus_mean = 150;
      tp.iminus_mean = 60;
      tp.n = 256;
      tp.iplus.assign(256, 150.f);
      tp.iminus.assign(256, 60.f);
      emit("STICKIES_TEMPLATES", tp.publish_utime, enc(tp));
    }

    // Fiducial.
    const int64_t fi_in = s_pub + 30;
    const int64_t fi_pub = fi_in + 100 + 5 * (s % 7);
    fiducial_t fi{};
    fi.seq = s;
    fi.exposure_utime = E;
    fi.input_utime = fi_in;
    fi.publish_utime = fi_pub;
    fi.templates_id = tracking ? 5002 : -1;
    fi.status = !tracking ? fiducial_t::STATUS_SKIPPED
                : dropped150 ? fiducial_t::STATUS_FRAME_DROPPED
                : lost       ? fiducial_t::STATUS_FAILED
                             : fiducial_t::STATUS_TRACKED;
    fi.tracking_state = lost ? fiducial_t::TRACKING_LOST : fiducial_t::TRACKING_OK;
    fi.polarity = pattern == frame_t::PATTERN_NOT_F ? 1 : 0;
    put(fi.corners, tracked_fid);
    put(fi.surface_corners, tracked_surf);
    put(fi.projector_corners, rect(400, 300, 200, 150));
    fi.iterations = 5;
    fi.residual = 0.1f;
    fi.converged = true;
    emit("STICKIES_FIDUCIAL", fi_pub, enc(fi));
    if (tracking) {
      t.stage_ms["fiducial_in"].push_back((fi_in - s_pub) / 1000.0);
      t.stage_ms["fiducial"].push_back((fi_pub - fi_in) / 1000.0);
      if (fi.status == fiducial_t::STATUS_TRACKED) {
        t.fiducial_err.push_back(dy);
        t.visual.push_back(std::hypot(a - 0.3, dy - 0.4));
      }
    }
    if (s == 60) {  // truncated
      auto b = enc(fi);
      b.resize(b.size() - 7);
      emit("STICKIES_FIDUCIAL", fi_pub + 1, std::move(b));
      ++t.malformed["STICKIES_FIDUCIAL"];
    }

    // Command, its forward, the projector's state.
    const int64_t c_in = fi_pub + 20, c_pub = c_in + 50, fwd = c_pub + 80 + 4 * (s % 5);
    projector_cmd_t cmd{};
    cmd.seq = s;
    cmd.exposure_utime = E;
    cmd.input_utime = c_in;
    cmd.publish_utime = c_pub;
    cmd.forward_utime = 0;
    cmd.mode = !tracking ? projector_cmd_t::MODE_INIT
               : (dropped150 || lost) ? projector_cmd_t::MODE_HOLD
                                      : projector_cmd_t::MODE_TRACK;
    cmd.request_id = -1;
    put(cmd.fiducial_corners, rect(400, 300, 200, 150));
    cmd.content_h[0][0] = cmd.content_h[1][1] = cmd.content_h[2][2] = 1;
    put(cmd.init_rect, rect(300, 200, 400, 300));
    put(cmd.goal_corners, rect(400, 300, 200, 150));
    emit("STICKIES_PROJECTOR_CMD", c_pub, enc(cmd));
    projector_cmd_t fw = cmd;
    fw.forward_utime = fwd;
    emit("STICKIES_SIM_PROJECTOR", fwd, enc(fw));
    projector_state_t st{};
    st.utime = fwd + 5;
    st.cmd_seq = s;
    st.cmd_exposure_utime = E;
    st.cmd_forward_utime = fwd;
    st.mode = cmd.mode;
    st.binary_frame = -1;
    st.received = st.applied = s + 1;
    put(st.fiducial_corners, rect(400, 300, 200, 150));
    emit("STICKIES_PROJECTOR_STATE", st.utime, enc(st));
    if (s % 50 == 0) {  // an idle repeat: the same command, later
      st.utime += 1200;
      emit("STICKIES_PROJECTOR_STATE", st.utime, enc(st));
    }
    if (tracking) {
      t.stage_ms["controller_in"].push_back((c_in - fi_pub) / 1000.0);
      t.stage_ms["controller"].push_back((c_pub - c_in) / 1000.0);
      t.stage_ms["projector"].push_back((fwd - c_pub) / 1000.0);
      t.stage_ms["capture_to_command"].push_back((fwd - E) / 1000.0);
    }

    if (s % 40 == 0) {
      heartbeat_t hb{};
      hb.utime = E + 900;
      hb.service = "surface_tracker";
      hb.pid = 1234;
      hb.host = "sim";
      hb.progress = s;
      hb.last_seq = s;
      hb.state = heartbeat_t::RUNNING;
      emit("STICKIES_HEARTBEAT", hb.utime, enc(hb));
    }
    if (s == spec.init_frames || s == 300) {
      tracking_status_t ts_msg{};
      ts_msg.utime = E + 950;
      ts_msg.service = "fiducial_tracker";
      ts_msg.seq = s;
      ts_msg.state = s == 300 ? tracking_status_t::STATE_LOST : tracking_status_t::STATE_TRACKING;
      ts_msg.templates_id = 5002;
      emit("STICKIES_TRACKING_STATUS", ts_msg.utime, enc(ts_msg));
    }
  }
  emit("SOMETHING_ELSE", kT0 + 77, {1, 2, 3});

  run.utime = kT0 + spec.frames * kPeriod + 5000;
  run.state = run_t::STATE_END;
  run.frames = spec.frames;
  emit("STICKIES_RUN", run.utime, enc(run));

  std::stable_sort(ev.begin(), ev.end(), [](const Event& x, const Event& y) { return x.utime < y.utime; });
  if (truth) *truth = std::move(t);
  return ev;
}

void writeLogs(const std::vector<Event>& events, const std::string& control_log, const std::string& frames_log) {
  lcm::LogFile ctl(control_log, "w"), bulk(frames_log, "w");
  if (!ctl.good() || !bulk.good()) throw std::runtime_error("cannot write the logs");
  for (const Event& e : events) {
    lcm::LogEvent le{};
    le.timestamp = e.utime;
    le.channel = e.channel;
    le.datalen = static_cast<int32_t>(e.bytes.size());
    le.data = const_cast<uint8_t*>(e.bytes.data());
    if ((e.bulk ? bulk : ctl).writeEvent(&le) != 0) throw std::runtime_error("log write failed");
  }
}

}  // namespace stickies::synth
