#pragma once
// A child process started from an argv (never through a shell), in its own
// process group, that dies with its parent (PR_SET_PDEATHSIG), and is
// stopped with SIGTERM then SIGKILL after a timeout.
#include <sys/types.h>

#include <string>
#include <vector>

namespace stickies::supervise {

class ChildProcess {
 public:
  ChildProcess(std::string name, std::vector<std::string> argv) : name_(std::move(name)), argv_(std::move(argv)) {}
  /// fork + execv; false (and `error`) when the binary cannot be started.
  bool start(std::string* error);
  /// Non-blocking: true when the child has exited (exit status in exitCode / signal()).
  bool poll();
  /// SIGTERM to the group, wait up to `timeout_s`, then SIGKILL; reaps.
  void stop(double timeout_s);
  void signalGroup(int sig) const;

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
  pid_t pid_ = -1;
  bool exited_ = false;
  int exit_code_ = -1, term_signal_ = 0;
};

}  // namespace stickies::supervise
