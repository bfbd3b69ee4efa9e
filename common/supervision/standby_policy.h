#pragma once
// Warm standby: the supervisor keeps a spare process of some services, started
// ahead and waiting (services/support/standby.h), and promotes it when the
// active one fails, so that a failure costs no exec and no library loading
// (docs/supervision.md, "Warm standby").
//
//   a service's restart is due (BACKOFF, restart_at reached):
//     its spare is alive              -> promote it (the spare's pid becomes the child's)
//     no spare                        -> start a process as today (cold)
//   the first failure in period_s     -> restart_at = now (a spare needs no backoff:
//                                        the backoff spaces crash loops, and one
//                                        failure is not a loop); later failures keep
//                                        RestartPolicy's delay
//   a new spare is started            -> when the service has none, standby is still on
//                                        for it, no child is STARTING (a spare loading
//                                        150 libraries would slow the takeover it is
//                                        meant for on two cores) and the spare's
//                                        respawn delay has passed
//   a spare exits before promotion    -> exit code 2 (bad command line / config): standby off
//                                        for that service, at once;
//                                        else a spare failure: more than max_restarts of them
//                                        in period_s -> standby off for that service (it
//                                        restarts cold, the run goes on); otherwise the next
//                                        spare after backoff_initial_s * 2^(n-1), capped at
//                                        backoff_max_s
//   a promotion counts as a restart of the service: RestartPolicy's intensity (SAFE after
//   max_restarts failures in period_s) is the same with or without standby.
//
// Time is seconds on any monotonic clock; nothing here reads a clock or
// touches a process.
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "supervision/restart_policy.h"
#include "supervision/supervisor_config.h"

namespace stickies::supervision {

/// The five pipeline services, the ones `supervisor.standby: true` keeps spares of.
const std::vector<std::string>& pipelineServices();

/// Why a service has no spare now, or that it should start one.
struct SpareDecision {
  bool start = false;  ///< start a spare now
  std::string why;     ///< when not: "standby off", "a child is starting", "respawn in N ms", ...
};

class StandbyPolicy {
 public:
  /// `services`: the names with standby on (validated against the config's services).
  StandbyPolicy(const SupervisorPolicy& p, std::vector<std::string> services);

  bool enabled(const std::string& service) const;
  /// Should a spare of `service` be started now? `has_spare`: one is alive;
  /// `any_child_starting`: some child of this supervisor is STARTING.
  SpareDecision shouldStart(const std::string& service, bool has_spare, bool any_child_starting, double now_s) const;
  /// A spare of `service` exited before it was promoted. Returns the log line
  /// (standby turned off, or when the next spare comes).
  std::string onSpareExit(const std::string& service, const ChildExit& exit, double now_s);
  /// The delay of a restart that promotes a spare: 0 for the first failure
  /// in the period (d.failures == 1), else the policy's backoff (d.delay_s).
  static double promotionDelay(const ExitDecision& d);

 private:
  struct PerService {
    bool enabled = true;
    std::deque<double> failures;  ///< spare exits within period_s
    double respawn_at = 0;
  };
  SupervisorPolicy p_;
  std::map<std::string, PerService> s_;
};

}  // namespace stickies::supervision
