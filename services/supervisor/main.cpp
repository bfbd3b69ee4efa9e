// stickies-supervisor: starts every service of a config as a child process
// (argv, never a shell), passes each the same --config and --set overrides,
// and stops them all, in reverse order, when the main service (the one with
// `main: true`, rig_sim in the sim configs) finishes or on SIGINT/SIGTERM.
// With run.out=DIR the run is self-contained: lcm-logger records the control
// URL into DIR/loop.lcmlog and the bulk URL into DIR/frames.lcmlog, the
// merged config goes to DIR/config.yaml, and stickies-analyze writes its
// report and pictures into DIR when the run ends.
//
// In between it keeps the children alive: restart policies, heartbeat
// liveness, rest_for_one / one_for_one, restart intensity with backoff and
// SAFE, status on STICKIES_SUPERVISOR (docs/loop.md, "Supervision"). One
// supervisor of the loop (supervisor.reinit.owner) also runs the
// re-initialisation after loss (reinit_driver.h); a failed re-init is SAFE.
//   stickies-supervisor --status    the live table of every supervisor
//   stickies-supervisor --reinit    ask the owner for a re-initialisation
#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "child_process.h"
#include "hang_watch.h"
#include "reinit_driver.h"
#include "resume_keeper.h"
#include "support/lcm_node.h"
#include "stickies/child_status_t.hpp"
#include "stickies/heartbeat_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/supervisor_t.hpp"
#include "support/clock.h"
#include "support/service_main.h"
#include "util/channels.h"
#include "util/log.h"
#include "stickies_version.h"

namespace fs = std::filesystem;
namespace stickies {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onSupervisorSignal(int) { g_stop.store(true); }

std::string selfDir() {
  char buf[PATH_MAX] = {};
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  return n > 0 ? fs::path(std::string(buf, static_cast<size_t>(n))).parent_path().string() : ".";
}

/// The absolute path of an executable name, searched on PATH (execv does not search).
std::string findOnPath(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= p.size()) {
    const size_t end = p.find(':', start);
    const std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const std::string cand = (dir.empty() ? "." : dir) + "/" + name;
    if (access(cand.c_str(), X_OK) == 0) return cand;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return name;
}

std::string expand(std::string s, const std::string& bin) {
  for (size_t pos; (pos = s.find("${bin}")) != std::string::npos;) s.replace(pos, 6, bin);
  return s;
}

enum class Restart { kPermanent, kTransient, kTemporary };

struct ServiceSpec {
  std::string name;
  std::vector<std::string> argv;
  bool main = false;
  std::string host;  ///< "" = any host
  Restart restart = Restart::kPermanent;
  double startup_grace_s = 3.0, liveness_timeout_s = 1.0, shutdown_timeout_s = 2.0;
  std::vector<int> cpus;
};

std::vector<ServiceSpec> parseServices(const Config& root, const std::string& bin) {
  const YAML::Node list = root.node()["services"];
  if (!list || !list.IsSequence() || list.size() == 0)
    throw ConfigError(root.where("services") + ": expected a list of {name, argv} entries");
  static const std::vector<std::string> kKeys = {"name", "argv", "main", "enabled", "host", "restart",
                                                 "startup_grace_s", "liveness_timeout_s", "shutdown_timeout_s",
                                                 "cpu_affinity"};
  std::vector<ServiceSpec> out;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = root.where("services[" + std::to_string(i) + "]");
    const YAML::Node e = list[i];
    if (!e.IsMap() || !e["name"] || !e["argv"] || !e["argv"].IsSequence() || e["argv"].size() == 0)
      throw ConfigError(where + ": expected {name: ..., argv: [binary, args...]}");
    for (const auto& kv : e) {
      const std::string k = kv.first.as<std::string>();
      if (std::find(kKeys.begin(), kKeys.end(), k) == kKeys.end()) {
        std::string known;
        for (const auto& n : kKeys) known += (known.empty() ? "" : ", ") + n;
        throw ConfigError(where + "." + k + ": unknown key (expected " + known + ")");
      }
    }
    if (e["enabled"] && !e["enabled"].as<bool>()) continue;
    ServiceSpec s;
    // supervisor.liveness_timeout_s / startup_grace_s: the default of every service that sets none.
    const Config sup = root.sectionOr("supervisor");
    s.liveness_timeout_s = sup.get<double>("liveness_timeout_s", s.liveness_timeout_s);
    if (!(s.liveness_timeout_s >= 0)) throw ConfigError(sup.where("liveness_timeout_s") + ": must be >= 0");
    s.startup_grace_s = sup.get<double>("startup_grace_s", s.startup_grace_s);
    if (!(s.startup_grace_s >= 0)) throw ConfigError(sup.where("startup_grace_s") + ": must be >= 0");
    s.name = e["name"].as<std::string>();
    for (const auto& a : e["argv"]) s.argv.push_back(expand(a.as<std::string>(), bin));
    s.main = e["main"] && e["main"].as<bool>();
    if (e["host"]) s.host = e["host"].as<std::string>();
    if (e["restart"]) {
      const std::string r = e["restart"].as<std::string>();
      if (r == "permanent") s.restart = Restart::kPermanent;
      else if (r == "transient") s.restart = Restart::kTransient;
      else if (r == "temporary") s.restart = Restart::kTemporary;
      else throw ConfigError(where + ".restart: '" + r + "' (expected permanent, transient or temporary)");
    }
    const auto seconds = [&](const char* key, double& v, bool allow_zero) {
      if (!e[key]) return;
      try {
        v = e[key].as<double>();
      } catch (const YAML::Exception&) {
        throw ConfigError(where + "." + key + ": expected a number of seconds");
      }
      if (!std::isfinite(v) || v < 0 || (!allow_zero && v == 0))
        throw ConfigError(where + "." + key + (allow_zero ? ": must be >= 0" : ": must be > 0"));
    };
    seconds("startup_grace_s", s.startup_grace_s, true);
    seconds("liveness_timeout_s", s.liveness_timeout_s, true);
    seconds("shutdown_timeout_s", s.shutdown_timeout_s, false);
    if (e["cpu_affinity"]) {
      try {
        s.cpus = e["cpu_affinity"].as<std::vector<int>>();
      } catch (const YAML::Exception&) {
        throw ConfigError(where + ".cpu_affinity: expected a list of CPU numbers, e.g. [0, 1]");
      }
      for (int c : s.cpus)
        if (c < 0) throw ConfigError(where + ".cpu_affinity: CPU numbers must be >= 0");
    }
    for (const ServiceSpec& o : out)
      if (o.name == s.name) throw ConfigError(where + ".name: duplicate service name '" + s.name + "'");
    out.push_back(std::move(s));
  }
  return out;
}

