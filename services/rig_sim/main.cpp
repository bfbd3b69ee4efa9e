// stickies-rig-sim: the virtual world as a process (DESIGN sec. 7).
//
// Runs the projector's binary-frame schedule, applies the commands the
// projector's sim backend forwards (STICKIES_SIM_PROJECTOR) at their
// simulated arrival, renders one camera frame per fiducial slot into a
// shared-memory ring (the virtual camera, read by stickies-capture's sim
// backend via STICKIES_SIM_CAMERA), publishes the ground truth
// (STICKIES_TRUTH) and, every few frames, the observer view on the bulk URL.
//
// The decisions are library code in common/rig, each with its rule in its
// header: when a frame may render (rig/lockstep_clock.h,
// rig/realtime_clock.h), when a command takes effect and the device's
// dead-man (rig/command_intake.h), what is shown (rig/projector_timeline.h)
// and the sheet points the truth is measured on (rig/truth_anchor.h), a
// service's outage on the simulated clock (rig/lockstep_outage.h). This
// file wires them to LCM, the frame ring, the wall clock and, for an
// outage, the victim's signals.
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <set>
#include <string>

#include <opencv2/core.hpp>
#include <spdlog/spdlog.h>

#include "observer_view.h"
#include "rig_messages.h"
#include "rig/command_intake.h"
#include "rig/lockstep_clock.h"
#include "rig/lockstep_outage.h"
#include "rig/pattern_canvas.h"
#include "rig/projector_timeline.h"
#include "rig/realtime_clock.h"
#include "rig/renderer.h"
#include "rig/shown_alignment.h"
#include "rig/truth_anchor.h"
#include "sim_config.h"
#include "stickies/fiducial_t.hpp"
#include "stickies/frame_t.hpp"
#include "stickies/heartbeat_t.hpp"
#include "stickies/projector_cmd_t.hpp"
#include "stickies/run_t.hpp"
#include "stickies/surface_t.hpp"
#include "stickies/templates_t.hpp"
#include "stickies/truth_t.hpp"
#include "support/clock.h"
#include "support/convert.h"
#include "support/lcm_node.h"
#include "support/service_main.h"
#include "support/stamped_publisher.h"
#include "tracking/frame_pattern.h"
#include "tracking/tracking_config.h"
#include "transport/frame_ring.h"
#include "util/channels.h"

