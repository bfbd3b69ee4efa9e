#include "supervision/standby_policy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace stickies::supervision {

const std::vector<std::string>& pipelineServices() {
  static const std::vector<std::string> names = {"capture", "surface_tracker", "fiducial_tracker", "controller",
                                                  "projector"};
  return names;
}

StandbyPolicy::StandbyPolicy(const SupervisorPolicy& p, std::vector<std::string> services) : p_(p) {
  for (std::string& n : services) s_[std::move(n)];
}

bool StandbyPolicy::enabled(const std::string& service) const {
  const auto it = s_.find(service);
  return it != s_.end() && it->second.enabled;
}

SpareDecision StandbyPolicy::shouldStart(const std::string& service, bool has_spare, bool any_child_starting,
                                         double now_s) const {
  const auto it = s_.find(service);
  if (it == s_.end() || !it->second.enabled) return {false, "standby off"};
  if (has_spare) return {false, "has a spare"};
  if (any_child_starting) return {false, "a child is starting"};
  if (now_s < it->second.respawn_at) {
    char b[48];
    std::snprintf(b, sizeof b, "respawn in %.0f ms", 1e3 * (it->second.respawn_at - now_s));
    return {false, b};
  }
  return {true, "no spare"};
}

std::string StandbyPolicy::onSpareExit(const std::string& service, const ChildExit& exit, double now_s) {
  const auto it = s_.find(service);
  if (it == s_.end() || !it->second.enabled) return service + ": spare exited (" + exit.reason + "); standby off";
  PerService& s = it->second;
  if (exit.exit_code == 2) {
    s.enabled = false;
    return service + ": spare exited with code 2 (bad command line or config): standby off for it, restarts are cold";
  }
  s.failures.push_back(now_s);
  while (!s.failures.empty() && now_s - s.failures.front() > p_.period_s) s.failures.pop_front();
  const int n = static_cast<int>(s.failures.size());
  char period[32];
  std::snprintf(period, sizeof period, "%g s", p_.period_s);
  if (n > p_.max_restarts) {
    s.enabled = false;
    return service + ": spare exited (" + exit.reason + "): " + std::to_string(n) + " spare failures in " + period +
           " exceed supervisor.max_restarts=" + std::to_string(p_.max_restarts) + ": standby off for it";
  }
  const double delay = std::min(p_.backoff_initial_s * std::pow(2.0, n - 1), p_.backoff_max_s);
  s.respawn_at = now_s + delay;
  char b[64];
  std::snprintf(b, sizeof b, "next spare in %.0f ms", 1e3 * delay);
  return service + ": spare exited (" + exit.reason + "), spare failure " + std::to_string(n) + " in " + period + "; " + b;
}

double StandbyPolicy::promotionDelay(const ExitDecision& d) { return d.failures <= 1 ? 0.0 : d.delay_s; }

}  // namespace stickies::supervision
