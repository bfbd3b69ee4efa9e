#include "sender_process.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>

namespace stickies::bench {

int64_t monoNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

SenderProcess::SenderProcess(const char* self, const std::vector<std::string>& args, int child_closes) {
  std::vector<std::string> all{self, "--child"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_ = fork();
  if (pid_ < 0) {
    std::perror("fork");
    std::exit(2);
  }
  if (pid_ == 0) {
    if (child_closes >= 0) close(child_closes);
    execv(self, argv.data());
    std::perror("execv");
    _exit(127);
  }
}

SenderProcess::~SenderProcess() { wait(); }

bool SenderProcess::exited() {
  if (exited_) return true;
  int st = 0;
  if (waitpid(pid_, &st, WNOHANG) != pid_) return false;
  exited_ = true;
  ok_ = WIFEXITED(st) && WEXITSTATUS(st) == 0;
  return true;
}

void SenderProcess::wait() {
  if (exited_ || pid_ <= 0) return;
  int st = 0;
  if (waitpid(pid_, &st, 0) == pid_) ok_ = WIFEXITED(st) && WEXITSTATUS(st) == 0;
  exited_ = true;
}

void receiveUntil(SenderProcess& sender, const std::function<int(int)>& receive, const std::function<bool()>& done) {
  bool sender_done = false;
  int64_t quiet_since = monoNs();
  while (!done()) {
    if (receive(100) > 0) quiet_since = monoNs();
    if (!sender_done) {
      if (sender.exited()) {
        sender_done = true;
        quiet_since = monoNs();
      }
    } else if (monoNs() - quiet_since > 1000000000) {
      break;
    }
  }
}

}  // namespace stickies::bench
