#include "child_process.h"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

namespace stickies::supervisor {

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
  // The child's environment is built here, before fork: after fork only
  // async-signal-safe calls are allowed (setenv may allocate).
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    const std::string name = kv.substr(0, kv.find('='));
    bool replaced = false;
    for (const auto& [n, v] : env_) replaced |= n == name;
    if (!replaced) env_strings.push_back(kv);
  }
  for (const auto& [n, v] : env_) env_strings.push_back(n + "=" + v);
  std::vector<char*> envp;
  for (std::string& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  const pid_t parent = getpid();
  // SIGTERM / SIGINT blocked across fork: one sent to the new group before
  // the child has reset the parent's handlers would be lost (the handler
  // only sets a flag in the child's copy); it stays pending and, once
  // unblocked with the default action, terminates the child.
  sigset_t block, old_mask;
  sigemptyset(&block);
  sigaddset(&block, SIGTERM);
  sigaddset(&block, SIGINT);
  sigprocmask(SIG_BLOCK, &block, &old_mask);
  const pid_t pid = fork();
  if (pid < 0) {
    sigprocmask(SIG_SETMASK, &old_mask, nullptr);
    *error = name_ + ": fork failed: " + std::strerror(errno);
    return false;
  }
  if (pid == 0) {
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent died before prctl
    if (!cpus_.empty()) {
      cpu_set_t set;
      CPU_ZERO(&set);
      for (int c : cpus_)
        if (c >= 0 && c < CPU_SETSIZE) CPU_SET(c, &set);
      (void)sched_setaffinity(0, sizeof set, &set);  // not permitted / no such CPU: run unpinned
    }
    if (nice_ != 0) (void)setpriority(PRIO_PROCESS, 0, nice_);  // not permitted: the inherited priority
    if (block_promotion_) {
      // SIGTERM and SIGINT too: every thread the spare starts before it waits
      // inherits the mask, so a stop reaches the waiting thread's sigwaitinfo
      // instead of a handler on another thread (standby.h).
      sigaddset(&old_mask, SIGUSR1);
      sigaddset(&old_mask, SIGTERM);
      sigaddset(&old_mask, SIGINT);
      (void)close_range(3, ~0U, 0);  // an old kernel without it: the descriptors stay, unused
    }
    sigprocmask(SIG_SETMASK, &old_mask, nullptr);
    execve(args[0], args.data(), envp.data());
    _exit(127);
  }
  setpgid(pid, pid);  // both sides, so that signalGroup works at once
  sigprocmask(SIG_SETMASK, &old_mask, nullptr);
  pid_ = pid;
  exited_ = false;
  exit_code_ = -1;
  term_signal_ = 0;
  return true;
}

void ChildProcess::setEnv(const std::string& name, const std::string& value) {
  for (auto& [n, v] : env_)
    if (n == name) {
      v = value;
      return;
    }
  env_.emplace_back(name, value);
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
  if (pid_ > 0 && !exited_) ::kill(-pid_, sig);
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

void ChildProcess::kill() {
  if (!running()) return;
  signalGroup(SIGKILL);
  int status = 0;
  if (waitpid(pid_, &status, 0) == pid_ && WIFEXITED(status)) {
    exit_code_ = WEXITSTATUS(status);
  } else {
    term_signal_ = SIGKILL;
  }
  exited_ = true;
}

void ChildProcess::adopt(ChildProcess& spare) {
  pid_ = spare.pid_;
  exited_ = spare.exited_;
  exit_code_ = spare.exit_code_;
  term_signal_ = spare.term_signal_;
  spare.pid_ = -1;
  spare.exited_ = false;
  spare.exit_code_ = -1;
  spare.term_signal_ = 0;
}

std::string ChildProcess::exitReason() const {
  if (!exited_) return "running";
  if (term_signal_) return "signal " + std::to_string(term_signal_) + " (" + strsignal(term_signal_) + ")";
  return "exit " + std::to_string(exit_code_);
}

}  // namespace stickies::supervisor
