// stickies-rig-sim: the virtual world as a process (DESIGN sec. 7).
//
// Runs the projector's binary-frame schedule, applies the commands the
// projector's sim backend forwards (STICKIES_SIM_PROJECTOR) at their
// simulated arrival, renders one camera frame per fiducial slot into a
// shared-memory ring (the virtual camera, read by stickies-capture's sim
// backend via STICKIES_SIM_CAMERA), publishes the ground truth
// (STICKIES_TRUTH) and, every few frames, the observer view on the bulk URL.
//
// Clocks (rig.clock):
//   lockstep  frame t is rendered once every command due before its
//             exposure (seq s with s + latency <= t) has arrived, or after
//             rig.lockstep_timeout_ms; the result does not depend on how
//             fast the peers are: same config + seed, same log.
//   realtime  frames on the wall clock at rig.camera_fps; commands take
//             effect at their wall-clock arrival plus rig.device_latency_us.
//             Like a board, the rig hides the content by itself when no
//             command came for rig.device_hide_after_ms (the projector
//             service died), keeping the fiducial for the trackers.
//
// Ground truth of the surface corners: the sheet points that the init
// rectangle's corners lit in the ARUCO frame of the initialisation that
// produced the templates in use (before any initialisation: the rig's
// content rectangle). So the true alignment error is measured on the same
// physical points the trackers anchor to.
#include <poll.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <cmath>
#include <set>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "content/content_config.h"
#include "rig/content.h"
#include "rig/pattern_canvas.h"
#include "rig/patterns.h"
#include "rig/projector_timeline.h"
#include "rig/renderer.h"
#include "rig/shown_alignment.h"
#include "sim_config.h"
#include "stickies/frame_t.hpp"
#include "stickies/heartbeat_t.hpp"
#include "stickies/projector_cmd_t.hpp"
#include "stickies/run_t.hpp"
#include "stickies/templates_t.hpp"
#include "stickies/truth_t.hpp"
#include "support/clock.h"
#include "support/convert.h"
#include "support/lcm_node.h"
#include "support/service_main.h"
#include "tracking/tracking_config.h"
#include "transport/frame_ring.h"
#include "util/channels.h"

