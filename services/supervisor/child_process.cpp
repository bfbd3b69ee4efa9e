#include "child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

namespace stickies::supervise {

bool ChildProcess::start(std::string* error) {
  if (argv_.empty()) {
    *error = name_ + ": empty argv";
    return false;
  }
  if (access(argv_[0].c_str(), X_OK) != 0) {
    *error = name_ + ": cannot execute '" + argv_[0] + "': " + std::strerror(errno);
    return false;
  }
  std::vector<char*> args;
  for (std::string& a : argv_) args.push_back(a.data());
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    *error = name_ + ": fork failed: " + std::strerror(errno);
    return false;
  }
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the parent died before prctl
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, pid);  // both sides, so that signalGroup works at once
  pid_ = pid;
  exited_ = false;
  exit_code_ = -1;
  term_signal_ = 0;
  return true;
}

bool ChildProcess::poll() {
  if (pid_ <= 0 || exited_) return exited_;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    exited_ = true;
    if (WIFEXITED(status)) exit_code_ = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) term_signal_ = WTERMSIG(status);
  }
  return exited_;
}

void ChildProcess::signalGroup(int sig) const {
  if (pid_ > 0 && !exited_) kill(-pid_, sig);
}

void ChildProcess::stop(double timeout_s) {
  if (!running()) return;
  signalGroup(SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!poll() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (!exited_) {
    signalGroup(SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    exited_ = true;
    term_signal_ = SIGKILL;
  }
}

std::string ChildProcess::exitReason() const {
  if (!exited_) return "running";
  if (term_signal_) return "signal " + std::to_string(term_signal_) + " (" + strsignal(term_signal_) + ")";
  return "exit " + std::to_string(exit_code_);
}

}  // namespace stickies::supervise
