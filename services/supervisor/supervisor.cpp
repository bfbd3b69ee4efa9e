#include "supervisor.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>

#include <spdlog/spdlog.h>

#include "stickies/child_status_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/supervisor_t.hpp"
#include "support/clock.h"

namespace stickies::supervisor {

using supervision::ChildState;
using supervision::ExitDecision;

// child_status_t's states are supervision::ChildState's, number for number.
static_assert(int(ChildState::kStopped) == child_status_t::STOPPED && int(ChildState::kStarting) == child_status_t::STARTING &&
              int(ChildState::kRunning) == child_status_t::RUNNING && int(ChildState::kStopping) == child_status_t::STOPPING &&
              int(ChildState::kBackoff) == child_status_t::BACKOFF && int(ChildState::kExited) == child_status_t::EXITED);

Supervisor::Supervisor(std::vector<Child>& children, const supervision::SupervisorPolicy& policy, const Channels& ch,
                       support::LcmEndpoint& lcm, std::string host, const std::optional<ReinitSettings>& reinit,
                       bool reinit_owner)
    : c_(children), policy_(policy), restarts_(policy), ch_(ch), lcm_(lcm), host_(std::move(host)),
      rng_(std::random_device{}()), state_(supervisor_t::RUNNING), reinit_settings_(reinit) {
  for (const Child& c : c_) specs_.push_back(c.spec);
  lcm_.subscribe<heartbeat_t>(ch_.heartbeat, [this](const heartbeat_t& m, int64_t) { onHeartbeat(m); });
  lcm_.subscribe<supervisor_request_t>(ch_.supervisor_request,
                                       [this](const supervisor_request_t& m, int64_t) { onUserRequest(m); });
  if (policy_.resume) keeper_.emplace(lcm_, ch_);
  if (!policy_.standby.empty()) {
    std::vector<std::vector<std::string>> argvs;
    for (const Child& c : c_) argvs.push_back(c.proc.argv());
    spares_.emplace(specs_, std::move(argvs), supervision::StandbyPolicy(policy_, policy_.standby));
    if (spares_->any()) {
      std::string names;
      for (const Child& c : c_)
        if (std::find(policy_.standby.begin(), policy_.standby.end(), c.spec.name) != policy_.standby.end())
          names += (names.empty() ? "" : ", ") + c.spec.name;
      spdlog::info("supervisor: warm standby for {}", names);
    } else {
      spares_.reset();
    }
  }
  if (policy_.hang_watch) {
    std::vector<std::string> names;
    for (const Child& c : c_) names.push_back(c.spec.name);
    hang_watch_.emplace(HangWatchSettings{policy_.hang, policy_.capture_reads_sim_camera, policy_.frames_on_control}, names, lcm_, ch_);
    if (hang_watch_->watched() > 0)
      spdlog::info("supervisor: {} stages watched for hangs ({} inputs unanswered for {:.0f} ms, then /proc)",
                   hang_watch_->watched(), policy_.hang.hang_inputs, 1e3 * policy_.hang.hang_after_s);
  }
  if (reinit) {
    // Called from inside an LCM handler: SAFE waits for the loop (enterSafe handles LCM itself).
    reinit_.emplace(*reinit, lcm_, ch_, [this](const std::string& why) { reinit_failed_ = why; }, reinit_owner);
  }
  if (reinit && reinit_owner) {
    spdlog::info("supervisor: owns re-initialisation after loss (lost after {} untracked frames, attempts of {} s, "
                 "FAILED after {} s)", reinit->machine.lost_after_frames, reinit->machine.attempt_timeout_s,
                 reinit->machine.fail_after_s);
  }
  // One subscription (one decode per message) for both readers of these channels.
  if (keeper_ || reinit_) {
    lcm_.subscribe<fiducial_t>(ch_.fiducial, [this](const fiducial_t& m, int64_t) {
      if (keeper_) keeper_->onFiducial(m);
      if (reinit_) reinit_->onFiducial(m);
    });
    lcm_.subscribe<templates_t>(ch_.templates, [this](const templates_t& m, int64_t) {
      if (keeper_) keeper_->onTemplates(m);
      if (reinit_) reinit_->onTemplates(m);
    });
  }
}

bool Supervisor::startAll() {
  for (size_t i = 0; i < c_.size(); ++i)
    if (!startChild(i)) {
      rc_ = 1;
      reason_ = c_[i].spec.name + " could not be started";
      return false;
    }
  return true;
}

int Supervisor::run(const std::atomic<bool>& stop) {
  if (std::none_of(c_.begin(), c_.end(), [](const Child& c) { return c.spec.main; }))
    spdlog::info("supervisor: no main service on this host: running until SIGINT / SIGTERM");
  while (!stop.load() && !done_) {
    lcm_.handle(10);
    for (int k = 0; k < 200 && lcm_.handle(0) > 0; ++k) {
    }
    if (!reinit_failed_.empty()) enterSafe(reinit_failed_);
    if (clock_) clock_->tick();
    if (failover_ && !done_) failoverStep();
    step();
    if (changed_ || now() - last_status_ >= 0.5) publishStatus();
  }
  if (stop.load() && !done_) reason_ = "stop requested (signal)";
  if (safe_) return 3;
  return rc_;
}

void Supervisor::stopAll() {
  state_ = supervisor_t::STOPPING;
  changed_ = true;
  publishStatus();
  if (spares_) spares_->stopAll(1.0);  // a waiting spare exits at once on SIGTERM
  for (size_t i = c_.size(); i-- > 0;) {
    Child& c = c_[i];
    if (!c.proc.running()) {
      if (c.state == ChildState::kBackoff) setState(i, ChildState::kStopped);
      continue;
    }
    const double t0 = now();
    c.proc.stop(c.spec.shutdown_timeout_s);
    const bool killed = now() - t0 >= c.spec.shutdown_timeout_s;
    if (killed)
      spdlog::warn("supervisor: {} ignored SIGTERM for {:.1f} s: SIGKILLed", c.spec.name, c.spec.shutdown_timeout_s);
    else if (!c.proc.exitedCleanly() && !c.spec.main)
      spdlog::warn("supervisor: {} stopped ({})", c.spec.name, c.proc.exitReason());
    c.last_exit = killed ? "SIGKILL after shutdown timeout" : c.proc.exitReason();
    setState(i, ChildState::kStopped);
    publishStatus();
  }
  publishStatus();
}

bool Supervisor::startChild(size_t i) {
  Child& c = c_[i];
  std::string err;
  c.from_spare = c.restarts > 0 && spares_ && spares_->promote(i, c.proc);
  if (!c.from_spare) {
    c.proc.setAffinity(c.spec.cpus);
    if (!c.proc.start(&err)) {
      spdlog::error("supervisor: {}", err);
      c.last_exit = "cannot start: " + err;
      setState(i, ChildState::kExited);
      return false;
    }
  }
  c.liveness.start(now());
  c.start_utime = support::nowUtime();
  if (hang_watch_) hang_watch_->reset(c.spec.name);
  c.restart_after_stop = false;
  setState(i, ChildState::kStarting);
  return true;
}

void Supervisor::onHeartbeat(const heartbeat_t& m) {
  const double t = now();
  for (size_t i = 0; i < c_.size(); ++i) {
    Child& c = c_[i];
    if (c.spec.name != m.service || !c.proc.running() || m.pid != c.proc.pid()) continue;
    if (!c.liveness.heard()) {
      // A restarted child is listening once it sends its first heartbeat:
      // hand it what it needs to resume (templates and the last poses).
      if (c.restarts > 0 && keeper_) keeper_->republish();
      // Exec to the event loop (its first heartbeat is sent from there): how
      // long a restarted stage is away (docs/startup.md; scripts/startup-times).
      spdlog::info("supervisor: {} listening {:.1f} ms after {} (start {})", c.spec.name,
                   1e3 * (t - c.liveness.startedAt()), c.from_spare ? "promotion" : "exec", c.restarts);
    }
    if (c.liveness.onHeartbeat(t, m.progress) && i + 1 < c_.size() && c_[i + 1].spec.upstream == c.spec.name)
      c_[i + 1].liveness.onUpstreamMoved(t);
    c.last_hb_utime = support::nowUtime();
  }
}

void Supervisor::onUserRequest(const supervisor_request_t& m) {
  if (!m.host.empty() && m.host != host_) return;
  if (m.action < supervisor_request_t::ACTION_START || m.action > supervisor_request_t::ACTION_RESTART) {
    spdlog::warn("supervisor: request {} from {}: unknown action {}", m.request_id, m.source, int(m.action));
    return;
  }
  const auto it = std::find_if(c_.begin(), c_.end(), [&](const Child& c) { return c.spec.name == m.service; });
  if (it == c_.end()) {
    if (!m.host.empty()) spdlog::warn("supervisor: {} asks for '{}': no such service here", m.source, m.service);
    return;  // with no host named, another host's supervisor may run it
  }
  // The requester sends a few copies (UDP): act on each request once.
  auto [last, fresh] = last_request_.try_emplace(m.source, m.request_id);
  if (!fresh && last->second == m.request_id) return;
  last->second = m.request_id;
  const size_t i = static_cast<size_t>(it - c_.begin());
  Child& c = *it;
  const auto action = static_cast<supervision::UserAction>(m.action);
  const supervision::UserDecision d = supervision::decideUserRequest(c.spec, c.state, action);
  spdlog::info("supervisor: {} asks to {} {}: {}", m.source, supervision::toString(action), c.spec.name, d.why);
  const double t = now();
  switch (d.kind) {
    case supervision::UserDecision::Kind::kNothing: break;
    case supervision::UserDecision::Kind::kStartNow:
      c.restart_at = t;
      setState(i, ChildState::kBackoff);  // started by step() at once, counted as a restart (resume applies)
      break;
    case supervision::UserDecision::Kind::kStop:
    case supervision::UserDecision::Kind::kStopThenStart: {
      const bool again = d.kind == supervision::UserDecision::Kind::kStopThenStart;
      c.restart_at = t;
      stopChild(i, again, (again ? "restarted by " : "stopped by ") + m.source, t);
      break;
    }
  }
  changed_ = true;
}

void Supervisor::sampleCpu(size_t i, double t) {
  Child& c = c_[i];
  if (!c.liveness.cpuSampleDue(t)) return;
  const ProcStat ps = readProcStat(c.proc.pid());
  c.liveness.onCpuSample(t, ps.cpu_ticks, ps.state == 'T' || ps.state == 't');
}

void Supervisor::step() {
  const double t = now();
  for (size_t i = 0; i < c_.size() && !done_; ++i) {
    Child& c = c_[i];
    switch (c.state) {
      case ChildState::kStarting:
      case ChildState::kRunning: {
        if (c.proc.poll()) {
          onExit(i, {c.proc.exitedCleanly(), c.proc.exitCode(), c.proc.exitReason()});
          break;
        }
        if (c.state == ChildState::kStarting && (c.liveness.heard() || t - c.liveness.startedAt() >= c.spec.startup_grace_s))
          setState(i, ChildState::kRunning);
        sampleCpu(i, t);
        // The previous child is the upstream only when it precedes this one in the config (same host).
        const bool upstream_running = i > 0 && c.spec.upstream == c_[i - 1].spec.name && c_[i - 1].proc.running() &&
                                      c_[i - 1].state == ChildState::kRunning;
        std::string why = c.liveness.hung(t, upstream_running, i > 0 ? c_[i - 1].spec.name : "");
        // Frame rate, once it listens (before that it is still loading).
        if (why.empty() && hang_watch_ && c.liveness.heard()) why = hang_watch_->check(c.spec.name, c.proc.pid());
        if (!why.empty()) {
          spdlog::error("supervisor: {} (pid {}) {}: SIGKILL", c.spec.name, c.proc.pid(), why);
          c.proc.kill();
          onExit(i, {false, -1, why + " (killed)"});
        }
        break;
      }
      case ChildState::kStopping:
        if (c.proc.poll() || t >= c.stop_deadline) {
          if (c.proc.running()) {
            spdlog::warn("supervisor: {} ignored SIGTERM for {:.1f} s: SIGKILL", c.spec.name, c.spec.shutdown_timeout_s);
            c.proc.kill();
          }
          setState(i, c.restart_after_stop ? ChildState::kBackoff : ChildState::kStopped);
        }
        break;
      case ChildState::kBackoff:
        if (t >= c.restart_at) {
          ++c.restarts;
          if (!startChild(i)) {
            rc_ = 1;
            reason_ = c.spec.name + " could not be restarted";
            done_ = true;
          } else {
            spdlog::info("supervisor: {} {} (pid {}, restart {})", c.from_spare ? "promoted the spare of" : "restarted",
                         c.spec.name, c.proc.pid(), c.restarts);
          }
        }
        break;
      default:
        break;
    }
  }
  if (spares_ && !done_) spares_->step(t, anyChildStarting());
}

bool Supervisor::anyChildStarting() const {
  return std::any_of(c_.begin(), c_.end(), [](const Child& c) {
    return c.state == ChildState::kStarting || c.state == ChildState::kBackoff ||
           (c.state == ChildState::kStopping && c.restart_after_stop);
  });
}

void Supervisor::stopRun(int rc, const std::string& why) {
  spdlog::error("supervisor: {}: stopping the run", why);
  rc_ = rc;
  reason_ = why;
  done_ = true;
}

void Supervisor::onExit(size_t i, const supervision::ChildExit& exit) {
  Child& c = c_[i];
  c.last_exit = exit.reason;
  setState(i, ChildState::kExited);
  const ExitDecision d =
      restarts_.onExit(c.spec, exit, now(), std::uniform_real_distribution<double>(0.8, 1.2)(rng_));
  switch (d.kind) {
    case ExitDecision::Kind::kMainFinished:
      main_done_ = true;
      done_ = true;
      spdlog::info("supervisor: {}", d.why);
      if (d.run_exit_code) rc_ = d.run_exit_code;
      reason_ = d.why;
      return;
    case ExitDecision::Kind::kStopRun: return stopRun(d.run_exit_code, d.why);
    case ExitDecision::Kind::kLeaveStopped: spdlog::info("supervisor: {}", d.why); return;
    case ExitDecision::Kind::kSafe: return enterSafe(d.why);
    case ExitDecision::Kind::kRestart: return restartLater(i, d, exit.reason);
  }
}

void Supervisor::stopChild(size_t i, bool restart_after, const std::string& why, double t) {
  Child& c = c_[i];
  c.restart_after_stop = restart_after;
  if (!c.proc.running()) {
    setState(i, restart_after ? ChildState::kBackoff : ChildState::kStopped);
    return;
  }
  c.last_exit = why;
  if (c.state != ChildState::kStopping) {  // SIGTERM once; the first shutdown deadline stands
    c.proc.signalGroup(SIGTERM);
    c.stop_deadline = t + c.spec.shutdown_timeout_s;
  }
  setState(i, ChildState::kStopping);
}

void Supervisor::restartLater(size_t i, const ExitDecision& d, const std::string& reason) {
  Child& c = c_[i];
  const double t = now();
  // A waiting spare needs no backoff for a single failure (standby_policy.h).
  const bool spare = spares_ && spares_->hasSpare(i);
  c.restart_at = t + (spare ? supervision::StandbyPolicy::promotionDelay(d) : d.delay_s);
  setState(i, ChildState::kBackoff);
  std::string also;
  if (policy_.rest_for_one) {
    std::vector<ChildState> states;
    for (const Child& o : c_) states.push_back(o.state);
    for (size_t j : supervision::restForOne(specs_, states, i)) {
      Child& o = c_[j];
      also += (also.empty() ? "" : ", ") + o.spec.name;
      o.restart_at = c.restart_at;
      stopChild(j, true, "stopped (rest_for_one after " + c.spec.name + ")", t);
    }
  }
  spdlog::warn("supervisor: {} exited ({}): {} in {:.0f} ms (failure {} of {} allowed in {} s){}", c.spec.name,
               reason, spare ? "spare promoted" : "restart", (c.restart_at - t) * 1e3, d.failures, policy_.max_restarts, policy_.period_s,
               also.empty() ? "" : "; rest_for_one: also " + also);
}

void Supervisor::enterSafe(const std::string& why) {
  if (safe_) return;
  safe_ = true;
  done_ = true;
  rc_ = 3;
  reason_ = why;
  state_ = supervisor_t::SAFE;
  mode_t m{};
  m.utime = support::nowUtime();
  m.request_id = ++mode_request_;
  m.source = "supervisor";
  m.mode = mode_t::MODE_BLANK;
  for (int k = 0; k < 3; ++k) lcm_.publish(ch_.mode, m);  // UDP: a few copies; the projector blanks idempotently
  changed_ = true;
  publishStatus();
  spdlog::error("supervisor: SAFE: {}; projector blank requested on {}; stopping everything", why, ch_.mode);
  // Let the projector (stopped first, it is last in `services:`) act on it.
  const double t0 = now();
  while (now() - t0 < 0.1) lcm_.handle(10);
}

void Supervisor::setState(size_t i, ChildState s) {
  Child& c = c_[i];
  if (c.state == s) return;
  c.state = s;
  changed_ = true;
  const int pid = c.proc.running() ? c.proc.pid() : 0;
  spdlog::info("supervisor: {:<17} {:<8} pid {:<7} restarts {}{}", c.spec.name, supervision::toString(s), pid,
               c.restarts, c.last_exit.empty() ? "" : "  last exit: " + c.last_exit);
}

void Supervisor::enableFailover() {
  if (!reinit_settings_) return;
  const ReinitSettings& r = *reinit_settings_;
  failover_.emplace(r.failover, host_, r.owner, r.loop_hosts);
  lcm_.subscribe<supervisor_t>(ch_.supervisor, [this](const supervisor_t& m, int64_t) {
    if (m.host == host_) return;
    if (failover_) failover_->onStatus(m.host, now(), m.reinit_owner);
    // A taker's requests, sent while a split kept them from this host: later ones of ours must be newer.
    if (reinit_ && m.reinit_request_id >= 0) reinit_->observeRequestId(m.reinit_request_id);
  });
  spdlog::info("supervisor: failover: re-initialisation owner host {}; owner silent for {} s -> {}; "
               "the owner goes SAFE after {} s without a loop host{}", r.owner.empty() ? "(none)" : r.owner,
               formatNumber(r.failover.owner_lost_after_s), supervision::toString(r.failover.on_owner_lost),
               formatNumber(r.failover.host_lost_safe_after_s),
               r.failover.host_lost_safe_after_s > 0 ? "" : " (0: never)");
}

void Supervisor::failoverStep() {
  using Kind = supervision::FailoverAction::Kind;
  const supervision::FailoverAction a = failover_->step(now());
  switch (a.kind) {
    case Kind::kNone: return;
    case Kind::kTakeOver:
      taken_over_ = a.why;
      spdlog::warn("supervisor: takes over re-initialisation: {} (supervisor.reinit.on_owner_lost: takeover)", a.why);
      reinit_->takeOver(a.why);
      break;
    case Kind::kHandBack:
      taken_over_.clear();
      spdlog::info("supervisor: hands re-initialisation back: {}", a.why);
      reinit_->handBack();
      break;
    case Kind::kSafe: return enterSafe(a.why);
  }
  changed_ = true;
}

void Supervisor::publishStatus() {
  supervisor_t m{};
  m.utime = support::nowUtime();
  m.host = host_;
  m.pid = static_cast<int32_t>(getpid());
  m.state = state_;
  m.reason = state_ == supervisor_t::RUNNING ? "" : reason_;
  m.reinit_owner = reinit_ && reinit_->active();
  m.reinit_attempt = 0;
  m.reinit_request_id = m.reinit_losses = m.reinit_recoveries = m.reinit_ignored = -1;
  // The last request id even after a hand-back: the owner's next ones must come after it.
  if (reinit_) m.reinit_request_id = reinit_->machine().requestId();
  if (m.reinit_owner) {
    const auto& r = reinit_->machine();
    m.reinit_state = std::string(supervision::toString(r.state()));
    m.reinit_attempt = r.attempt();
    m.reinit_losses = r.losses();
    m.reinit_recoveries = r.recoveries();
    m.reinit_ignored = r.ignoredReplies();
    m.reinit_reason = r.reason();
    if (!taken_over_.empty() && r.reason().rfind("taken over", 0) != 0) m.reinit_reason = "taken over (" + taken_over_ + "); " + r.reason();
    if (m.reinit_state != last_reinit_state_) changed_ = true;
    last_reinit_state_ = m.reinit_state;
  }
  for (const Child& c : c_) {
    child_status_t s{};
    s.name = c.spec.name;
    s.pid = c.proc.running() ? c.proc.pid() : 0;
    s.state = static_cast<int8_t>(c.state);
    s.restarts = c.restarts;
    s.last_exit = c.last_exit;
    s.last_heartbeat_utime = c.liveness.heard() ? c.last_hb_utime : 0;
    s.progress = c.liveness.progress();
    s.start_utime = c.proc.running() ? c.start_utime : 0;
    m.children.push_back(s);
  }
  m.num_children = static_cast<int32_t>(m.children.size());
  lcm_.publish(ch_.supervisor, m);
  last_status_ = now();
  changed_ = false;
}

}  // namespace stickies::supervisor