namespace stickies {
namespace {

using rig::ProjectorMode;

/// Waits until the monotonic time `target_us`, dispatching LCM meanwhile,
/// then every message already waiting (handle() takes one per call: a rig
/// that only handled one per frame fell behind its inbox by seconds when it
/// rendered late, and every command took effect that much later).
void waitUntil(support::LcmEndpoint& lcm, int64_t target_us) {
  for (;;) {
    const int64_t now = support::monoUs();
    if (now >= target_us) {
      lcm.drain();
      return;
    }
    lcm.wait(target_us - now);
  }
}

rig::ProjectorCommand toCommand(const projector_cmd_t& m) {
  rig::ProjectorCommand c;
  c.seq = m.seq;
  switch (m.mode) {
    case projector_cmd_t::MODE_TRACK: c.mode = ProjectorMode::kTrack; break;
    case projector_cmd_t::MODE_INIT: c.mode = ProjectorMode::kInit; break;
    case projector_cmd_t::MODE_BLANK: c.mode = ProjectorMode::kBlank; break;
    default: c.hold = true; break;
  }
  c.fiducial = support::toQuad(m.fiducial_corners);
  c.init_rect = support::toQuad(m.init_rect);
  c.content_h = support::toMat3(m.content_h);
  c.content_hidden = m.content_hidden;
  return c;
}

rig::TruthAnchor::Templates templatesKind(const templates_t& m) {
  using T = rig::TruthAnchor::Templates;
  return m.resume ? T::kResume : m.reacquired ? T::kReacquisition : T::kInitialisation;
}

class RigProcess {
 public:
  RigProcess(const support::ServiceContext& ctx, Config root)
      : root_(std::move(root)),
        sc_(rig_sim::parseSimConfig(root_)),
        ch_(parseChannels(root_)),
        urls_(support::parseLcmUrls(root_)),
        tracking_(parseTrackingConfig(root_.sectionOr("tracking"))),
        scene_(rig::buildScene(sc_.rig)),
        renderer_(scene_, sc_.rig.render),
        canvas_(cv::Size(sc_.rig.projector.intrinsics().width_px, sc_.rig.projector.intrinsics().height_px)),
        timeline_(sc_.latency_frames),
        shown_(sc_.binary_per_camera, sc_.camera_fps, sc_.hold_s),
        lockstep_(sc_.latency_frames, sc_.lockstep_timeout_ms),
        outage_(sc_.outage),
        realtime_(sc_.camera_fps, sc_.latency_frames, sc_.device_latency_us, sc_.observer_every),
        intake_(sc_.device_hide_after_ms),
        observer_(root_, sc_, tracking_.surface.layout, scene_),
        lcm_(urls_.control),
        bulk_(urls_.bulk),
        heartbeat_(lcm_, ch_.heartbeat, ctx.name),
        camera_out_(lcm_, ch_.sim_camera),
        observer_out_(bulk_, ch_.observer),
        ctx_(ctx),
        cam_msg_(rig_sim::cameraFrameTemplate(sc_)),
        obs_msg_(rig_sim::observerFrameTemplate(cam_msg_, observer_.bytesPerPixel())),
        truth_(rig_sim::truthTemplate(sc_.binary_per_camera)) {
    cam_ = cv::Size(sc_.rig.camera.intrinsics().width_px, sc_.rig.camera.intrinsics().height_px);
    ring_.emplace(transport::FrameRingWriter::create(sc_.camera_ring, sc_.ring_slots,
                                                     static_cast<size_t>(cam_.area())));
    lcm_.subscribe<projector_cmd_t>(ch_.sim_projector, [this](const projector_cmd_t& m, int64_t recv_utime) {
      onProjector(m, recv_utime);
    });
    lcm_.subscribe<heartbeat_t>(ch_.heartbeat, [this](const heartbeat_t& m, int64_t) { onHeartbeat(m); });
    lcm_.subscribe<templates_t>(ch_.templates, [this](const templates_t& m, int64_t) { onTemplates(m); });
    shown_ended_.reserve(static_cast<size_t>(sc_.binary_per_camera));  // at most one per binary frame
    if (outage_.enabled()) subscribePacing();
  }

  int run() {
    waitForPeers();  // both clocks: a frame rendered before the projector is up would be blank
    publishRun(run_t::STATE_START, 0);
    const int64_t frames = static_cast<int64_t>(std::llround(sc_.duration_s * sc_.camera_fps));
    spdlog::info("rig_sim: {} frames at {} Hz ({}), latency {} frames, texture {}", frames, sc_.camera_fps, sc_.clock,
                 sc_.latency_frames, sc_.rig.texture_path);
    realtime_.start(support::monoUs());
    int64_t t = 0;
    for (; t < frames && !ctx_.stopRequested(); ++t) {
      if (sc_.loop == LoopMode::kLockstep) {
        stepLockstep(t);
      } else {
        waitUntil(lcm_, realtime_.dueUs(t));
        if (intake_.checkDeadman(support::monoUs(), t, timeline_) && intake_.deviceHidden() <= 10)
          spdlog::warn("rig_sim: no projector command for {} ms: the device hides the content",
                       sc_.device_hide_after_ms);
      }
      renderFrame(t);
      next_frame_ = t + 1;
      lcm_.drain();
      heartbeat_.tick(camera_out_.progress(), camera_out_.lastSeq());
      if (t > 0 && t % static_cast<int64_t>(sc_.camera_fps) == 0)
        spdlog::info("rig_sim: {:.1f} s simulated ({} frames), {} commands timed out", t / sc_.camera_fps, t,
                     timeline_.timedOut());
    }
    publishRun(run_t::STATE_END, t);
    // Let the last messages drain so that loggers and peers see the end.
    const int64_t until = support::monoUs() + 300000;
    while (support::monoUs() < until) {
      lcm_.handle(10);
      heartbeat_.tick(camera_out_.progress(), camera_out_.lastSeq());  // still alive (heartbeat.period_s may be short)
    }
    spdlog::info("rig_sim: done, {} frames, {} commands received, {} timed out, observer view deferred {} times, "
                 "content hidden by the device {} times", t, timeline_.received(), timeline_.timedOut(),
                 realtime_.observerDeferred(), intake_.deviceHidden());
    if (outage_.enabled())
      spdlog::info("rig_sim: outage: {} late command(s) answering its frames dropped, {} replacement(s) heard within it",
                   outage_late_, outage_.earlyReplacements());
    return 0;
  }

