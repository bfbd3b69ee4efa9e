#include "status_cli.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <optional>

#include "stickies/child_status_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/supervisor_request_t.hpp"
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
  mode_t m{};
  m.utime = support::nowUtime();
  m.request_id = -1;  // the owner gives the attempt its own id
  m.source = "user@" + support::hostName();
  m.mode = mode_t::MODE_INIT;
  if (!lcm.publish(channel, m)) {
    std::fprintf(stderr, "could not publish on %s (%s)\n", channel.c_str(), url.c_str());
    return 1;
  }
  std::printf("re-initialisation requested on %s (%s)\n", channel.c_str(), url.c_str());
  return 0;
}

int requestService(const std::string& url, const std::string& status_channel, const std::string& request_channel,
                   const std::string& host, const std::string& service, int8_t action, double wait_s) {
  support::LcmEndpoint lcm(url);
  const auto elapsed = [t0 = std::chrono::steady_clock::now()] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  // The child as its supervisor reports it: before (to know the old pid) and after.
  std::optional<child_status_t> seen;
  std::string seen_host;
  lcm.subscribe<supervisor_t>(status_channel, [&](const supervisor_t& m, int64_t) {
    if (!host.empty() && m.host != host) return;
    for (const child_status_t& c : m.children)
      if (c.name == service) {
        seen = c;
        seen_host = m.host;
      }
  });
  while (!seen && elapsed() < 1.5) lcm.handle(50);  // supervisors publish their status every 0.5 s
  if (!seen) {
    std::printf("no supervisor%s runs '%s' (%s, %s)\n", host.empty() ? "" : (" on host " + host).c_str(),
                service.c_str(), status_channel.c_str(), url.c_str());
    return 1;
  }
  const child_status_t before = *seen;
  supervisor_request_t r{};
  r.utime = support::nowUtime();
  r.request_id = r.utime;
  r.source = "user@" + support::hostName();
  r.host = seen_host;
  r.service = service;
  r.action = action;
  for (int k = 0; k < 3; ++k) lcm.publish(request_channel, r);  // UDP: a few copies; acted on once
  const auto done = [&] {
    const int8_t s = seen->state;
    switch (action) {
      case supervisor_request_t::ACTION_STOP: return s == child_status_t::STOPPED;
      case supervisor_request_t::ACTION_START:
        return s == child_status_t::RUNNING || (s == child_status_t::STARTING && seen->pid > 0);
      default:
        return seen->pid > 0 && seen->pid != before.pid &&
               (s == child_status_t::RUNNING || s == child_status_t::STARTING);
    }
  };
  const double t0 = elapsed();
  while (elapsed() - t0 < wait_s) {
    lcm.handle(50);
    if (done()) {
      std::printf("%s on %s: %s, pid %d (was %s, pid %d)\n", service.c_str(), seen_host.c_str(),
                  supervision::toString(static_cast<supervision::ChildState>(seen->state)), seen->pid,
                  supervision::toString(static_cast<supervision::ChildState>(before.state)), before.pid);
      return 0;
    }
  }
  std::printf("%s on %s: still %s after %.1f s (the supervisor's log says why)\n", service.c_str(), seen_host.c_str(),
              supervision::toString(static_cast<supervision::ChildState>(seen->state)), wait_s);
  return 1;
}

}  // namespace stickies::supervisor
