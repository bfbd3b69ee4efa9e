#include "support/standby.h"

#include <signal.h>

#include <cerrno>

#include <spdlog/spdlog.h>

#include "support/clock.h"

namespace stickies::support {

static_assert(kPromoteSignal == SIGUSR1);

bool awaitPromotion(const std::string& name) {
  sigset_t wait_for, old;
  sigemptyset(&wait_for);
  sigaddset(&wait_for, SIGUSR1);
  sigaddset(&wait_for, SIGTERM);
  sigaddset(&wait_for, SIGINT);
  pthread_sigmask(SIG_BLOCK, &wait_for, &old);
  spdlog::info("{}: standby: loaded, waiting for promotion (SIGUSR1)", name);
  int sig;
  do {
    sig = sigwaitinfo(&wait_for, nullptr);
  } while (sig < 0 && errno == EINTR);
  // A second promotion signal must not kill the promoted process.
  signal(SIGUSR1, SIG_IGN);
  sigset_t restore = old;
  sigdelset(&restore, SIGUSR1);
  pthread_sigmask(SIG_SETMASK, &restore, nullptr);
  if (sig != SIGUSR1) {
    spdlog::info("{}: standby: stopped before promotion (signal {})", name, sig);
    return false;
  }
  spdlog::info("{}: standby: promoted at {} us", name, nowUtime());
  return true;
}

}  // namespace stickies::support