 private:
  void waitForPeers() {
    const int64_t deadline = support::monoUs() + static_cast<int64_t>(sc_.start_timeout_s * 1e6);
    auto missing = [&] {
      std::string m;
      for (const std::string& s : sc_.wait_for)
        if (!seen_.count(s)) m += (m.empty() ? "" : ", ") + s;
      if (!intake_.startupSeen()) m += std::string(m.empty() ? "" : ", ") + "projector start-up state";
      return m;
    };
    while (!ctx_.stopRequested()) {
      heartbeat_.tick(camera_out_.progress(), camera_out_.lastSeq(), heartbeat_t::STARTING);
      if (missing().empty()) break;
      if (support::monoUs() > deadline) {
        spdlog::warn("rig_sim: starting without {} (not heard within {} s)", missing(), sc_.start_timeout_s);
        break;
      }
      lcm_.handle(50);
    }
    // One more moment so that every peer has its subscriptions in place.
    const int64_t settle = support::monoUs() + 200000;
    while (support::monoUs() < settle) {
      lcm_.handle(10);
      heartbeat_.tick(camera_out_.progress(), camera_out_.lastSeq(), heartbeat_t::STARTING);
    }
  }

  /// Lock-step: the usual gate, or the outage's schedule (rig/lockstep_outage.h).
  void stepLockstep(int64_t t) {
    switch (outage_.phase(t)) {
      case rig::LockstepOutage::Phase::kNormal: gate(t); break;
      case rig::LockstepOutage::Phase::kFreeze: freezeVictim(t); break;
      case rig::LockstepOutage::Phase::kOutage: waitForPacing(t, sc_.lockstep_timeout_ms); break;
      case rig::LockstepOutage::Phase::kTakeover:
        takeOver(t);
        gate(t);
        break;
    }
    // With an outage the device's dead-man runs on the simulated clock: the
    // outage's frames pass in no wall time, and a board hides content after
    // its silence in the world's time.
    if (outage_.enabled() && intake_.checkDeadman(simUs(t), t, timeline_))
      spdlog::info("rig_sim: frame {}: no projector command for {} ms (simulated): the device hides the content", t,
                   sc_.device_hide_after_ms);
  }

  int64_t simUs(int64_t frame) const { return std::llround(static_cast<double>(frame) / sc_.camera_fps * 1e6); }

  void onHeartbeat(const heartbeat_t& m) {
    seen_.insert(m.service);
    if (!outage_.enabled() || m.service != outage_.config().service) return;
    if (outage_.onVictimHeartbeat(m.pid))
      spdlog::error("rig_sim: outage: {} pid {} heard while pid {} is frozen: replaced within the outage (the "
                    "supervisor's hang rules must be off), this run is not deterministic",
                    m.service, m.pid, outage_.frozenPid());
    victim_pid_ = m.pid;
  }

  /// The answers of the stage before the victim (their seqs pace the outage's frames).
  void subscribePacing() {
    const std::optional<rig::PipelineStage> s = outage_.pacingStage();
    if (!s) return;
    auto seen = [this](int64_t seq) { pacing_seq_ = std::max(pacing_seq_, seq); };
    switch (*s) {
      case rig::PipelineStage::kCapture:
        lcm_.subscribe<frame_t>(ch_.frame, [seen](const frame_t& m, int64_t) { seen(m.seq); });
        break;
      case rig::PipelineStage::kSurfaceTracker:
        lcm_.subscribe<surface_t>(ch_.surface, [seen](const surface_t& m, int64_t) { seen(m.seq); });
        break;
      case rig::PipelineStage::kFiducialTracker:
        lcm_.subscribe<fiducial_t>(ch_.fiducial, [seen](const fiducial_t& m, int64_t) { seen(m.seq); });
        break;
      case rig::PipelineStage::kController:
        lcm_.subscribe<projector_cmd_t>(ch_.projector_cmd, [seen](const projector_cmd_t& m, int64_t) { seen(m.seq); });
        break;
      case rig::PipelineStage::kProjector: break;  // the victim's upstream is never the last stage
    }
  }