/// supervisor: {strategy, max_restarts, period_s, backoff_initial_s, backoff_max_s}
struct Policy {
  bool rest_for_one = true;
  int max_restarts = 5;
  double period_s = 10.0, backoff_initial_s = 0.05, backoff_max_s = 2.0;
  bool resume = true;  ///< republish templates + last poses when a child restarts (resume_keeper.h)
  /// Frame-rate hang detection (hang_watch.h); hang_after_s 0 = off.
  supervise::HangWatchSettings hang{};
  bool hang_watch = true;
};

Policy parsePolicy(const Config& root) {
  Policy p;
  const Config sec = root.sectionOr("supervisor");
  sec.rejectUnknown({"strategy", "max_restarts", "period_s", "backoff_initial_s", "backoff_max_s", "reinit", "resume",
                     "liveness_timeout_s", "startup_grace_s", "hang_inputs", "hang_after_ms"});
  const std::string st = sec.get<std::string>("strategy", "rest_for_one");
  if (st == "one_for_one") p.rest_for_one = false;
  else if (st != "rest_for_one") throw ConfigError(sec.where("strategy") + ": '" + st + "' (expected rest_for_one or one_for_one)");
  p.max_restarts = sec.get<int>("max_restarts", p.max_restarts);
  if (p.max_restarts < 0) throw ConfigError(sec.where("max_restarts") + ": must be >= 0");
  p.period_s = sec.get<double>("period_s", p.period_s);
  if (!(p.period_s > 0)) throw ConfigError(sec.where("period_s") + ": must be > 0");
  p.resume = sec.get<bool>("resume", p.resume);
  p.hang.watch.hang_inputs = sec.get<int>("hang_inputs", p.hang.watch.hang_inputs);
  if (p.hang.watch.hang_inputs < 1) throw ConfigError(sec.where("hang_inputs") + ": must be >= 1");
  const double hang_ms = sec.get<double>("hang_after_ms", 1e3 * p.hang.watch.hang_after_s);
  if (!(hang_ms >= 0) || !std::isfinite(hang_ms)) throw ConfigError(sec.where("hang_after_ms") + ": must be >= 0 (0 = off)");
  p.hang.watch.hang_after_s = hang_ms / 1e3;
  p.hang_watch = hang_ms > 0;
  p.hang.capture_reads_sim_camera = root.sectionOr("capture").get<std::string>("backend", "sim") == "sim";
  p.backoff_initial_s = sec.get<double>("backoff_initial_s", p.backoff_initial_s);
  if (!(p.backoff_initial_s >= 0)) throw ConfigError(sec.where("backoff_initial_s") + ": must be >= 0");
  p.backoff_max_s = sec.get<double>("backoff_max_s", p.backoff_max_s);
  if (!(p.backoff_max_s >= p.backoff_initial_s))
    throw ConfigError(sec.where("backoff_max_s") + ": must be >= backoff_initial_s");
  return p;
}

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

const char* childStateName(int8_t s) {
  switch (s) {
    case child_status_t::STOPPED: return "STOPPED";
    case child_status_t::STARTING: return "STARTING";
    case child_status_t::RUNNING: return "RUNNING";
    case child_status_t::STOPPING: return "STOPPING";
    case child_status_t::BACKOFF: return "BACKOFF";
    case child_status_t::EXITED: return "EXITED";
  }
  return "?";
}
const char* supervisorStateName(int8_t s) {
  switch (s) {
    case supervisor_t::RUNNING: return "RUNNING";
    case supervisor_t::SAFE: return "SAFE";
    case supervisor_t::STOPPING: return "STOPPING";
  }
  return "?";
}

