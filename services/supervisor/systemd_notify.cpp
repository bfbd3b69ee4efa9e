#include "systemd_notify.h"

#include <unistd.h>

#include <chrono>

#include <spdlog/spdlog.h>

#include "stickies/supervisor_t.hpp"
#include "support/lcm_node.h"
#include "supervision/watchdog_feed.h"

#ifdef STICKIES_HAVE_LIBSYSTEMD
#include <systemd/sd-daemon.h>
#endif

namespace stickies::supervisor {

bool notifySystemd(const std::string& state) {
#ifdef STICKIES_HAVE_LIBSYSTEMD
  return sd_notify(0, state.c_str()) > 0;
#else
  (void)state;
  return false;
#endif
}

double systemdWatchdogInterval() {
#ifdef STICKIES_HAVE_LIBSYSTEMD
  uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0) return static_cast<double>(usec) / 1e6;
#endif
  return 0.0;
}

SystemdWatchdog::SystemdWatchdog(const std::string& url, const std::string& status_channel) {
  const double interval = systemdWatchdogInterval();
  if (interval <= 0) return;
  spdlog::info("supervisor: systemd watchdog {:.1f} s, fed by this supervisor's own {} messages", interval,
               status_channel);
  thread_ = std::thread([this, url, status_channel, interval] {
    try {
      support::LcmEndpoint lcm(url);
      supervision::WatchdogFeed feed(interval);
      const int32_t me = static_cast<int32_t>(getpid());
      const auto t0 = std::chrono::steady_clock::now();
      lcm.subscribe<supervisor_t>(status_channel, [&](const supervisor_t& m, int64_t) {
        if (m.pid != me) return;
        const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (feed.onLoopEvidence(now)) notifySystemd("WATCHDOG=1");
      });
      while (!stop_.load()) lcm.handle(100);
    } catch (const std::exception& e) {
      // No pings: systemd restarts the unit after WatchdogSec, which is the right outcome.
      spdlog::error("supervisor: systemd watchdog: {}", e.what());
    }
  });
}

SystemdWatchdog::~SystemdWatchdog() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

}  // namespace stickies::supervisor