  /// Dispatches LCM (heartbeat ticking) until `done` or `wait_ms` of wall time; false on the timeout.
  template <class Done>
  bool waitFor(Done done, double wait_ms) {
    const int64_t deadline = support::monoUs() + static_cast<int64_t>(wait_ms * 1000.0);
    while (!done()) {
      if (ctx_.stopRequested() || support::monoUs() >= deadline) return false;
      heartbeat_.tick(camera_out_.progress(), camera_out_.lastSeq());
      lcm_.handle(5);
    }
    return true;
  }

  /// kFreeze: the pipeline idle after frame t-1 (every command up to seq
  /// t-1: the gate of frame t+1), then the victim stopped.
  void freezeVictim(int64_t t) {
    gate(t + 1);
    const std::string& name = outage_.config().service;
    if (victim_pid_ <= 0 || ::kill(victim_pid_, SIGSTOP) != 0) {
      spdlog::error("rig_sim: outage: cannot stop {} (pid {} from its heartbeats): no outage", name, victim_pid_);
      return;
    }
    outage_.frozen(victim_pid_);
    spdlog::info("rig_sim: outage: {} (pid {}) frozen before frame {}; away for {} frames ({:.1f} ms simulated)",
                 name, victim_pid_, t, outage_.config().frames, 1e3 * outage_.config().frames / sc_.camera_fps);
    waitForPacing(t, sc_.lockstep_timeout_ms);
  }

  /// kOutage: no command gate; the victim's upstream has answered frame pacingSeq(t).
  void waitForPacing(int64_t t, double wait_ms) {
    if (!outage_.pacingStage()) return;
    const int64_t need = outage_.pacingSeq(t);
    if (!waitFor([&] { return pacing_seq_ >= need; }, wait_ms))
      spdlog::warn("rig_sim: outage: frame {}: {} did not answer frame {} within {} ms", t,
                   rig::serviceName(*outage_.pacingStage()), need, wait_ms);
  }

  /// kTakeover: the last outage frame answered upstream (the surface
  /// tracker may hold it for its fiducial wait), the victim killed, the
  /// supervisor's replacement listening and its resume state sent, with the
  /// simulated clock stopped; the commands that cannot come given up.
  void takeOver(int64_t t) {
    if (outage_.frozenPid() <= 0) return;  // the freeze failed: nothing to take over
    waitForPacing(t, 1e3 * sc_.start_timeout_s);
    const std::string& name = outage_.config().service;
    outage_.takeoverBegun();
    resume_seen_ = false;
    ::kill(outage_.frozenPid(), SIGKILL);
    const int64_t t0 = support::monoUs();
    const bool back = waitFor([&] { return victim_pid_ != outage_.frozenPid() && victim_pid_ > 0; },
                              1e3 * sc_.start_timeout_s);
    const bool resumed = back && waitFor([&] { return resume_seen_; }, 2000.0);
    // The resume templates reach the other peers on their own sockets: a moment for them to arrive.
    waitFor([] { return false; }, 100.0);
    // Every seq up to t-1 went to the frozen victim or through it: none of them can come.
    int64_t through = t;
    while (timeline_.dueSeq(through + 1) <= t - 1) ++through;
    const int missing = timeline_.markTimedOut(through);
    spdlog::info("rig_sim: outage: {} killed before frame {}; {} (pid {}) {:.1f} ms (wall) later, resume {}; {} "
                 "command(s) of the outage given up",
                 name, t, back ? "replaced" : "NOT replaced", victim_pid_, (support::monoUs() - t0) / 1e3,
                 resumed ? "sent" : "not heard", missing);
  }