namespace stickies {
namespace {

using rig::ProjectorMode;

/// Dispatches every message already waiting (handle() takes one per call:
/// a rig that only handled one per frame fell behind its inbox by seconds
/// when it rendered late, and every command took effect that much later).
void drain(svc::LcmEndpoint& lcm) { lcm.drain(); }

/// Waits until the monotonic time `target_us`, dispatching LCM meanwhile.
void waitUntil(svc::LcmEndpoint& lcm, int64_t target_us) {
  for (;;) {
    const int64_t now = svc::monoUs();
    if (now >= target_us) return drain(lcm);
    lcm.wait(target_us - now);
  }
}

/// Inverse of rotationFromRpyDeg (R = Rz(yaw) Ry(pitch) Rx(roll)), degrees.
rig::Vec3 rollPitchYawDeg(const Mat3& R) {
  constexpr double kDeg = 180.0 / M_PI;
  return rig::Vec3(std::atan2(R(2, 1), R(2, 2)) * kDeg, std::asin(std::clamp(-R(2, 0), -1.0, 1.0)) * kDeg,
              std::atan2(R(1, 0), R(0, 0)) * kDeg);
}

Quad applyToQuad(const Mat3& H, const Quad& q) {
  Quad out;
  for (int i = 0; i < 4; ++i) out[i] = applyH(H, q[i]);
  return out;
}

class RigProcess {
 public:
  RigProcess(const svc::ServiceContext& ctx, Config root)
      : root_(std::move(root)),
        sc_(sim::parseSimConfig(root_)),
        ch_(parseChannels(root_)),
        urls_(svc::parseLcmUrls(root_)),
        tracking_(parseTrackingConfig(root_.sectionOr("tracking"))),
        scene_(rig::buildScene(sc_.rig)),
        renderer_(scene_, sc_.rig.render),
        observer_renderer_(scene_, observerSettings(sc_.rig.render, sc_)),
        canvas_(cv::Size(sc_.rig.projector.intrinsics().width_px, sc_.rig.projector.intrinsics().height_px)),
        timeline_(sc_.latency_frames),
        shown_(sc_.binary_per_camera, sc_.camera_fps, sc_.hold_s),
        lcm_(urls_.control),
        bulk_(urls_.bulk),
        heartbeat_(lcm_, ch_.heartbeat, ctx.name),
        ctx_(ctx) {
    cam_ = cv::Size(sc_.rig.camera.intrinsics().width_px, sc_.rig.camera.intrinsics().height_px);
    proj_ = cv::Size(sc_.rig.projector.intrinsics().width_px, sc_.rig.projector.intrinsics().height_px);
    ring_.emplace(transport::FrameRingWriter::create(sc_.camera_ring, sc_.ring_slots,
                                                     static_cast<size_t>(cam_.area())));
    obs_pattern_.create(proj_, CV_8UC1);
    obs_scratch_.create(proj_, CV_8UC1);
    obs_image_.create(cam_, CV_8UC1);
    display_lut_.create(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i)
      display_lut_.at<uint8_t>(i) = cv::saturate_cast<uint8_t>(255.0 * std::pow(i / 255.0, 1.0 / 2.2));
    content_ = rig::loadContent(sc_.content_image, cv::Size(sc_.content_width, sc_.content_height));
    setUpContent();
    frame_period_us_ = 1e6 / sc_.camera_fps;
    lcm_.subscribe<projector_cmd_t>(ch_.sim_projector,
                                    [this](const projector_cmd_t& m, int64_t) { onProjector(m); });
    lcm_.subscribe<heartbeat_t>(ch_.heartbeat, [this](const heartbeat_t& m, int64_t) { seen_.insert(m.service); });
    lcm_.subscribe<templates_t>(ch_.templates, [this](const templates_t& m, int64_t) { onTemplates(m); });
    preparePublications();
    // At most one display interval ends per binary frame: no allocation per frame.
    const size_t per_frame = static_cast<size_t>(sc_.binary_per_camera);
    shown_ended_.reserve(per_frame);
    truth_.shown_cmd_seq.reserve(per_frame);
    truth_.shown_binary_frames.reserve(per_frame);
    truth_.shown_alignment_rms_px.reserve(per_frame);
    truth_.shown_alignment_max_px.reserve(per_frame);
  }

  int run() {
    const bool lockstep = sc_.clock == "lockstep";
    waitForPeers();  // both clocks: a frame rendered before the projector is up would be blank
    publishRun(run_t::STATE_START, 0);
    const int64_t frames = static_cast<int64_t>(std::llround(sc_.duration_s * sc_.camera_fps));
    spdlog::info("rig_sim: {} frames at {} Hz ({}), latency {} frames, texture {}", frames, sc_.camera_fps, sc_.clock,
                 sc_.latency_frames, sc_.rig.texture_path);
    start_mono_us_ = svc::monoUs();
    int64_t t = 0;
    for (; t < frames && !ctx_.stopRequested(); ++t) {
      if (lockstep) {
        gate(t);
      } else {
        waitUntil(lcm_, start_mono_us_ + static_cast<int64_t>(std::llround(t * frame_period_us_)));
        deviceDeadman(t);
      }
      renderFrame(t);
      next_frame_ = t + 1;
      drain(lcm_);
      heartbeat_.tick(t + 1, t);
      if (t > 0 && t % static_cast<int64_t>(sc_.camera_fps) == 0)
        spdlog::info("rig_sim: {:.1f} s simulated ({} frames), {} commands timed out", t / sc_.camera_fps, t,
                     timeline_.timedOut());
    }
    publishRun(run_t::STATE_END, t);
    // Let the last messages drain so that loggers and peers see the end.
    const int64_t until = svc::monoUs() + 300000;
    while (svc::monoUs() < until) {
      lcm_.handle(10);
      heartbeat_.tick(t, t - 1);  // still alive (heartbeat.period_s may be short)
    }
    spdlog::info("rig_sim: done, {} frames, {} commands received, {} timed out, observer view deferred {} times, "
                 "content hidden by the device {} times", t, timeline_.received(), timeline_.timedOut(),
                 observer_deferred_, device_hidden_);
    return 0;
  }