/// One supervised child: its process, its state and what liveness knows.
struct Child {
  Child(ServiceSpec s, supervise::ChildProcess p) : spec(std::move(s)), proc(std::move(p)) {}
  ServiceSpec spec;
  supervise::ChildProcess proc;
  int8_t state = child_status_t::STOPPED;
  int restarts = 0;
  std::string last_exit;
  Clock::time_point started{}, restart_at{}, stop_deadline{};
  bool restart_after_stop = false;
  // liveness (heartbeats of the current pid only)
  bool heard = false;
  Clock::time_point last_hb{}, progress_changed{};
  /// CPU time (utime + stime, clock ticks) and when it last moved (rule a).
  long long cpu_ticks = -1;
  Clock::time_point cpu_changed{}, cpu_sampled{};
  /// First time the upstream's progress moved since this child's own last move (rule b).
  bool upstream_moved = false;
  bool cpu_stopped = false;
  Clock::time_point upstream_moved_at{};
  int64_t progress = 0, last_hb_utime = 0;
};

/// `stickies-supervisor --status`: listen for a second, print each supervisor's table.
int printStatus(const std::string& url, const std::string& channel, double listen_s) {
  svc::LcmEndpoint lcm(url);
  std::map<std::string, supervisor_t> seen;
  lcm.subscribe<supervisor_t>(channel, [&](const supervisor_t& m, int64_t) { seen[m.host + "/" + std::to_string(m.pid)] = m; });
  const auto t0 = Clock::now();
  while (secondsSince(t0) < listen_s) lcm.handle(50);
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
      std::printf("  %-20s %-9s %8d %8d %10s  %s\n", c.name.c_str(), childStateName(c.state), c.pid, c.restarts, age_s,
                  c.last_exit.empty() ? "-" : c.last_exit.c_str());
    }
  }
  return 0;
}

