#include "supervision/restart_policy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace stickies::supervision {

const char* toString(ChildState s) {
  switch (s) {
    case ChildState::kStopped: return "STOPPED";
    case ChildState::kStarting: return "STARTING";
    case ChildState::kRunning: return "RUNNING";
    case ChildState::kStopping: return "STOPPING";
    case ChildState::kBackoff: return "BACKOFF";
    case ChildState::kExited: return "EXITED";
  }
  return "?";
}

ExitDecision RestartPolicy::onExit(const ServiceSpec& child, const ChildExit& exit, double now_s, double jitter) {
  ExitDecision d;
  if (child.main) {
    d.kind = ExitDecision::Kind::kMainFinished;
    d.run_exit_code = exit.clean ? 0 : 1;
    d.why = child.name + " finished (" + exit.reason + ")";
    return d;
  }
  if (exit.exit_code == 2) {
    d.kind = ExitDecision::Kind::kStopRun;
    d.run_exit_code = 1;
    d.why = child.name + " exited with code 2 (bad command line or config): not restartable";
    return d;
  }
  if (child.restart == RestartKind::kTemporary) {
    d.kind = ExitDecision::Kind::kStopRun;
    d.run_exit_code = 1;
    d.why = child.name + " exited (" + exit.reason + "); restart: temporary";
    return d;
  }
  if (child.restart == RestartKind::kTransient && exit.clean) {
    d.kind = ExitDecision::Kind::kLeaveStopped;
    d.why = child.name + " finished (" + exit.reason + "); restart: transient, not restarted";
    return d;
  }
  failures_.push_back(now_s);
  while (!failures_.empty() && now_s - failures_.front() > p_.period_s) failures_.pop_front();
  d.failures = static_cast<int>(failures_.size());
  if (d.failures > p_.max_restarts) {
    char period[32];
    std::snprintf(period, sizeof period, "%g s", p_.period_s);
    d.kind = ExitDecision::Kind::kSafe;
    d.why = child.name + " exited (" + exit.reason + "): " + std::to_string(d.failures) + " failures in " + period +
            " exceed supervisor.max_restarts=" + std::to_string(p_.max_restarts);
    return d;
  }
  double delay = std::min(p_.backoff_initial_s * std::pow(2.0, d.failures - 1), p_.backoff_max_s);
  d.kind = ExitDecision::Kind::kRestart;
  d.delay_s = std::min(delay * std::clamp(jitter, 0.8, 1.2), p_.backoff_max_s);
  return d;
}

std::vector<size_t> restForOne(const std::vector<ServiceSpec>& specs, const std::vector<ChildState>& states,
                               size_t failed) {
  std::vector<size_t> out;
  for (size_t j = failed + 1; j < specs.size() && j < states.size(); ++j) {
    if (specs[j].main || specs[j].restart == RestartKind::kTemporary) continue;
    const ChildState s = states[j];
    if (s == ChildState::kStarting || s == ChildState::kRunning || s == ChildState::kBackoff) out.push_back(j);
  }
  return out;
}

}  // namespace stickies::supervision