 private:
  /// A person's view: no sensor noise, brighter than the camera's 400 us
  /// exposure (white paper fully lit ~240 instead of ~150), and encoded for
  /// display with gamma 1/2.2 (the renderer's values are linear).
  static rig::RenderSettings observerSettings(rig::RenderSettings s, const sim::SimConfig& sc) {
    s.noise = false;
    s.gain *= sc.observer_gain;
    if (sc.observer_ambient_dn >= 0) {  // a darker room is darker off the sheet too
      if (s.ambient_dn > 0) s.background_dn *= sc.observer_ambient_dn / s.ambient_dn;
      s.ambient_dn = sc.observer_ambient_dn;
    }
    return s;
  }

  /// The content of the observer view (projector.content, common/content):
  /// the static grey image of before (source image, sequence grey: the
  /// path the tests know), a grey frame of another source, or the colour
  /// average of a binary frame sequence. Only the observer view changes:
  /// the camera's frames do not depend on the content.
  void setUpContent() {
    const Config c = root_.sectionOr("projector").sectionOr("content");
    spec_ = content::parseContentSpec(c);
    if (spec_.source != "image" || spec_.colour()) source_ = content::openContent(spec_, c);
    if (spec_.colour()) {
      picture_.emplace(proj_, content::sequenceOf(spec_, c, sc_.binary_per_camera), tracking_.surface.layout,
                       spec_.contrast);
      overlay_ = content::AnnotationOverlay(spec_.anchors, spec_.anchor_radius_px);
      for (cv::Mat& m : obs_channels_) m.create(cam_, CV_8UC1);
      obs_msg_data_px_ = 3;
      const content::BitplaneSequence& q = picture_->sequence();
      spdlog::info("rig_sim: observer in colour, sequence {} ({} binary frames, {} fiducial slots, {} levels per "
                   "channel, peak light R {:.3f} G {:.3f} B {:.3f} of full)",
                   spec_.sequence_name, q.size(), q.fiducialSlots(), q.levels(2), q.peakLight(2), q.peakLight(1),
                   q.peakLight(0));
    }
    if (source_) spdlog::info("rig_sim: content {}", source_->describe());
  }

  void preparePublications() {
    cam_msg_.transport = frame_t::TRANSPORT_SHM;
    cam_msg_.ring = sc_.camera_ring;
    cam_msg_.width = static_cast<int16_t>(cam_.width);
    cam_msg_.height = static_cast<int16_t>(cam_.height);
    cam_msg_.exposure_us = static_cast<float>(1e6 / (sc_.camera_fps * sc_.binary_per_camera));
    cam_msg_.gain = static_cast<float>(sc_.rig.render.gain);
    cam_msg_.data_size = 0;
    obs_msg_ = cam_msg_;
    obs_msg_.transport = frame_t::TRANSPORT_INLINE;
    obs_msg_.ring.clear();
    obs_msg_.pattern = frame_t::PATTERN_OBSERVER;
    obs_msg_.roi_x = obs_msg_.roi_y = 0;
    obs_msg_.roi_width = static_cast<int16_t>(cam_.width);
    obs_msg_.roi_height = static_cast<int16_t>(cam_.height);
    obs_msg_.data_size = obs_msg_data_px_ * cam_.area();  // 3: BGR (the analyser takes it)
    obs_msg_.data.resize(static_cast<size_t>(obs_msg_.data_size));
  }

