#include "reinit_driver.h"

#include <algorithm>
#include <cstdio>

#include <spdlog/spdlog.h>

#include "stickies/tracking_status_t.hpp"
#include "support/clock.h"
#include "support/convert.h"
#include "support/projector_geometry.h"

namespace stickies::supervisor {

ReinitSettings parseReinitSettings(const Config& root) {
  ReinitSettings s;
  const Config r = root.sectionOr("supervisor").sectionOr("reinit");
  r.rejectUnknown({"enabled", "owner", "lost_after_frames", "attempt_timeout_s", "fail_after_s", "startup_fail_after_s",
                   "camera_fps", "stall_frames", "reacquire", "on_owner_lost", "owner_lost_after_s"});
  s.enabled = r.get<bool>("enabled", s.enabled);
  s.owner = r.get<std::string>("owner", s.owner);
  const Config rig = root.sectionOr("rig");
  const Config& from = r.has("camera_fps") ? r : rig;  // the loop clock: the rig's camera rate unless set here
  s.camera_fps = from.get<double>("camera_fps", s.camera_fps);
  if (!(s.camera_fps > 0 && s.camera_fps <= 5000)) throw ConfigError(from.where("camera_fps") + ": must be in (0, 5000]");
  auto& m = s.machine;
  m.lost_after_frames = r.get<int>("lost_after_frames", m.lost_after_frames);
  if (m.lost_after_frames < 1) throw ConfigError(r.where("lost_after_frames") + ": must be >= 1");
  m.stall_frames = r.get<int>("stall_frames", m.stall_frames);
  if (m.stall_frames < 1) throw ConfigError(r.where("stall_frames") + ": must be >= 1");
  m.attempt_timeout_s = r.get<double>("attempt_timeout_s", m.attempt_timeout_s);
  if (!(m.attempt_timeout_s > 0)) throw ConfigError(r.where("attempt_timeout_s") + ": must be > 0");
  m.fail_after_s = r.get<double>("fail_after_s", m.fail_after_s);
  if (!(m.fail_after_s >= 0)) throw ConfigError(r.where("fail_after_s") + ": must be >= 0 (0 = never)");
  m.reacquire = r.get<bool>("reacquire", m.reacquire);
  m.startup_fail_after_s = r.get<double>("startup_fail_after_s", m.startup_fail_after_s);
  if (!(m.startup_fail_after_s >= 0)) throw ConfigError(r.where("startup_fail_after_s") + ": must be >= 0 (0 = never)");
  const std::string lost = r.get<std::string>("on_owner_lost", std::string(supervision::toString(s.failover.on_owner_lost)));
  if (lost == "safe") s.failover.on_owner_lost = supervision::OnOwnerLost::kSafe;
  else if (lost == "takeover") s.failover.on_owner_lost = supervision::OnOwnerLost::kTakeover;
  else throw ConfigError(r.where("on_owner_lost") + ": must be safe or takeover, not '" + lost + "'");
  s.failover.owner_lost_after_s = r.get<double>("owner_lost_after_s", s.failover.owner_lost_after_s);
  if (!(s.failover.owner_lost_after_s > 0)) throw ConfigError(r.where("owner_lost_after_s") + ": must be > 0");
  s.failover.host_lost_safe_after_s = m.fail_after_s;
  for (const Config& svc : root.has("services") ? root.list("services") : std::vector<Config>{}) {
    const std::string host = svc.get<std::string>("host", "");
    if (!host.empty() && std::find(s.loop_hosts.begin(), s.loop_hosts.end(), host) == s.loop_hosts.end())
      s.loop_hosts.push_back(host);
  }
  const support::ProjectorGeometry g = support::parseProjectorGeometry(root);
  m.rect = g.init_rect;
  m.projector_width = g.width_px;
  m.projector_height = g.height_px;
  return s;
}

ReinitDriver::ReinitDriver(const ReinitSettings& s, support::LcmEndpoint& lcm, const Channels& ch, OnFailed on_failed,
                           bool active)
    : s_(s), lcm_(lcm), ch_(ch), on_failed_(std::move(on_failed)), machine_(s.machine, support::nowUtime() * 1000),
      active_(active) {
  lcm_.subscribe<mode_t>(ch_.mode_request, [this](const mode_t& m, int64_t) {
    if (!active_) return;  // the owner answers
    if (m.mode != mode_t::MODE_INIT) {
      spdlog::warn("supervisor: mode request {} from '{}' ignored (only MODE_INIT can be requested)", m.mode, m.source);
      return;
    }
    spdlog::info("supervisor: re-initialisation requested by '{}'", m.source);
    act(machine_.onUserRequest(last_time_s_, m.source.empty() ? "user" : m.source));
    logChange();
  });
  // A tracker that says LOST for its templates (the surface tracker after a
  // wrong lock answers untracked until new templates): a loss at the next
  // fiducial answer, not after lost_after_frames of them.
  lcm_.subscribe<tracking_status_t>(ch_.tracking_status, [this](const tracking_status_t& m, int64_t) {
    if (m.state == tracking_status_t::STATE_LOST && m.templates_id >= 0) lost_templates_id_ = m.templates_id;
  });
  // Every supervisor's requests (its own too): ours must be newer to be heard (ReinitMachine::observeRequestId).
  lcm_.subscribe<mode_t>(ch_.mode, [this](const mode_t& m, int64_t) {
    if (m.mode == mode_t::MODE_INIT) observeRequestId(m.request_id);
  });
}

void ReinitDriver::observeRequestId(int64_t id) {
  highest_request_seen_ = std::max(highest_request_seen_, id);
  machine_.observeRequestId(id);
}

void ReinitDriver::takeOver(const std::string& why) {
  machine_ = supervision::ReinitMachine(s_.machine, support::nowUtime() * 1000);
  machine_.observeRequestId(highest_request_seen_);
  logged_state_ = supervision::ReinitState::kInit;
  logged_attempt_ = 0;
  active_ = true;
  act(machine_.onTakeover(last_time_s_, "taken over (" + why + ")"));
  logChange();
}

void ReinitDriver::onTemplates(const templates_t& m) {
  if (!active_) return;
  const int64_t before = machine_.ignoredReplies();
  act(machine_.onTemplates(m.id, m.request_id));
  if (machine_.ignoredReplies() != before)
    spdlog::info("supervisor: templates {} answer request {}, not the current one ({}): ignored", m.id, m.request_id,
                 machine_.requestId());
  logChange();
}

void ReinitDriver::onFiducial(const fiducial_t& f) {
  using Kind = supervision::FrameReport::Kind;
  supervision::FrameReport r;
  r.seq = f.seq;
  r.time_s = static_cast<double>(f.seq) / s_.camera_fps;
  last_time_s_ = r.time_s;
  if (!active_) return;
  switch (f.status) {
    case fiducial_t::STATUS_TRACKED: r.kind = Kind::kTracked; break;
    case fiducial_t::STATUS_FAILED:
    case fiducial_t::STATUS_NO_SURFACE: r.kind = Kind::kUntracked; break;
    default: r.kind = Kind::kNeutral; break;  // skipped (not a fiducial frame), dropped by the transport
  }
  r.detector_lost = f.tracking_state == fiducial_t::TRACKING_LOST ||
                    (lost_templates_id_ >= 0 && f.templates_id == lost_templates_id_);
  r.suspect = f.tracking_state != fiducial_t::TRACKING_OK;
  r.templates_id = f.templates_id;
  r.projector_corners = support::toQuad(f.projector_corners);
  act(machine_.onFrame(r));
  logChange();
  // Once per tracking phase: the loop runs closed from here (scripts/multihost's failover waits for it).
  if (!first_tracked_logged_ && machine_.state() == supervision::ReinitState::kTracking && r.kind == Kind::kTracked &&
      r.templates_id == machine_.templatesId()) {
    first_tracked_logged_ = true;
    spdlog::info("supervisor: first tracked frame {} with templates {}", r.seq, r.templates_id);
  }
}

void ReinitDriver::act(const supervision::ReinitAction& a) {
  using Kind = supervision::ReinitAction::Kind;
  if (a.kind == Kind::kRequestInit) {
    mode_t m{};
    m.utime = support::nowUtime();
    m.request_id = a.request_id;
    m.source = "supervisor";
    m.mode = mode_t::MODE_INIT;
    m.reacquire = a.reacquire;
    support::fromQuad(a.rect, m.rect);
    lcm_.publish(ch_.mode, m);
    spdlog::info("supervisor: re-init attempt {} (request {}): {}init frames at ({:.0f}, {:.0f})-({:.0f}, {:.0f}){}{}",
                 machine_.attempt(), a.request_id, a.reacquire ? "re-acquisition, else " : "", a.rect[0].x(),
                 a.rect[0].y(), a.rect[2].x(), a.rect[2].y(), a.why.empty() ? "" : " after ", a.why);
  } else if (a.kind == Kind::kFailed) {
    spdlog::error("supervisor: re-init FAILED: {}", a.why);
    if (on_failed_) on_failed_(a.why);
  }
}

void ReinitDriver::logChange() {
  const auto st = machine_.state();
  if (st == logged_state_ && machine_.attempt() == logged_attempt_) return;
  if (st != supervision::ReinitState::kTracking) first_tracked_logged_ = false;
  if (st == supervision::ReinitState::kTracking && logged_state_ != st)
    spdlog::info("supervisor: tracking (templates {}){}", machine_.templatesId(),
                 machine_.attempt() > 0 ? " after " + std::to_string(machine_.attempt()) + " attempt(s)" : "");
  logged_state_ = st;
  logged_attempt_ = machine_.attempt();
}

std::string ReinitDriver::summary() const {
  char b[160];
  std::snprintf(b, sizeof b, "%s attempt %d, %lld losses, %lld recoveries, %lld late replies ignored",
                std::string(supervision::toString(machine_.state())).c_str(), machine_.attempt(),
                static_cast<long long>(machine_.losses()), static_cast<long long>(machine_.recoveries()),
                static_cast<long long>(machine_.ignoredReplies()));
  return b;
}

}  // namespace stickies::supervisor
