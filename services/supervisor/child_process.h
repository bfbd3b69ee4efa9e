#pragma once
// A child process started from an argv (never through a shell), in its own
// process group, that dies with its parent (PR_SET_PDEATHSIG = SIGKILL, so a
// child that ignores SIGTERM cannot outlive a killed supervisor), optionally
// pinned to CPUs (sched_setaffinity in the child; a refusal is ignored), and
// stopped with SIGTERM then SIGKILL after a timeout.
#include <sys/types.h>

#include <string>
#include <utility>
#include <vector>

namespace stickies::supervisor {

class ChildProcess {
 public:
  ChildProcess(std::string name, std::vector<std::string> argv) : name_(std::move(name)), argv_(std::move(argv)) {}
  /// fork + execv; false (and `error`) when the binary cannot be started.
  bool start(std::string* error);
  /// Non-blocking: true when the child has exited (exit status in exitCode / signal()).
  bool poll();
  /// SIGTERM to the group, wait up to `timeout_s`, then SIGKILL; reaps.
  void stop(double timeout_s);
  /// SIGKILL to the group and reap (blocking; a SIGKILLed child exits at once).
  void kill();
  /// CPUs for the next start (empty: inherit).
  void setAffinity(std::vector<int> cpus) { cpus_ = std::move(cpus); }
  /// Nice value for the next start (0: inherit); a refusal (no CAP_SYS_NICE) is ignored.
  void setNice(int nice) { nice_ = nice; }
  /// An environment variable for the next start, on top of the inherited
  /// environment (the same name again replaces the earlier value).
  void setEnv(const std::string& name, const std::string& value);
  void signalGroup(int sig) const;
  /// For the next start: SIGUSR1, SIGTERM and SIGINT blocked across exec (a
  /// warm spare: a promotion or a stop sent before it waits stays pending for
  /// its sigwaitinfo; services/support/standby.h),
  /// and no descriptor but 0-2 inherited (the supervisor's LCM sockets: a
  /// waiting spare holds no socket at all).
  void setBlockPromotionSignal(bool on) { block_promotion_ = on; }
  /// Takes over `spare`'s running process (pid, exit status); this object's
  /// argv, environment and settings stay for its next start. `spare` is
  /// left with no process.
  void adopt(ChildProcess& spare);

  bool running() const { return pid_ > 0 && !exited_; }
  pid_t pid() const { return pid_; }
  const std::string& name() const { return name_; }
  const std::vector<std::string>& argv() const { return argv_; }
  /// "exit 0", "exit 3", "signal 9 (Killed)"
  std::string exitReason() const;
  int exitCode() const { return exit_code_; }
  bool exitedCleanly() const { return exited_ && term_signal_ == 0 && exit_code_ == 0; }

 private:
  std::string name_;
  std::vector<std::string> argv_;
  std::vector<int> cpus_;
  int nice_ = 0;
  bool block_promotion_ = false;
  std::vector<std::pair<std::string, std::string>> env_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int exit_code_ = -1, term_signal_ = 0;
};

}  // namespace stickies::supervisor