  void waitForPeers() {
    const int64_t deadline = svc::monoUs() + static_cast<int64_t>(sc_.start_timeout_s * 1e6);
    auto missing = [&] {
      std::string m;
      for (const std::string& s : sc_.wait_for)
        if (!seen_.count(s)) m += (m.empty() ? "" : ", ") + s;
      if (!projector_seen_) m += std::string(m.empty() ? "" : ", ") + "projector start-up state";
      return m;
    };
    while (!ctx_.stopRequested()) {
      heartbeat_.tick(0, -1, heartbeat_t::STARTING);
      if (missing().empty()) break;
      if (svc::monoUs() > deadline) {
        spdlog::warn("rig_sim: starting without {} (not heard within {} s)", missing(), sc_.start_timeout_s);
        break;
      }
      lcm_.handle(50);
    }
    // One more moment so that every peer has its subscriptions in place.
    const int64_t settle = svc::monoUs() + 200000;
    while (svc::monoUs() < settle) {
      lcm_.handle(10);
      heartbeat_.tick(0, -1, heartbeat_t::STARTING);
    }
  }

  void gate(int64_t t) {
    if (timeline_.ready(t)) return;
    const int64_t wait_start = svc::monoUs();
    const int64_t deadline = wait_start + static_cast<int64_t>(sc_.lockstep_timeout_ms * 1000.0);
    while (!timeline_.ready(t)) {
      const int64_t now = svc::monoUs();
      if (now >= deadline || ctx_.stopRequested()) {
        const int missing = timeline_.markTimedOut(t);
        if (timed_out_logged_++ < 20)
          spdlog::warn("rig_sim: frame {}: {} command(s) up to seq {} did not arrive within {} ms", t, missing,
                       timeline_.dueSeq(t), sc_.lockstep_timeout_ms);
        return;
      }
      // Waiting for the command is lock-step's normal beat; DEGRADED only
      // when a peer is slow. (Flipping the state every frame made the
      // heartbeat, which publishes on a state change, go out ~275 times a
      // second to every process on the URL.)
      heartbeat_.tick(t, t - 1, now - wait_start > 100000 ? heartbeat_t::DEGRADED : heartbeat_t::RUNNING);
      lcm_.handle(static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(50, (deadline - now) / 1000))));
    }
  }

  /// Real time: no command for device_hide_after_ms while content is up
  /// hides it from frame `t` on (once per silence).
  void deviceDeadman(int64_t t) {
    if (!(sc_.device_hide_after_ms > 0) || last_command_us_ == 0 || deadman_fired_ ||
        last_cmd_.mode != ProjectorMode::kTrack || last_cmd_.content_hidden)
      return;
    if (svc::monoUs() - last_command_us_ <= static_cast<int64_t>(sc_.device_hide_after_ms * 1000)) return;
    rig::ProjectorCommand c = last_cmd_;
    c.seq = -2;
    c.content_hidden = true;
    timeline_.add(c, static_cast<double>(t) - 1e-6);
    deadman_fired_ = true;
    if (device_hidden_++ < 10)
      spdlog::warn("rig_sim: no projector command for {} ms: the device hides the content", sc_.device_hide_after_ms);
  }

