#pragma once
// The warm spares of the services with supervisor.standby: one waiting
// process per service (started with `--standby`, SIGUSR1 blocked across
// exec; services/support/standby.h), started and reaped here. What to do
// when is common/supervision/standby_policy.h's; this class only runs the
// processes.
#include <optional>
#include <string>
#include <vector>

#include "child_process.h"
#include "supervision/standby_policy.h"

namespace stickies::supervisor {

class SparePool {
 public:
  /// `specs` and `argvs`: the supervisor's children and their full command
  /// lines, in order; spares are kept for those `policy` has standby on for,
  /// started with the same command line plus `--standby`.
  SparePool(const std::vector<supervision::ServiceSpec>& specs, std::vector<std::vector<std::string>> argvs,
            supervision::StandbyPolicy policy);

  /// Reaps spares that exited (the policy decides what follows) and starts
  /// the spares that are due. `any_child_starting`: a child of the
  /// supervisor is STARTING (spares wait, so as not to slow its start).
  void step(double now_s, bool any_child_starting);
  /// Child i's spare, if one is alive: SIGUSR1 sent, the process moved into
  /// `into` (which keeps its own argv for cold restarts). False: no spare.
  bool promote(size_t i, ChildProcess& into);
  /// SIGTERM to every spare, then SIGKILL after `timeout_s`.
  void stopAll(double timeout_s);

  bool hasSpare(size_t i) const { return i < spares_.size() && spares_[i] && spares_[i]->running(); }
  int sparePid(size_t i) const { return hasSpare(i) ? spares_[i]->pid() : 0; }
  bool any() const { return any_; }

 private:
  std::vector<supervision::ServiceSpec> specs_;
  std::vector<std::vector<std::string>> argvs_;
  supervision::StandbyPolicy policy_;
  std::vector<std::optional<ChildProcess>> spares_;  ///< index = child index; nullopt = none
  bool any_ = false;
};

}  // namespace stickies::supervisor
