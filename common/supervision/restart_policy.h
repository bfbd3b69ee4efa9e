#pragma once
// What the supervisor does when a child exits (docs/loop.md, "Supervision").
//
//   the main service ended               -> the run ends (exit 1 if it failed)
//   exit code 2 (bad command line/config) -> the run stops: a restart cannot help
//   restart: temporary                    -> the run stops
//   restart: transient and a clean exit   -> left stopped
//   otherwise, a failure:
//     n = failures in the last period_s (this one included)
//     n > max_restarts                    -> SAFE (projector blanked, everything stopped)
//     else restart after min(backoff_initial_s * 2^(n-1), backoff_max_s) * jitter,
//          jitter in [0.8, 1.2] (so that children failing together do not
//          restart in lock-step), capped again at backoff_max_s;
//          rest_for_one: the children after it that are starting, running
//          or waiting are stopped and restarted at the same time (they
//          depend on it: a restarted tracker needs a restarted capture's
//          ring); the main service and temporary children are left alone.
//
// Time is seconds on any monotonic clock; nothing here reads a clock or
// touches a process.
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "supervision/supervisor_config.h"

namespace stickies::supervision {

/// A child's life as the supervisor sees it (child_status_t mirrors it).
enum class ChildState : int8_t { kStopped = 0, kStarting = 1, kRunning = 2, kStopping = 3, kBackoff = 4, kExited = 5 };
const char* toString(ChildState s);

struct ChildExit {
  bool clean = false;  ///< exit code 0
  int exit_code = -1;  ///< -1 = killed by a signal
  std::string reason;  ///< "exit code 1", "SIGKILL", "hung: ..."
};

struct ExitDecision {
  enum class Kind : uint8_t { kMainFinished, kStopRun, kLeaveStopped, kRestart, kSafe };
  Kind kind = Kind::kLeaveStopped;
  int run_exit_code = 0;  ///< kMainFinished / kStopRun: the supervisor's exit code
  std::string why;        ///< for the log and supervisor_t.reason
  double delay_s = 0;     ///< kRestart: after how long
  int failures = 0;       ///< kRestart / kSafe: failures in the period, this one included
};

/// Restart intensity and backoff over the failures of all children.
class RestartPolicy {
 public:
  explicit RestartPolicy(const SupervisorPolicy& p) : p_(p) {}
  /// `jitter` in [0.8, 1.2], drawn by the caller (a seeded generator in tests).
  ExitDecision onExit(const ServiceSpec& child, const ChildExit& exit, double now_s, double jitter);

 private:
  SupervisorPolicy p_;
  std::deque<double> failures_;  ///< times of the failures within period_s
};

/// rest_for_one: the children after `failed` to restart with it, in order.
std::vector<size_t> restForOne(const std::vector<ServiceSpec>& specs, const std::vector<ChildState>& states,
                               size_t failed);

}  // namespace stickies::supervision