  void onProjector(const projector_cmd_t& m) {
    last_command_us_ = svc::monoUs();
    deadman_fired_ = false;
    rig::ProjectorCommand c;
    c.seq = m.seq;
    switch (m.mode) {
      case projector_cmd_t::MODE_TRACK: c.mode = ProjectorMode::kTrack; break;
      case projector_cmd_t::MODE_INIT: c.mode = ProjectorMode::kInit; break;
      case projector_cmd_t::MODE_BLANK: c.mode = ProjectorMode::kBlank; break;
      default: c.hold = true; break;
    }
    c.fiducial = svc::toQuad(m.fiducial_corners);
    c.init_rect = svc::toQuad(m.init_rect);
    c.content_h = svc::toMat3(m.content_h);
    c.content_hidden = m.content_hidden;
    if (!c.hold && !(svc::allFinite(c.fiducial) && svc::allFinite(c.init_rect) && c.content_h.allFinite())) {
      // The projector service validates; a device never shows garbage either.
      c.hold = true;
      ++rejected_;
    }
    if (!c.hold) last_cmd_ = c;
    if (m.seq == -1) {  // the projector's start-up state, repeated until its first command
      if (projector_seen_) return;
      projector_seen_ = true;
      timeline_.add(c, -1e18);  // in effect at once
      return;
    }
    if (m.seq < -1) {  // the projector's own commands (watchdog blank, mode requests): from the next frame on
      timeline_.add(c, static_cast<double>(next_frame_) - 1e-6);
      return;
    }
    if (sc_.clock == "lockstep") {
      timeline_.addLockstep(c);
    } else {
      // "Now" is the rig's own clock (the next frame it renders), not the
      // wall clock: when rendering falls behind the wall clock, a wall-clock
      // time stamp would put every command that many frames into the
      // future and add the rig's lag to the loop's latency (measured: the
      // fiducial stopped following the sheet in a loaded real-time run).
      timeline_.add(c, static_cast<double>(next_frame_) - 1e-6 + sc_.device_latency_us / frame_period_us_);
    }
  }

  void onTemplates(const templates_t& m) {
    // A republication after a restart, or a re-acquisition of the same
    // surface: the anchor has not changed.
    if (m.resume || m.reacquired) return;
    // The initialisation used the ARUCO frame just before its ARUCO_INV frame.
    for (int back = 1; back <= 4; ++back) {
      const Anchor& a = anchors_[static_cast<size_t>((m.seq - back) % kAnchors + kAnchors) % kAnchors];
      if (a.seq == m.seq - back && a.valid) {
        active_anchor_ = a;
        return;
      }
    }
    spdlog::warn("rig_sim: templates {} of frame {}: no ARUCO frame recorded just before it; truth keeps the old anchor",
                 m.id, m.seq);
  }

  void renderFrame(int64_t t) {
    // The binary frames shown since the last exposure, before the timeline
    // moves on to this one (every command effective before it has arrived:
    // the gate in lock-step, the rig's own clock in real time). Against the
    // newest anchor: templates arrive with the first TRACK command made from
    // them, which is shown before the next exposure (with the anchor of the
    // last exposure that command measured 24 px, the distance from the
    // content rectangle to the init rectangle, at the start of every run).
    shown_ended_.clear();
    if (t > 0)
      shown_.measure(t - 1, scene_, timeline_, active_anchor_.valid ? &active_anchor_.texel : nullptr, shown_ended_);
    const double sim_t = t / sc_.camera_fps;
    const rig::FrameGeometry g = scene_.at(std::max(0.0, sim_t - sc_.hold_s));
    const rig::ShownState& st = timeline_.at(t);
    const int8_t pattern = rig::patternAt(st, t);
    const Quad& shown = st.mode == ProjectorMode::kTrack ? st.fiducial : st.init_rect;
    // The canvas draws the same pixels as rig::makeFiducial etc., in spans
    // and clearing only what the last pattern lit (tests/unit/test_render_fast_paths.cpp).
    switch (pattern) {
      case frame_t::PATTERN_F:
      case frame_t::PATTERN_NOT_F:
        canvas_.fiducial(st.fiducial, svc::polarityOf(pattern), tracking_.surface.layout);
        break;
      case frame_t::PATTERN_WHITE: canvas_.white(); break;
      case frame_t::PATTERN_ARUCO:
      case frame_t::PATTERN_ARUCO_INV:
        canvas_.aruco(st.init_rect, tracking_.init.marker, pattern == frame_t::PATTERN_ARUCO_INV);
        break;
      default: canvas_.black(); break;
    }
    transport::FrameInfo info{t, cam_.width, cam_.height, cam_.width, static_cast<uint32_t>(cam_.area())};
    uint8_t* px = ring_->begin(info);
    cv::Mat out(cam_, CV_8UC1, px);
    renderer_.render(g, canvas_.image(), static_cast<uint64_t>(t), out);
    const transport::SlotRef ref = ring_->commit();

    if (pattern == frame_t::PATTERN_ARUCO) recordAnchor(t, g, st.init_rect);

    const int64_t now = svc::nowUtime();
    cam_msg_.seq = t;
    cam_msg_.exposure_utime = now;
    cam_msg_.sim_time_us = static_cast<int64_t>(std::llround(sim_t * 1e6));
    cam_msg_.pattern = pattern;
    cam_msg_.projector_cmd_seq = st.cmd_seq;
    svc::fromQuad(shown, cam_msg_.projector_corners);
    cam_msg_.slot = ref.slot;
    cam_msg_.generation = ref.generation;
    cam_msg_.publish_utime = svc::nowUtime();
    lcm_.publish(ch_.sim_camera, cam_msg_);

    publishTruth(t, g, st, pattern, shown, cam_msg_);
    if (sc_.observer_every > 0 && t % sc_.observer_every == 0) observer_due_ = true;
    if (observer_due_ && observerFits(t)) {
      const int64_t t0 = svc::monoUs();
      publishObserver(g, st, cam_msg_);
      observer_us_ = 0.8 * observer_us_ + 0.2 * static_cast<double>(svc::monoUs() - t0);
      observer_due_ = false;
    }
  }

