#pragma once
// stickies-supervisor under systemd (packaging/systemd/stickies-supervisor.service,
// Type=notify): READY=1 once the services are started and the loop runs,
// WATCHDOG=1 while the loop keeps publishing its status (supervision/
// watchdog_feed.h), STOPPING=1 when it stops them. Through libsystemd's
// sd_notify; without NOTIFY_SOCKET (not started by systemd), or in a build
// without libsystemd, every call does nothing.
#include <atomic>
#include <string>
#include <thread>

namespace stickies::supervisor {

/// sd_notify(0, state); false when not sent (no NOTIFY_SOCKET, no libsystemd).
bool notifySystemd(const std::string& state);
/// WatchdogSec in seconds from WATCHDOG_USEC (sd_watchdog_enabled), 0 = off.
double systemdWatchdogInterval();

/// While alive, a thread listens on the control URL for this process's own
/// status messages (`status_channel`, supervisor_t with our pid) and feeds
/// the watchdog with them. Nothing is started when the watchdog is off.
class SystemdWatchdog {
 public:
  SystemdWatchdog(const std::string& url, const std::string& status_channel);
  ~SystemdWatchdog();
  SystemdWatchdog(const SystemdWatchdog&) = delete;
  SystemdWatchdog& operator=(const SystemdWatchdog&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace stickies::supervisor