  /// Lock-step: waits (dispatching LCM) until frame t may render.
  void gate(int64_t t) {
    for (;;) {
      const rig::LockstepClock::Step s = lockstep_.gate(timeline_.ready(t), support::monoUs(), ctx_.stopRequested());
      switch (s.action) {
        case rig::LockstepClock::Action::kRender: return;
        case rig::LockstepClock::Action::kGiveUp: {
          const int missing = timeline_.markTimedOut(t);
          if (timed_out_logged_++ < 20)
            spdlog::warn("rig_sim: frame {}: {} command(s) up to seq {} did not arrive within {} ms", t, missing,
                         timeline_.dueSeq(t), sc_.lockstep_timeout_ms);
          return;
        }
        case rig::LockstepClock::Action::kWait:
          // A state that flipped every frame made the heartbeat (published on
          // a change) go out ~275 times a second: DEGRADED only when slow.
          heartbeat_.tick(camera_out_.progress(), camera_out_.lastSeq(),
                          s.slow ? heartbeat_t::DEGRADED : heartbeat_t::RUNNING);
          lcm_.handle(s.wait_ms);
          break;
      }
    }
  }

  /// `recv_utime`: when the endpoint received it. The arrival counts from
  /// there, not from this call: while the rig draws an observer view (~3 ms)
  /// the device would still have received the command.
  void onProjector(const projector_cmd_t& m, int64_t recv_utime) {
    if (outage_.answersOutageFrame(m.seq)) {
      ++outage_late_;
      return;
    }
    const int64_t now = support::monoUs();
    const int64_t queued = support::nowUtime() - recv_utime;
    const int64_t arrived = recv_utime > 0 && queued > 0 ? now - queued : now;
    const double loop_effective = sc_.loop == LoopMode::kLockstep ? lockstep_.effectiveFrame(m.seq)
                                                                   : realtime_.effectiveFrame(m.seq, arrived);
    // An outage's dead-man counts the silence on the simulated clock (stepLockstep).
    intake_.take(toCommand(m), outage_.enabled() ? simUs(next_frame_) : now, next_frame_, loop_effective, timeline_);
  }

  void onTemplates(const templates_t& m) {
    if (m.resume) resume_seen_ = true;
    if (anchor_.onTemplates(templatesKind(m), m.seq) == rig::TruthAnchor::Outcome::kNoArucoFrame)
      spdlog::warn("rig_sim: templates {} of frame {}: no ARUCO frame recorded just before it; truth keeps the old "
                   "anchor", m.id, m.seq);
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
    if (t > 0) shown_.measure(t - 1, scene_, timeline_, anchor_.texels(), shown_ended_);
    const double sim_t = t / sc_.camera_fps;
    const rig::FrameGeometry g = scene_.at(std::max(0.0, sim_t - sc_.hold_s));
    const rig::ShownState& st = timeline_.at(t);
    const FramePattern pattern = rig::patternAt(st, t);
    const Quad& shown = st.mode == ProjectorMode::kTrack ? st.fiducial : st.init_rect;
    // The canvas draws the same pixels as rig::makeFiducial etc., in spans
    // and clearing only what the last pattern lit (tests/common/rig/test_render_fast_paths.cpp).
    switch (pattern) {
      case FramePattern::kF:
      case FramePattern::kNotF: canvas_.fiducial(st.fiducial, *polarityOf(pattern), tracking_.surface.layout); break;
      case FramePattern::kWhite: canvas_.white(); break;
      case FramePattern::kAruco:
      case FramePattern::kArucoInv:
        canvas_.aruco(st.init_rect, tracking_.init.marker, pattern == FramePattern::kArucoInv);
        break;
      default: canvas_.black(); break;
    }
    transport::FrameInfo info{t, cam_.width, cam_.height, cam_.width, static_cast<uint32_t>(cam_.area())};
    cv::Mat out(cam_, CV_8UC1, ring_->begin(info));
    renderer_.render(g, canvas_.image(), static_cast<uint64_t>(t), out);
    const transport::SlotRef ref = ring_->commit();

    if (pattern == FramePattern::kAruco) anchor_.recordAruco(t, rig::litTexels(g, st.init_rect));

    cam_msg_.seq = t;
    cam_msg_.exposure_utime = support::nowUtime();
    realtime_.exposed(t, support::monoUs());  // the projector's delay counts from this exposure (rig/realtime_clock.h)
    cam_msg_.sim_time_us = static_cast<int64_t>(std::llround(sim_t * 1e6));
    cam_msg_.pattern = codeOf(pattern);
    cam_msg_.projector_cmd_seq = st.cmd_seq;
    support::fromQuad(shown, cam_msg_.projector_corners);
    cam_msg_.slot = ref.slot;
    cam_msg_.generation = ref.generation;
    // The device's own report first: a capture that maps exposures from it
    // (pattern_source projector_state) then rarely has to wait for it.
    lcm_.publish(ch_.sim_projector_status, rig_sim::deviceStatus(st, t, sc_.binary_per_camera));
    camera_out_.publish(cam_msg_, t);

    rig_sim::fillTruth(truth_, cam_msg_, g, st, rig::exposureTruth(g, st, anchor_.texels()), shown_ended_);
    lcm_.publish(ch_.truth, truth_);
    if (sc_.observer_every > 0 && t % sc_.observer_every == 0) observer_due_ = true;
    // Lock-step draws it on its frame (deterministic); real time when it does not make the next frame late.
    if (observer_due_ && (sc_.loop == LoopMode::kLockstep || realtime_.observerFits(t, support::monoUs()))) {
      const int64_t t0 = support::monoUs();
      publishObserver(g, st, cam_msg_);
      realtime_.observerDrawn(support::monoUs() - t0);
      observer_due_ = false;
    }
  }