  /// Real time: the observer view (~3 ms of CPU per view, ~7x a camera
  /// frame; tests/bench BM_ObserverView) is drawn when it ends before the
  /// next camera frame is due, else on a later frame, so that it does not
  /// make camera frames late; after observer_every frames of waiting it is
  /// drawn anyway (at worst half the configured rate). Lock-step: always on
  /// its frame (deterministic).
  bool observerFits(int64_t t) {
    if (sc_.clock == "lockstep") return true;
    if (observer_waited_ >= sc_.observer_every) {
      observer_waited_ = 0;
      return true;
    }
    const int64_t next_due = start_mono_us_ + static_cast<int64_t>(std::llround((t + 1) * frame_period_us_));
    if (svc::monoUs() + static_cast<int64_t>(observer_us_) <= next_due) {
      observer_waited_ = 0;
      return true;
    }
    ++observer_waited_;
    ++observer_deferred_;
    return false;
  }

  void recordAnchor(int64_t t, const rig::FrameGeometry& g, const Quad& rect) {
    Anchor& a = anchors_[static_cast<size_t>(t % kAnchors)];
    a.seq = t;
    a.valid = false;
    if (!g.homographies.plane_visible) return;
    const auto cam = rig::projectorToCamera(g, rect);
    if (!cam) return;
    a.texel = applyToQuad(g.homographies.cam_to_texel, *cam);
    a.valid = svc::allFinite(a.texel);
  }

  void publishTruth(int64_t t, const rig::FrameGeometry& g, const rig::ShownState& st, int8_t pattern,
                    const Quad& shown, const frame_t& cam) {
    truth_.seq = t;
    truth_.sim_time_us = cam.sim_time_us;
    truth_.exposure_utime = cam.exposure_utime;
    truth_.pattern = pattern;
    truth_.projector_cmd_seq = st.cmd_seq;
    const rig::SurfaceTruth surface_truth =
        rig::trueSurfaceCorners(g, active_anchor_.valid ? &active_anchor_.texel : nullptr);
    const Quad& surface = surface_truth.corners;
    const bool surface_ok = surface_truth.valid;
    truth_.surface_valid = surface_ok;
    svc::fromQuad(surface, truth_.surface_corners);
    std::optional<Quad> fid;
    if (st.mode == ProjectorMode::kTrack) fid = rig::projectorToCamera(g, st.fiducial);
    truth_.fiducial_valid = fid.has_value() && svc::allFinite(*fid);
    svc::fromQuad(truth_.fiducial_valid ? *fid : Quad{}, truth_.fiducial_corners);
    svc::fromQuad(shown, truth_.projector_corners);
    truth_.alignment_rms_px = (truth_.fiducial_valid && surface_ok) ? cornerRms(*fid, surface) : -1.0;
    const rig::Vec3 p = g.plane_to_world.t;
    for (int i = 0; i < 3; ++i) truth_.plane_position_mm[i] = p[i];
    const rig::Vec3 r = rollPitchYawDeg(g.plane_to_world.R);
    for (int i = 0; i < 3; ++i) truth_.plane_rotation_deg[i] = r[i];
    truth_.shown_n = static_cast<int16_t>(shown_ended_.size());
    truth_.shown_cmd_seq.clear();
    truth_.shown_binary_frames.clear();
    truth_.shown_alignment_rms_px.clear();
    truth_.shown_alignment_max_px.clear();
    for (const rig::ShownInterval& iv : shown_ended_) {
      truth_.shown_cmd_seq.push_back(iv.cmd_seq);
      truth_.shown_binary_frames.push_back(iv.binary_frames);
      truth_.shown_alignment_rms_px.push_back(iv.rms_px);
      truth_.shown_alignment_max_px.push_back(iv.max_px);
    }
    lcm_.publish(ch_.truth, truth_);
  }