/// `stickies-supervisor --reinit`: one MODE_INIT request to the owner.
int requestReinit(const std::string& url, const std::string& channel) {
  svc::LcmEndpoint lcm(url);
  char h[256] = {};
  gethostname(h, sizeof h - 1);
  mode_t m{};
  m.utime = svc::nowUtime();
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

/// The supervision loop: children, liveness, restarts, SAFE, status.
class Supervisor {
 public:
  Supervisor(std::vector<Child>& children, const Policy& policy, const Channels& ch, svc::LcmEndpoint& lcm,
             std::string host, const std::optional<supervise::ReinitSettings>& reinit)
      : c_(children), policy_(policy), ch_(ch), lcm_(lcm), host_(std::move(host)), rng_(std::random_device{}()) {
    lcm_.subscribe<heartbeat_t>(ch_.heartbeat, [this](const heartbeat_t& m, int64_t) { onHeartbeat(m); });
    if (policy_.resume) keeper_.emplace(lcm_, ch_);
    if (policy_.hang_watch) {
      std::vector<std::string> names;
      for (const Child& c : c_) names.push_back(c.spec.name);
      hang_watch_.emplace(policy_.hang, names, lcm_, ch_);
      if (hang_watch_->watched() > 0)
        spdlog::info("supervisor: {} stages watched for hangs ({} inputs unanswered for {:.0f} ms, then /proc)",
                     hang_watch_->watched(), policy_.hang.watch.hang_inputs, 1e3 * policy_.hang.watch.hang_after_s);
    }
    if (reinit) {
      // Called from inside an LCM handler: SAFE waits for the loop (enterSafe handles LCM itself).
      reinit_.emplace(*reinit, lcm_, ch_, [this](const std::string& why) { reinit_failed_ = why; });
      spdlog::info("supervisor: owns re-initialisation after loss (lost after {} untracked frames, attempts of {} s, "
                   "FAILED after {} s)", reinit->machine.lost_after_frames, reinit->machine.attempt_timeout_s,
                   reinit->machine.fail_after_s);
    }
    // One subscription (one decode per message) for both readers of these channels.
    if (keeper_ || reinit_) {
      lcm_.subscribe<fiducial_t>(ch_.fiducial, [this](const fiducial_t& m, int64_t) {
        if (keeper_) keeper_->onFiducial(m);
        if (reinit_) reinit_->onFiducial(m);
      });
      lcm_.subscribe<templates_t>(ch_.templates, [this](const templates_t& m, int64_t) {
        if (keeper_) keeper_->onTemplates(m);
        if (reinit_) reinit_->onTemplates(m);
      });
    }
  }

  /// Starts every child in order; false (rc_ set) when one cannot be started.
  bool startAll() {
    for (size_t i = 0; i < c_.size(); ++i)
      if (!startChild(i)) {
        rc_ = 1;
        reason_ = c_[i].spec.name + " could not be started";
        return false;
      }
    return true;
  }

  /// Runs until the main child ends, a stop is requested, the run must stop
  /// or SAFE; returns the exit code.
  int run(const std::atomic<bool>& stop) {
    has_main_ = std::any_of(c_.begin(), c_.end(), [](const Child& c) { return c.spec.main; });
    if (!has_main_) spdlog::info("supervisor: no main service on this host: running until SIGINT / SIGTERM");
    while (!stop.load() && !done_) {
      lcm_.handle(10);
      for (int k = 0; k < 200 && lcm_.handle(0) > 0; ++k) {
      }
      if (!reinit_failed_.empty()) enterSafe(reinit_failed_);
      step();
      if (changed_ || secondsSince(last_status_) >= 0.5) publishStatus();
    }
    if (stop.load() && !done_) reason_ = "stop requested (signal)";
    if (safe_) return 3;
    return rc_;
  }

  /// Stops everything in reverse order (SIGTERM, SIGKILL after each shutdown timeout).
  void stopAll() {
    state_ = supervisor_t::STOPPING;
    changed_ = true;
    publishStatus();
    for (size_t i = c_.size(); i-- > 0;) {
      Child& c = c_[i];
      if (!c.proc.running()) {
        if (c.state == child_status_t::BACKOFF) setState(i, child_status_t::STOPPED);
        continue;
      }
      const auto t0 = Clock::now();
      c.proc.stop(c.spec.shutdown_timeout_s);
      const bool killed = secondsSince(t0) >= c.spec.shutdown_timeout_s;
      if (killed)
        spdlog::warn("supervisor: {} ignored SIGTERM for {:.1f} s: SIGKILLed", c.spec.name, c.spec.shutdown_timeout_s);
      else if (!c.proc.exitedCleanly() && !c.spec.main)
        spdlog::warn("supervisor: {} stopped ({})", c.spec.name, c.proc.exitReason());
      c.last_exit = killed ? "SIGKILL after shutdown timeout" : c.proc.exitReason();
      setState(i, child_status_t::STOPPED);
      publishStatus();
    }
    publishStatus();
  }

  bool mainDone() const { return main_done_; }
  bool safe() const { return safe_; }

 private:
  bool startChild(size_t i) {
    Child& c = c_[i];
    std::string err;
    c.proc.setAffinity(c.spec.cpus);
    if (!c.proc.start(&err)) {
      spdlog::error("supervisor: {}", err);
      c.last_exit = "cannot start: " + err;
      setState(i, child_status_t::EXITED);
      return false;
    }
    c.started = Clock::now();
    c.heard = false;
    if (hang_watch_) hang_watch_->reset(c.spec.name);
    c.upstream_moved = false;
    c.cpu_ticks = -1;
    c.cpu_stopped = false;
    c.cpu_changed = c.cpu_sampled = c.started;
    c.progress = 0;
    c.restart_after_stop = false;
    setState(i, child_status_t::STARTING);
    return true;
  }

  void onHeartbeat(const heartbeat_t& m) {
    const auto now = Clock::now();
    for (size_t i = 0; i < c_.size(); ++i) {
      Child& c = c_[i];
      if (c.spec.name != m.service || !c.proc.running() || m.pid != c.proc.pid()) continue;
      // A restarted child is listening once it sends its first heartbeat:
      // hand it what it needs to resume (templates and the last poses).
      if (!c.heard && c.restarts > 0 && keeper_) keeper_->republish();
      // Exec to the event loop (its first heartbeat is sent from there): how
      // long a restarted stage is away (docs/startup.md; scripts/startup-times).
      if (!c.heard)
        spdlog::info("supervisor: {} listening {:.1f} ms after exec (start {})", c.spec.name,
                     1e3 * secondsSince(c.started), c.restarts);
      if (!c.heard || m.progress != c.progress) {
        c.progress_changed = now;
        c.upstream_moved = false;
        if (c.heard && i + 1 < c_.size() && !c_[i + 1].upstream_moved) {
          c_[i + 1].upstream_moved = true;
          c_[i + 1].upstream_moved_at = now;
        }
      }
      c.heard = true;
      c.last_hb = now;
      c.progress = m.progress;
      c.last_hb_utime = svc::nowUtime();
    }
  }

  /// Liveness (docs/loop.md, "Supervision"): "" when alive, else why it is hung.
  std::string hung(size_t i) const {
    const Child& c = c_[i];
    const double lt = c.spec.liveness_timeout_s;
    if (lt <= 0 || secondsSince(c.started) < c.spec.startup_grace_s) return "";
    // (a) heartbeats stopped arriving (SIGSTOP, deadlock, busy loop outside the event loop)
    const double quiet = c.heard ? secondsSince(c.last_hb) : secondsSince(c.started) - c.spec.startup_grace_s;
    // A heartbeat can be lost (UDP, a socket buffer full of inline frames):
    // past lt it is hung when it is also stopped or has used no CPU for lt;
    // past 3 x lt (a busy loop outside the event loop) whatever its CPU.
    const bool idle_cpu = c.cpu_stopped || secondsSince(c.cpu_changed) >= lt;
    if (quiet >= 3 * lt || (quiet >= lt && idle_cpu)) {
      char b[96];
      std::snprintf(b, sizeof b, c.heard ? "hung: no heartbeat for %.2f s" : "hung: no heartbeat %.2f s after its grace", quiet);
      return b;
    }
    // (b) heartbeats arrive but its progress has not moved for 2 x liveness
    // since the upstream service (the previous one in `services:` order,
    // RUNNING) moved after the child's own last move: its input moves, it
    // does not. 2 x: heartbeats report progress only every period.
    if (c.heard && i > 0 && c.upstream_moved) {
      const Child& u = c_[i - 1];
      const double waited = secondsSince(c.upstream_moved_at);
      if (u.proc.running() && u.state == child_status_t::RUNNING && waited >= 2 * lt) {
        char b[160];
        std::snprintf(b, sizeof b, "hung: progress flat for %.2f s while %s progressed (for %.2f s)",
                      secondsSince(c.progress_changed), u.spec.name.c_str(), waited);
        return b;
      }
    }
    return "";
  }

  void step() {
    const auto now = Clock::now();
    for (size_t i = 0; i < c_.size() && !done_; ++i) {
      Child& c = c_[i];
      switch (c.state) {
        case child_status_t::STARTING:
        case child_status_t::RUNNING: {
          if (c.proc.poll()) {
            onExit(i, c.proc.exitReason(), c.proc.exitedCleanly(), c.proc.exitCode());
            break;
          }
          if (c.state == child_status_t::STARTING && (c.heard || secondsSince(c.started) >= c.spec.startup_grace_s))
            setState(i, child_status_t::RUNNING);
          if (now - c.cpu_sampled >= std::chrono::milliseconds(50)) {
            c.cpu_sampled = now;
            const supervise::ProcStat ps = supervise::readProcStat(c.proc.pid());
            const long long t = ps.cpu_ticks;
            c.cpu_stopped = ps.state == 'T' || ps.state == 't';
            if (t != c.cpu_ticks) {
              c.cpu_ticks = t;
              c.cpu_changed = now;
            }
          }
          std::string why = hung(i);
          // Frame rate, once it listens (before that it is still loading).
          if (why.empty() && hang_watch_ && c.heard) why = hang_watch_->check(c.spec.name, c.proc.pid());
          if (!why.empty()) {
            spdlog::error("supervisor: {} (pid {}) {}: SIGKILL", c.spec.name, c.proc.pid(), why);
            c.proc.kill();
            onExit(i, why + " (killed)", false, -1);
          }
          break;
        }
        case child_status_t::STOPPING:
          if (c.proc.poll() || now >= c.stop_deadline) {
            if (c.proc.running()) {
              spdlog::warn("supervisor: {} ignored SIGTERM for {:.1f} s: SIGKILL", c.spec.name, c.spec.shutdown_timeout_s);
              c.proc.kill();
            }
            setState(i, c.restart_after_stop ? child_status_t::BACKOFF : child_status_t::STOPPED);
          }
          break;
        case child_status_t::BACKOFF:
          if (now >= c.restart_at) {
            ++c.restarts;
            if (!startChild(i)) {
              rc_ = 1;
              reason_ = c.spec.name + " could not be restarted";
              done_ = true;
            } else {
              spdlog::info("supervisor: restarted {} (pid {}, restart {})", c.spec.name, c.proc.pid(), c.restarts);
            }
          }
          break;
        default:
          break;
      }
    }
  }

  void stopRun(int rc, const std::string& why) {
    spdlog::error("supervisor: {}: stopping the run", why);
    rc_ = rc;
    reason_ = why;
    done_ = true;
  }

  void onExit(size_t i, const std::string& reason, bool clean, int exit_code) {
    Child& c = c_[i];
    c.last_exit = reason;
    setState(i, child_status_t::EXITED);
    if (c.spec.main) {
      main_done_ = true;
      done_ = true;
      spdlog::info("supervisor: {} finished ({})", c.spec.name, reason);
      if (!clean) rc_ = 1;
      reason_ = c.spec.name + " finished (" + reason + ")";
      return;
    }
    if (exit_code == 2)
      return stopRun(1, c.spec.name + " exited with code 2 (bad command line or config): not restartable");
    if (c.spec.restart == Restart::kTemporary)
      return stopRun(1, c.spec.name + " exited (" + reason + "); restart: temporary");
    if (c.spec.restart == Restart::kTransient && clean) {
      spdlog::info("supervisor: {} finished ({}); restart: transient, not restarted", c.spec.name, reason);
      return;
    }
    // A failure: restart intensity, then backoff.
    const auto now = Clock::now();
    failures_.push_back(now);
    std::erase_if(failures_, [&](Clock::time_point t) { return std::chrono::duration<double>(now - t).count() > policy_.period_s; });
    const int n = static_cast<int>(failures_.size());
    if (n > policy_.max_restarts) return enterSafe(c.spec.name + " exited (" + reason + "): " + std::to_string(n) +
                                                   " failures in " + fmtSeconds(policy_.period_s) +
                                                   " exceed supervisor.max_restarts=" + std::to_string(policy_.max_restarts));
    double delay = policy_.backoff_initial_s * std::pow(2.0, n - 1);
    delay = std::min(delay, policy_.backoff_max_s);
    delay *= std::uniform_real_distribution<double>(0.8, 1.2)(rng_);  // jitter +-20%
    delay = std::min(delay, policy_.backoff_max_s);
    const auto at = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(delay));
    std::string also;
    c.restart_at = at;
    setState(i, child_status_t::BACKOFF);
    if (policy_.rest_for_one) {
      for (size_t j = i + 1; j < c_.size(); ++j) {
        Child& o = c_[j];
        if (o.spec.main || o.spec.restart == Restart::kTemporary) continue;
        if (o.state != child_status_t::STARTING && o.state != child_status_t::RUNNING && o.state != child_status_t::BACKOFF)
          continue;
        also += (also.empty() ? "" : ", ") + o.spec.name;
        o.restart_at = at;
        if (o.proc.running()) {
          o.proc.signalGroup(SIGTERM);
          o.stop_deadline = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.spec.shutdown_timeout_s));
          o.restart_after_stop = true;
          o.last_exit = "stopped (rest_for_one after " + c.spec.name + ")";
          setState(j, child_status_t::STOPPING);
        } else {
          setState(j, child_status_t::BACKOFF);
        }
      }
    }
    spdlog::warn("supervisor: {} exited ({}): restart in {:.0f} ms (failure {} of {} allowed in {} s){}", c.spec.name,
                 reason, delay * 1e3, n, policy_.max_restarts, policy_.period_s,
                 also.empty() ? "" : "; rest_for_one: also " + also);
  }

  static std::string fmtSeconds(double s) {
    char b[32];
    std::snprintf(b, sizeof b, "%g s", s);
    return b;
  }

  void enterSafe(const std::string& why) {
    if (safe_) return;
    safe_ = true;
    done_ = true;
    rc_ = 3;
    reason_ = why;
    state_ = supervisor_t::SAFE;
    mode_t m{};
    m.utime = svc::nowUtime();
    m.request_id = ++mode_request_;
    m.source = "supervisor";
    m.mode = mode_t::MODE_BLANK;
    for (int k = 0; k < 3; ++k) lcm_.publish(ch_.mode, m);  // UDP: a few copies; the projector blanks idempotently
    changed_ = true;
    publishStatus();
    spdlog::error("supervisor: SAFE: {}; projector blank requested on {}; stopping everything", why, ch_.mode);
    // Let the projector (stopped first, it is last in `services:`) act on it.
    const auto t0 = Clock::now();
    while (secondsSince(t0) < 0.1) lcm_.handle(10);
  }

  void setState(size_t i, int8_t s) {
    Child& c = c_[i];
    if (c.state == s) return;
    c.state = s;
    changed_ = true;
    const int pid = c.proc.running() ? c.proc.pid() : 0;
    spdlog::info("supervisor: {:<17} {:<8} pid {:<7} restarts {}{}", c.spec.name, childStateName(s), pid, c.restarts,
                 c.last_exit.empty() ? "" : "  last exit: " + c.last_exit);
  }

  void publishStatus() {
    supervisor_t m{};
    m.utime = svc::nowUtime();
    m.host = host_;
    m.pid = static_cast<int32_t>(getpid());
    m.state = state_;
    m.reason = state_ == supervisor_t::RUNNING ? "" : reason_;
    m.reinit_owner = reinit_.has_value();
    m.reinit_attempt = 0;
    m.reinit_request_id = m.reinit_losses = m.reinit_recoveries = m.reinit_ignored = -1;
    if (reinit_) {
      const auto& r = reinit_->machine();
      m.reinit_state = std::string(supervision::toString(r.state()));
      m.reinit_attempt = r.attempt();
      m.reinit_request_id = r.requestId();
      m.reinit_losses = r.losses();
      m.reinit_recoveries = r.recoveries();
      m.reinit_ignored = r.ignoredReplies();
      m.reinit_reason = r.reason();
      if (m.reinit_state != last_reinit_state_) changed_ = true;
      last_reinit_state_ = m.reinit_state;
    }
    for (const Child& c : c_) {
      child_status_t s{};
      s.name = c.spec.name;
      s.pid = c.proc.running() ? c.proc.pid() : 0;
      s.state = c.state;
      s.restarts = c.restarts;
      s.last_exit = c.last_exit;
      s.last_heartbeat_utime = c.heard ? c.last_hb_utime : 0;
      s.progress = c.progress;
      m.children.push_back(s);
    }
    m.num_children = static_cast<int32_t>(m.children.size());
    lcm_.publish(ch_.supervisor, m);
    last_status_ = Clock::now();
    changed_ = false;
  }

  std::vector<Child>& c_;
  Policy policy_;
  Channels ch_;
  svc::LcmEndpoint& lcm_;
  std::string host_;
  std::mt19937 rng_;
  std::vector<Clock::time_point> failures_;
  Clock::time_point last_status_{};
  int8_t state_ = supervisor_t::RUNNING;
  std::string reason_;
  int64_t mode_request_ = 0;
  std::optional<supervise::ReinitDriver> reinit_;
  std::optional<supervise::ResumeKeeper> keeper_;
  std::optional<supervise::HangWatch> hang_watch_;  ///< frame-rate hangs; off with hang_after_ms: 0
  std::string last_reinit_state_, reinit_failed_;
  bool changed_ = true, done_ = false, safe_ = false, main_done_ = false, has_main_ = false;
  int rc_ = 0;
};