  void publishObserver(const rig::FrameGeometry& g, const rig::ShownState& st, const frame_t& cam) {
    observer_.render(g, st, cam.seq, static_cast<double>(cam.sim_time_us) * 1e-6, anchor_.texels(),
                     obs_msg_.data.data());
    obs_msg_.seq = cam.seq;
    obs_msg_.exposure_utime = cam.exposure_utime;
    obs_msg_.sim_time_us = cam.sim_time_us;
    obs_msg_.projector_cmd_seq = cam.projector_cmd_seq;
    std::memcpy(obs_msg_.projector_corners, cam.projector_corners, sizeof obs_msg_.projector_corners);
    observer_out_.publish(obs_msg_, cam.seq);
  }

  void publishRun(int8_t state, int64_t frames) {
    lcm_.publish(ch_.run, rig_sim::runMessage(sc_, root_, state, frames, observer_.contentSize()));
  }

  Config root_;
  rig_sim::SimConfig sc_;
  Channels ch_;
  support::LcmUrls urls_;
  TrackingConfig tracking_;
  rig::Scene scene_;
  rig::Renderer renderer_;
  rig::PatternCanvas canvas_;  ///< the camera frame's projector image
  rig::ProjectorTimeline timeline_;
  rig::ShownAlignment shown_;                    ///< the alignment over every binary frame of the display
  std::vector<rig::ShownInterval> shown_ended_;  ///< display intervals that ended since the last exposure
  rig::LockstepClock lockstep_;
  rig::LockstepOutage outage_;
  rig::RealtimeClock realtime_;
  rig::CommandIntake intake_;
  rig::TruthAnchor anchor_;
  rig_sim::ObserverView observer_;
  support::LcmEndpoint lcm_, bulk_;
  support::Heartbeat heartbeat_;
  /// One camera frame per rendered frame t = 0, 1, ...: its counts are the
  /// heartbeat's (progress = frames rendered, last seq = the newest frame,
  /// -1 before the first).
  support::StampedPublisher<frame_t> camera_out_;
  support::StampedPublisher<frame_t> observer_out_;
  const support::ServiceContext& ctx_;
  std::optional<transport::FrameRingWriter> ring_;
  cv::Size cam_;
  frame_t cam_msg_, obs_msg_;
  truth_t truth_;
  std::set<std::string> seen_;
  int64_t next_frame_ = 0;
  int32_t victim_pid_ = 0;    ///< outage: the victim's pid from its latest heartbeat
  int64_t pacing_seq_ = -1;   ///< outage: the newest seq the victim's upstream stage answered
  bool resume_seen_ = false;  ///< outage: templates with resume = true heard since the takeover began
  int64_t outage_late_ = 0;   ///< outage: commands answering the outage's frames, dropped
  int timed_out_logged_ = 0;
  bool observer_due_ = false;  ///< an observer view is owed (real time: deferred while frames are due)
};

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) {
  using namespace stickies;
  return support::runService("rig_sim", argc, argv, [](const support::ServiceContext& ctx) {
    RigProcess rig(ctx, ctx.root);
    return rig.run();
  });
}