  void publishObserver(const rig::FrameGeometry& g, const rig::ShownState& st, const frame_t& cam) {
    const double content_t = static_cast<double>(cam.sim_time_us) * 1e-6;
    if (picture_) {
      renderColourObserver(g, st, cam, content_t);
    } else {
      if (source_ && st.mode == ProjectorMode::kTrack) cv::cvtColor(source_->frameAt(content_t), content_, cv::COLOR_BGR2GRAY);
      renderGreyObserver(g, st, cam);
    }
    obs_msg_.seq = cam.seq;
    obs_msg_.exposure_utime = cam.exposure_utime;
    obs_msg_.sim_time_us = cam.sim_time_us;
    obs_msg_.projector_cmd_seq = cam.projector_cmd_seq;
    std::memcpy(obs_msg_.projector_corners, cam.projector_corners, sizeof obs_msg_.projector_corners);
    obs_msg_.publish_utime = svc::nowUtime();
    bulk_.publish(ch_.observer, obs_msg_);
  }

  /// One render per colour channel (the texture is one reflectance for all
  /// three; each channel is lit by its plane of the averaged sequence).
  void renderColourObserver(const rig::FrameGeometry& g, const rig::ShownState& st, const frame_t& cam,
                            double content_t) {
    const content::BitplaneSequence& q = picture_->sequence();
    const std::array<cv::Mat, 3>* planes = nullptr;
    if (st.mode == ProjectorMode::kTrack) {
      const Quad* texels = active_anchor_.valid ? &active_anchor_.texel : nullptr;
      planes = &picture_->track(source_->frameAt(content_t), st.content_h, st.fiducial, &overlay_, texels,
                                !st.content_hidden);
    } else if (st.mode == ProjectorMode::kInit) {
      // WHITE, BLACK, ARUCO, ARUCO_INV in the fiducial slots: about a quarter lit on average.
      planes = &picture_->uniform(0.25 * q.fiducialSlots() / q.size() * spec_.contrast.fiducial_level);
    } else {
      planes = &picture_->uniform(0.0);
    }
    for (size_t c = 0; c < 3; ++c)
      observer_renderer_.render(g, (*planes)[c], static_cast<uint64_t>(cam.seq), obs_channels_[c]);
    cv::Mat out(cam_, CV_8UC3, obs_msg_.data.data());
    cv::merge(obs_channels_.data(), 3, out);
    cv::LUT(out, display_lut_, out);
  }

  void renderGreyObserver(const rig::FrameGeometry& g, const rig::ShownState& st, const frame_t& cam) {
    if (st.mode == ProjectorMode::kTrack) {
      rig::composeObserverPattern(content_, st.content_h, st.fiducial, true, sc_.content_share, proj_, obs_scratch_,
                                  obs_pattern_, !st.content_hidden);
    } else {
      // Init frames: WHITE, BLACK, ARUCO, ARUCO_INV average to a quarter-lit
      // screen plus a half-lit rectangle in the fiducial share.
      obs_pattern_.setTo(cv::Scalar(cvRound(255.0 * (1.0 - sc_.content_share) * 0.25)));
    }
    cv::Mat out(cam_, CV_8UC1, obs_msg_.data.data());
    observer_renderer_.render(g, obs_pattern_, static_cast<uint64_t>(cam.seq), out);
    cv::LUT(out, display_lut_, out);  // linear radiance -> display (sRGB-like) for a person's eye
  }