// The loggers' URL: the loop's, with a receive buffer of at least 32 MB (the
// kernel caps it at net.core.rmem_max), so that the socket holds what
// arrives while LCM's receive thread is not scheduled. (The records the
// loggers used to lose were dropped later, in LCM's per-subscription queue:
// see run.logger_queue_capacity below.)
std::string loggerUrl(const std::string& url) {
  constexpr long long kMin = 32LL << 20;
  const std::string key = "recv_buf_size=";
  const size_t k = url.find(key);
  if (k == std::string::npos) return url + (url.find('?') == std::string::npos ? "?" : "&") + key + std::to_string(kMin);
  const size_t end = url.find('&', k);
  const std::string v = url.substr(k + key.size(), end == std::string::npos ? std::string::npos : end - k - key.size());
  long long n = 0;
  try {
    n = std::stoll(v);
  } catch (const std::exception&) {
    n = 0;
  }
  if (n >= kMin) return url;
  return url.substr(0, k + key.size()) + std::to_string(kMin) + (end == std::string::npos ? "" : url.substr(end));
}

// --allowed-config-dir: the config decides which programs run (services[].argv),
// so a supervisor started by something else (a launcher, a web UI) can be
// told to accept only the folders an administrator owns.
bool configPathAllowed(const std::string& config_path, const std::vector<std::string>& allowed, std::string* why) {
  std::error_code ec;
  const fs::path cfg = fs::weakly_canonical(fs::absolute(config_path), ec);
  if (ec) {
    *why = "--config '" + config_path + "': cannot resolve: " + ec.message();
    return false;
  }
  std::string list;
  for (const std::string& d : allowed) {
    fs::path dir = fs::weakly_canonical(fs::absolute(d), ec);
    if (ec) continue;
    if (dir.filename().empty()) dir = dir.parent_path();  // "configs/"
    list += (list.empty() ? "" : ", ") + dir.string();
    const auto [end, _] = std::mismatch(dir.begin(), dir.end(), cfg.begin(), cfg.end());
    if (end == dir.end() && cfg != dir) return true;
  }
  *why = "--config '" + config_path + "' (" + cfg.string() + ") is outside the allowed config folders (" +
         (list.empty() ? "none resolvable" : list) + ", --allowed-config-dir)";
  return false;
}

