#pragma once
// The supervision loop: the children's processes, their heartbeats, restarts
// and SAFE, wired to LCM. The decisions are common/supervision's
// (RestartPolicy, Liveness, ReinitMachine); this class runs processes,
// samples /proc and publishes supervisor_t.
#include <atomic>
#include <chrono>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "child_process.h"
#include "clock_sync.h"
#include "hang_watch.h"
#include "reinit_driver.h"
#include "resume_keeper.h"
#include "spare_pool.h"
#include "stickies/heartbeat_t.hpp"
#include "stickies/supervisor_request_t.hpp"
#include "supervision/liveness.h"
#include "supervision/restart_policy.h"
#include "supervision/supervisor_config.h"
#include "supervision/user_request.h"
#include "support/lcm_node.h"
#include "util/channels.h"

namespace stickies::supervisor {

/// One supervised child: its process, its state and what liveness knows.
struct Child {
  Child(supervision::ServiceSpec s, ChildProcess p)
      : spec(std::move(s)), proc(std::move(p)), liveness(spec.startup_grace_s, spec.liveness_timeout_s) {}
  supervision::ServiceSpec spec;
  ChildProcess proc;
  supervision::ChildState state = supervision::ChildState::kStopped;
  int restarts = 0;
  std::string last_exit;
  double restart_at = 0, stop_deadline = 0;  ///< supervisor time, s
  bool restart_after_stop = false;
  supervision::Liveness liveness;
  int64_t last_hb_utime = 0;  ///< wall clock of the last heartbeat, for supervisor_t
  int64_t start_utime = 0;    ///< wall clock of the current process's start (a spare's: its promotion), for supervisor_t
  bool from_spare = false;    ///< the current process is a promoted warm spare
};

class Supervisor {
 public:
  /// `reinit`: supervisor.reinit when enabled; `reinit_owner`: this supervisor is its configured owner
  /// (otherwise it keeps the driver inactive, for a takeover).
  Supervisor(std::vector<Child>& children, const supervision::SupervisorPolicy& policy, const Channels& ch,
             support::LcmEndpoint& lcm, std::string host, const std::optional<ReinitSettings>& reinit,
             bool reinit_owner);

  /// Starts every child in order; false when one cannot be started.
  bool startAll();
  /// Runs until the main child ends, `stop` is set, the run must stop or
  /// SAFE; returns the exit code (3 = SAFE).
  int run(const std::atomic<bool>& stop);
  /// Stops everything in reverse order (SIGTERM, SIGKILL after each shutdown timeout).
  void stopAll();

  /// Exchanges clocks with the other hosts' supervisors (clock_sync.h); for a supervisor started with --host.
  void enableClockSync() { clock_.emplace(lcm_, ch_, host_); }
  /// Listens to the other hosts' supervisors and takes over re-initialisation,
  /// hands it back or goes SAFE (supervision/owner_failover.h); for a
  /// supervisor started with --host, with supervisor.reinit enabled.
  void enableFailover();

  bool mainDone() const { return main_done_; }
  bool safe() const { return safe_; }

 private:
  double now() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  /// Starts child i's process; for a restart, promotes its warm spare instead when it has one.
  bool startChild(size_t i);
  /// Some child is starting or about to (STARTING, BACKOFF, STOPPING for a restart): spares wait.
  bool anyChildStarting() const;
  void onHeartbeat(const heartbeat_t& m);
  void onUserRequest(const supervisor_request_t& m);
  void sampleCpu(size_t i, double now);
  void step();
  void stopRun(int rc, const std::string& why);
  void onExit(size_t i, const supervision::ChildExit& exit);
  /// SIGTERM to child i's group, then STOPPING until it exits or its
  /// shutdown timeout passes; BACKOFF after that when `restart_after`
  /// (restart_at set by the caller), else STOPPED. A child with no process
  /// goes there at once.
  void stopChild(size_t i, bool restart_after, const std::string& why, double t);
  void restartLater(size_t i, const supervision::ExitDecision& d, const std::string& reason);
  void enterSafe(const std::string& why);
  void setState(size_t i, supervision::ChildState s);
  void publishStatus();
  void failoverStep();

  std::vector<Child>& c_;
  std::vector<supervision::ServiceSpec> specs_;  ///< c_'s specs, in order (they never change)
  supervision::SupervisorPolicy policy_;
  supervision::RestartPolicy restarts_;
  Channels ch_;
  support::LcmEndpoint& lcm_;
  std::string host_;
  std::mt19937 rng_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  double last_status_ = -1e9;
  int8_t state_;
  std::string reason_;
  int64_t mode_request_ = 0;
  std::optional<ReinitDriver> reinit_;
  std::optional<ResumeKeeper> keeper_;
  std::optional<SparePool> spares_;      ///< warm spares; only with supervisor.standby
  std::optional<HangWatch> hang_watch_;  ///< frame-rate hangs; off with hang_after_ms: 0
  std::optional<ClockSync> clock_;       ///< the clock exchange between hosts; only with --host
  std::optional<ReinitSettings> reinit_settings_;
  std::optional<supervision::OwnerFailover> failover_;  ///< only with --host and supervisor.reinit
  std::string taken_over_;  ///< why this supervisor took re-initialisation over, "" when it did not
  std::string last_reinit_state_, reinit_failed_;
  std::map<std::string, int64_t> last_request_;  ///< source -> last request id acted on
  bool changed_ = true, done_ = false, safe_ = false, main_done_ = false;
  int rc_ = 0;
};

}  // namespace stickies::supervisor