  void publishRun(int8_t state, int64_t frames) {
    run_t r;
    r.utime = svc::nowUtime();
    r.state = state;
    r.frames = frames;
    r.camera_fps = sc_.camera_fps;
    r.binary_fps = sc_.camera_fps * sc_.binary_per_camera;
    r.latency_frames = sc_.latency_frames;
    r.clock = sc_.clock;
    r.seed = sc_.seed;
    r.content_width = static_cast<int16_t>(content_.cols);
    r.content_height = static_cast<int16_t>(content_.rows);
    YAML::Emitter e;
    e << root_.node();
    r.config_yaml = e.c_str();
    lcm_.publish(ch_.run, r);
  }

  struct Anchor {
    int64_t seq = -1;
    bool valid = false;
    Quad texel{};
  };
  static constexpr int64_t kAnchors = 1024;  // frames: the templates may come long after their ARUCO frame in real time

  Config root_;
  sim::SimConfig sc_;
  Channels ch_;
  svc::LcmUrls urls_;
  TrackingConfig tracking_;
  rig::Scene scene_;
  rig::Renderer renderer_, observer_renderer_;
  rig::PatternCanvas canvas_;  ///< the camera frame's projector image
  rig::ProjectorTimeline timeline_;
  rig::ShownAlignment shown_;                   ///< the alignment over every binary frame of the display
  std::vector<rig::ShownInterval> shown_ended_;  ///< display intervals that ended since the last exposure
  svc::LcmEndpoint lcm_, bulk_;
  svc::Heartbeat heartbeat_;
  const svc::ServiceContext& ctx_;
  std::optional<transport::FrameRingWriter> ring_;
  cv::Size cam_, proj_;
  cv::Mat obs_pattern_, obs_scratch_, obs_image_, content_, display_lut_;
  frame_t cam_msg_, obs_msg_;
  content::ContentSpec spec_;
  std::unique_ptr<content::ContentSource> source_;       ///< null: the static grey content_
  std::optional<content::ObserverPicture> picture_;      ///< colour observer (a sequence is configured)
  content::AnnotationOverlay overlay_;
  std::array<cv::Mat, 3> obs_channels_;
  int obs_msg_data_px_ = 1;                              ///< bytes per observer px: 1 grey, 3 BGR
  truth_t truth_{};
  std::set<std::string> seen_;
  bool projector_seen_ = false;
  double frame_period_us_ = 2500.0;
  int64_t start_mono_us_ = 0;
  int64_t next_frame_ = 0;
  int timed_out_logged_ = 0;
  int64_t rejected_ = 0;
  rig::ProjectorCommand last_cmd_;  ///< the last command that changed what is shown
  int64_t last_command_us_ = 0;     ///< monotonic arrival of the last command (any mode), 0 none
  bool deadman_fired_ = false;      ///< the device hid the content for the current silence
  int64_t device_hidden_ = 0;       ///< times it did
  bool observer_due_ = false;     ///< an observer view is owed (real time: deferred while frames are due)
  double observer_us_ = 0.0;      ///< recent observer-view cost, us (smoothed)
  int observer_waited_ = 0;       ///< frames the owed view has waited
  int64_t observer_deferred_ = 0;
  std::array<Anchor, kAnchors> anchors_{};
  Anchor active_anchor_;
};

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) {
  using namespace stickies;
  return svc::runService("rig_sim", argc, argv, [](const svc::ServiceContext& ctx) {
    RigProcess rig(ctx, ctx.root);
    return rig.run();
  });
}