int runSupervisor(int argc, char** argv) {
  CLI::App app{"stickies supervisor: starts the services of a config, keeps them alive, stops them together"};
  std::string config_path, level = "info", bin = selfDir();
  std::vector<std::string> sets;
  std::string host;
  std::vector<std::string> allowed_dirs;
  bool analyze = true, status = false, reinit = false;
  app.add_option("--config", config_path, "YAML config (configs/sim.yaml)");
  app.add_option("--allowed-config-dir", allowed_dirs,
                 "refuse a --config outside this folder (repeatable; symbolic links and .. resolved first)");
  app.add_option("--set", sets, "override a config key: key.sub=value (repeatable; passed to every service)");
  app.add_option("--bin-dir", bin, "where the stickies binaries are (default: next to this one)");
  app.add_option("--log-level", level, "trace, debug, info, warn, error, off");
  app.add_option("--host", host, "run only the services whose `host` is this name (and those without a host)");
  app.add_flag("!--no-analyze", analyze, "with run.out: do not run stickies-analyze at the end");
  app.add_flag("--reinit", reinit, "ask the supervisor that owns re-initialisation for one now (URL from --config, else the default)");
  app.add_flag("--status", status, "listen for a second on STICKIES_SUPERVISOR and print the live table (no --config: default URL)");
  app.set_version_flag("--version", "stickies-supervisor " STICKIES_VERSION);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  setupLogging(level, "supervisor");
  if (!config_path.empty() && !allowed_dirs.empty()) {
    std::string why;
    if (!configPathAllowed(config_path, allowed_dirs, &why)) {
      spdlog::error("supervisor: {}", why);
      return 2;
    }
  }
  if (status || reinit) {
    try {
      svc::LcmUrls urls;
      Channels ch;
      if (!config_path.empty()) {
        const Config root = svc::loadConfig(config_path, sets);
        urls = svc::parseLcmUrls(root);
        ch = parseChannels(root);
      }
      if (reinit) return requestReinit(urls.control, ch.mode_request);
      return printStatus(urls.control, ch.supervisor, 1.0);
    } catch (const std::exception& e) {
      spdlog::error("supervisor: {}", e.what());
      return 2;
    }
  }
  if (config_path.empty()) {
    spdlog::error("supervisor: --config is required (or --status)");
    return 2;
  }
  signal(SIGINT, onSupervisorSignal);
  signal(SIGTERM, onSupervisorSignal);
  signal(SIGPIPE, SIG_IGN);

  Config root;
  std::vector<ServiceSpec> specs;
  std::string out_dir;
  int logger_nice = -10;  // run.logger_nice, see the loggers below
  int logger_queue = 65536;  // run.logger_queue_capacity, see the loggers below
  svc::LcmUrls urls;
  Policy policy;
  Channels channels;
  std::optional<supervise::ReinitSettings> reinit_settings;
  try {
    root = svc::loadConfig(config_path, sets);
    specs = parseServices(root, bin);
    policy = parsePolicy(root);
    channels = parseChannels(root);
    std::erase_if(specs, [&](const ServiceSpec& s) { return !host.empty() && !s.host.empty() && s.host != host; });
    if (specs.empty()) throw ConfigError(root.where("services") + ": no service for host '" + host + "'");
    out_dir = root.sectionOr("run").get<std::string>("out", "");
    logger_nice = root.sectionOr("run").get<int>("logger_nice", logger_nice);
    if (logger_nice < -20 || logger_nice > 19)
      throw ConfigError(root.sectionOr("run").where("logger_nice") + ": must be in [-20, 19]");
    logger_queue = root.sectionOr("run").get<int>("logger_queue_capacity", logger_queue);
    if (logger_queue < 30)
      throw ConfigError(root.sectionOr("run").where("logger_queue_capacity") +
                        ": must be at least 30 (LCM's own per-subscription queue)");
    urls = svc::parseLcmUrls(root);
    // scripts/soak: what the supervisor publishes is counted like the services' (support/publish_counts.h).
    // With run.out, every process counts what it publishes (publish_counts_dir
    // defaults to OUT/publish_counts), so that stickies-analyze can say how
    // many records the log misses per channel (log.records_missing).
    std::string counts_dir = root.sectionOr("lcm").get<std::string>("publish_counts_dir", "");
    if (counts_dir.empty() && !out_dir.empty()) {
      counts_dir = (fs::absolute(out_dir) / "publish_counts").string();
      sets.push_back("lcm.publish_counts_dir=" + counts_dir);
      std::error_code ec;
      fs::remove_all(counts_dir, ec);  // the counts of an earlier run into the same folder
      fs::create_directories(counts_dir, ec);
      if (ec) throw std::runtime_error("cannot create '" + counts_dir + "': " + ec.message());
    }
    svc::PublishCounts::setProcessDefaults(counts_dir, "supervisor");
    const supervise::ReinitSettings rs = supervise::parseReinitSettings(root);
    if (rs.enabled && (rs.owner.empty() ? host.empty() : rs.owner == host)) reinit_settings = rs;
  } catch (const std::exception& e) {
    spdlog::error("supervisor: {}", e.what());
    return 2;
  }
  const std::string abs_config = fs::absolute(config_path).string();
  std::unique_ptr<svc::LcmEndpoint> lcm;
  try {
    lcm = std::make_unique<svc::LcmEndpoint>(urls.control);
  } catch (const std::exception& e) {
    spdlog::error("supervisor: {}", e.what());
    return 1;
  }
  std::string status_host = host;
  if (status_host.empty()) {
    char h[256] = {};
    gethostname(h, sizeof h - 1);
    status_host = h;
  }

  std::vector<supervise::ChildProcess> loggers;
  if (!out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) {
      spdlog::error("supervisor: cannot create run.out '{}': {}", out_dir, ec.message());
      return 2;
    }
    std::ofstream(fs::path(out_dir) / "config.yaml") << YAML::Dump(root.node()) << "\n";
    // -m: the default 100 MB of unwritten messages overflows with inline
    // frames on the control URL (123 MB/s at 400 Hz) on a loaded machine.
    const std::string logger = findOnPath(root.sectionOr("run").get<std::string>("logger", "lcm-logger"));
    loggers.emplace_back("logger", std::vector<std::string>{logger, "--lcm-url=" + loggerUrl(urls.control), "-f", "-q",
                                                            "-m", "4000", (fs::path(out_dir) / "loop.lcmlog").string()});
    loggers.emplace_back("bulk_logger", std::vector<std::string>{logger, "--lcm-url=" + loggerUrl(urls.bulk), "-f", "-q", "-m", "4000",
                                                                 (fs::path(out_dir) / "frames.lcmlog").string()});
    // run.logger_nice (-10): a logger scheduled sooner keeps its queue
    // shorter. Lowering the nice value needs root or CAP_SYS_NICE; without it
    // the loggers run at the supervisor's priority, and the deeper queue
    // below is what keeps the log complete.
    // run.logger_queue_capacity: LCM queues at most 30 messages per
    // subscription between its receive thread and lcm_handle(), then drops
    // them silently; lcm-logger never raises that, so a logger not scheduled
    // for ~11 ms of the loop's traffic lost records. The preload module
    // gives its subscription a deeper queue (services/lcm_queue).
    fs::path queue_module = fs::path(bin) / ".." / "lib" / "libstickies-lcm-queue.so";  // the build tree
    if (!fs::exists(queue_module))
      queue_module = fs::path(bin) / ".." / STICKIES_INSTALL_LIBDIR / "stickies" / "libstickies-lcm-queue.so";
    const bool have_module = fs::exists(queue_module);
    if (!have_module)
      spdlog::warn("supervisor: {} not found: lcm-logger keeps LCM's 30-message queue and may lose records under load",
                   queue_module.string());
    const char* preload = std::getenv("LD_PRELOAD");
    for (auto& l : loggers) {
      std::string err;
      l.setNice(logger_nice);
      if (have_module) {
        l.setEnv("LD_PRELOAD", fs::weakly_canonical(queue_module).string() +
                                   (preload && *preload ? std::string(":") + preload : std::string()));
        l.setEnv("STICKIES_LCM_QUEUE_CAPACITY", std::to_string(logger_queue));
      }
      if (!l.start(&err)) {
        spdlog::error("supervisor: {}", err);
        return 1;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // loggers subscribed before anyone publishes
  }

  std::vector<Child> children;
  children.reserve(specs.size());
  for (const ServiceSpec& s : specs) {
    std::vector<std::string> a = s.argv;
    a.insert(a.end(), {"--config", abs_config, "--name", s.name, "--log-level", level});
    for (const std::string& o : sets) a.insert(a.end(), {"--set", o});
    children.emplace_back(s, supervise::ChildProcess(s.name, a));
  }
  Supervisor sup(children, policy, channels, *lcm, status_host, reinit_settings);
  int rc = 1;
  if (sup.startAll()) rc = sup.run(g_stop);
  sup.stopAll();
  // The last messages (the final status above, the services' last words)
  // are still in flight or in the loggers' queues: give the loggers time to
  // write them before they are told to stop.
  if (!loggers.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (auto& l : loggers) {
    l.signalGroup(SIGINT);
    l.stop(3.0);
  }
  if (sup.safe()) spdlog::error("supervisor: exit {} (SAFE)", rc);
  if (!out_dir.empty() && analyze && sup.mainDone()) {
    std::vector<std::string> a = {bin + "/stickies-analyze", (fs::path(out_dir) / "loop.lcmlog").string(),
                                  "--config", abs_config, "--out", out_dir};
    for (const std::string& o : sets) a.insert(a.end(), {"--set", o});
    supervise::ChildProcess analyzer("analyze", a);
    std::string err;
    if (!analyzer.start(&err)) {
      spdlog::error("supervisor: {}", err);
      return 1;
    }
    while (!analyzer.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!analyzer.exitedCleanly()) {
      spdlog::error("supervisor: stickies-analyze failed ({})", analyzer.exitReason());
      rc = rc ? rc : 1;
    }
  }
  return g_stop.load() && rc == 0 ? 130 : rc;
}

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) { return stickies::runSupervisor(argc, argv); }
