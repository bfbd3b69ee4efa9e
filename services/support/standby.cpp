#include "support/standby.h"

#include <signal.h>

#include <cerrno>

#include <spdlog/spdlog.h>

#include "support/clock.h"

namespace stickies::support {

bool awaitPromotion(const std::string& name) {
  sigset_t wait_for;
  sigemptyset(&wait_for);
  sigaddset(&wait_for, SIGUSR1);
  sigaddset(&wait_for, SIGTERM);
  sigaddset(&wait_for, SIGINT);
  pthread_sigmask(SIG_BLOCK, &wait_for, nullptr);
  spdlog::info("{}: standby: loaded, waiting for promotion (SIGUSR1)", name);
  int sig;
  do {
    sig = sigwaitinfo(&wait_for, nullptr);
  } while (sig < 0 && errno == EINTR);
  // A second promotion signal must not kill the promoted process.
  signal(SIGUSR1, SIG_IGN);
  pthread_sigmask(SIG_UNBLOCK, &wait_for, nullptr);
  if (sig != SIGUSR1) {
    spdlog::info("{}: standby: stopped before promotion (signal {})", name, sig);
    return false;
  }
  spdlog::info("{}: standby: promoted at {} us", name, nowUtime());
  return true;
}

}  // namespace stickies::support
