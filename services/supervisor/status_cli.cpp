#include "status_cli.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>

#include "stickies/child_status_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/supervisor_t.hpp"
#include "supervision/restart_policy.h"
#include "support/clock.h"
#include "support/lcm_node.h"

namespace stickies::supervisor {
namespace {

const char* supervisorStateName(int8_t s) {
  switch (s) {
    case supervisor_t::RUNNING: return "RUNNING";
    case supervisor_t::SAFE: return "SAFE";
    case supervisor_t::STOPPING: return "STOPPING";
  }
  return "?";
}

}  // namespace

int printStatus(const std::string& url, const std::string& channel, double listen_s) {
  support::LcmEndpoint lcm(url);
  std::map<std::string, supervisor_t> seen;
  lcm.subscribe<supervisor_t>(channel, [&](const supervisor_t& m, int64_t) { seen[m.host + "/" + std::to_string(m.pid)] = m; });
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < listen_s) lcm.handle(50);
  if (seen.empty()) {
    std::printf("no supervisor heard on %s (%s) in %.1f s\n", channel.c_str(), url.c_str(), listen_s);
    return 1;
  }
  for (const auto& [key, m] : seen) {
    std::printf("supervisor host %s pid %d: %s%s%s\n", m.host.c_str(), m.pid, supervisorStateName(m.state),
                m.reason.empty() ? "" : ": ", m.reason.c_str());
    if (m.reinit_owner)
      std::printf("  re-init: %s attempt %d (request %lld), %lld losses, %lld recoveries, %lld late replies ignored%s%s\n",
                  m.reinit_state.c_str(), m.reinit_attempt, static_cast<long long>(m.reinit_request_id),
                  static_cast<long long>(m.reinit_losses), static_cast<long long>(m.reinit_recoveries),
                  static_cast<long long>(m.reinit_ignored), m.reinit_reason.empty() ? "" : "; last: ",
                  m.reinit_reason.c_str());
    std::printf("  %-20s %-9s %8s %8s %10s  %s\n", "service", "state", "pid", "restarts", "hb age s", "last exit");
    for (const child_status_t& c : m.children) {
      const double age = c.last_heartbeat_utime > 0 ? (m.utime - c.last_heartbeat_utime) / 1e6 : -1;
      char age_s[32] = "-";
      if (age >= 0) std::snprintf(age_s, sizeof age_s, "%.2f", age);
      std::printf("  %-20s %-9s %8d %8d %10s  %s\n", c.name.c_str(),
                  supervision::toString(static_cast<supervision::ChildState>(c.state)), c.pid, c.restarts, age_s,
                  c.last_exit.empty() ? "-" : c.last_exit.c_str());
    }
  }
  return 0;
}

int requestReinit(const std::string& url, const std::string& channel) {
  support::LcmEndpoint lcm(url);
  char h[256] = {};
  gethostname(h, sizeof h - 1);
  mode_t m{};
  m.utime = support::nowUtime();
  m.request_id = -1;  // the owner gives the attempt its own id
  m.source = std::string("user@") + h;
  m.mode = mode_t::MODE_INIT;
  if (!lcm.publish(channel, m)) {
    std::fprintf(stderr, "could not publish on %s (%s)\n", channel.c_str(), url.c_str());
    return 1;
  }
  std::printf("re-initialisation requested on %s (%s)\n", channel.c_str(), url.c_str());
  return 0;
}

}  // namespace stickies::supervisor
