// stickies-supervisor-test: the supervisor against real processes (ctest
// label "supervisor"). Each case writes its own config (fake children,
// tests/services/supervisor/fake_service.cpp) with its own LCM port, runs
// stickies-supervisor, watches STICKIES_SUPERVISOR (and STICKIES_MODE), acts
// on the children by pid, and checks what the supervisor did and how fast.
//
//   stickies-supervisor-test CASE --bin-dir DIR --work DIR --port P
//   CASE: kill9 | sigstop | crashloop | ignore_term | supervisor_kill | rest_for_one | bad_config | two_hosts | user_requests
//         | standby | standby_rest_for_one
//
// Measured times are printed ("measured: ..."); bounds are generous for a
// loaded 2-core VM.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "stickies/heartbeat_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/supervisor_t.hpp"
#include "support/lcm_node.h"

namespace fs = std::filesystem;
using namespace stickies;
using Clock = std::chrono::steady_clock;

namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define STICKIES_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define STICKIES_SANITIZED 1
#endif
#endif
// The waits, the startup grace and the bounds that include a process start
// are this many times longer in a sanitizer build (scripts/test --sanitize,
// --tsan): there a process takes 0.7 s to start instead of a few ms.
#ifdef STICKIES_SANITIZED
constexpr double kSlow = 4.0;
#else
constexpr double kSlow = 1.0;
#endif

int g_failures = 0;
void fail(const std::string& what) {
  ++g_failures;
  std::cout << "FAIL: " << what << std::endl;
}
void note(const std::string& what) { std::cout << what << std::endl; }
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A pid that is gone (or a zombie nobody reaped yet).
bool pidGone(pid_t pid) {
  if (pid <= 0) return true;
  if (kill(pid, 0) != 0 && errno == ESRCH) return true;
  const std::string stat = readFile("/proc/" + std::to_string(pid) + "/stat");
  const size_t p = stat.rfind(')');
  return p == std::string::npos || (p + 2 < stat.size() && (stat[p + 2] == 'Z' || stat[p + 2] == 'X'));
}

struct Harness {
  std::string bin, work, name;
  int port = 0;
  fs::path dir;
  std::string url;
  pid_t sup = -1;
  int status = 0;
  bool exited = false;
  std::unique_ptr<support::LcmEndpoint> lcm;
  supervisor_t last{};
  bool have_status = false;
  int blank_requests = 0;
  bool saw_safe = false;

  void setup() {
    dir = fs::path(work) / name;
    fs::create_directories(dir);
    url = "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0&recv_buf_size=4194304";
    lcm = std::make_unique<support::LcmEndpoint>(url);
    lcm->subscribe<supervisor_t>("STICKIES_SUPERVISOR", [this](const supervisor_t& m, int64_t) {
      last = m;
      have_status = true;
      if (m.state == supervisor_t::SAFE) saw_safe = true;
    });
    lcm->subscribe<stickies::mode_t>("STICKIES_MODE", [this](const stickies::mode_t& m, int64_t) {
      if (m.mode == stickies::mode_t::MODE_BLANK && m.source == "supervisor") ++blank_requests;
    });
  }

  /// services: YAML list entries; supervisor: YAML map body.
  fs::path writeConfig(const std::string& services, const std::string& supervisor) {
    const fs::path p = dir / "config.yaml";
    std::ofstream out(p);
    out << "lcm:\n  url: " << url << "\n  bulk_url: udpm://239.255.76.67:" << port + 1 << "?ttl=0\n";
    out << "supervisor: {" << supervisor << "}\n";
    out << "services:\n" << services;
    return p;
  }
  std::string fake() const { return bin + "/stickies-fake-service"; }

  void start(const fs::path& config) {
    const fs::path log = dir / "supervisor.log";
    sup = fork();
    if (sup == 0) {
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      const std::string b = bin + "/stickies-supervisor", c = config.string();
      execl(b.c_str(), b.c_str(), "--config", c.c_str(), "--no-analyze", static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  bool poll() {
    if (!exited && waitpid(sup, &status, WNOHANG) == sup) exited = true;
    return exited;
  }
  int rc() const { return exited && WIFEXITED(status) ? WEXITSTATUS(status) : -1; }
  std::string log() const { return readFile(dir / "supervisor.log"); }

  /// Pumps LCM until pred() or timeout; true when pred() held.
  bool waitFor(const std::function<bool()>& pred, double timeout_s) {
    const auto t0 = Clock::now();
    while (since(t0) < timeout_s * kSlow) {
      lcm->handle(5);
      if (pred()) return true;
      poll();
    }
    return pred();
  }
  const child_status_t* child(const std::string& n) const {
    for (const auto& c : last.children)
      if (c.name == n) return &c;
    return nullptr;
  }
  int32_t pidOf(const std::string& n) const {
    const auto* c = child(n);
    return c ? c->pid : 0;
  }
  bool running(const std::string& n) const {
    const auto* c = child(n);
    return c && c->state == child_status_t::RUNNING && c->pid > 0;
  }
  bool allRunning(const std::vector<std::string>& names) {
    for (const auto& n : names)
      if (!running(n)) return false;
    return true;
  }
  /// SIGTERM the supervisor, wait for it, check no child of `pids` is left.
  void finish(const std::vector<pid_t>& pids, int expect_rc = 130, double timeout_s = 15) {
    if (!poll()) kill(sup, SIGTERM);
    const auto t0 = Clock::now();
    while (!poll() && since(t0) < timeout_s * kSlow) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!exited) {
      fail("supervisor did not exit within " + std::to_string(timeout_s) + " s of SIGTERM");
      kill(sup, SIGKILL);
      waitpid(sup, &status, 0);
      exited = true;
    }
    if (expect_rc >= 0 && rc() != expect_rc)
      fail("supervisor exit " + std::to_string(rc()) + ", expected " + std::to_string(expect_rc));
    checkGone(pids);
  }
  void checkGone(const std::vector<pid_t>& pids) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    for (pid_t p : pids)
      if (!pidGone(p)) {
        fail("child pid " + std::to_string(p) + " outlived the supervisor: killed");
        kill(p, SIGKILL);
      }
  }
  void dumpLogOnFailure() const {
    if (g_failures) std::cout << "---- supervisor log ----\n" << log() << "------------------------" << std::endl;
  }
};

std::string svcLine(const std::string& name, const std::string& argv, const std::string& extra = "") {
  return "  - {name: " + name + ", argv: [" + argv + "]" + (extra.empty() ? "" : ", " + extra) + "}\n";
}

// Common child settings: quick heartbeats, short grace and liveness. Both
// are kSlow times longer under sanitizers: an ASan fake service needs 0.7 s
// to start on an idle core, and on a loaded one it missed 0.6 s of liveness.
const double kLiveness = 0.6 * kSlow;
const std::string kFast = "startup_grace_s: " + std::to_string(0.5 * kSlow) +
                          ", liveness_timeout_s: " + std::to_string(kLiveness) + ", shutdown_timeout_s: 1";

std::vector<pid_t> pidsOf(const Harness& h, const std::vector<std::string>& names) {
  std::vector<pid_t> out;
  for (const auto& n : names) out.push_back(h.pidOf(n));
  return out;
}

/// Kill `victim` with `sig`; wait for each of `renewed` to be RUNNING with a new pid. Returns seconds or -1.
double killAndWaitRestart(Harness& h, const std::string& victim, int sig, const std::vector<std::string>& renewed,
                          double timeout_s, std::map<std::string, pid_t>* old_out = nullptr) {
  std::map<std::string, pid_t> old;
  for (const auto& c : h.last.children) old[c.name] = c.pid;
  if (old_out) *old_out = old;
  const auto t0 = Clock::now();
  kill(old[victim], sig);
  const bool ok = h.waitFor(
      [&] {
        for (const auto& n : renewed) {
          const auto* c = h.child(n);
          if (!c || c->pid <= 0 || c->pid == old[n] ||
              (c->state != child_status_t::RUNNING && c->state != child_status_t::STARTING))
            return false;
        }
        return true;
      },
      timeout_s);
  const double dt = since(t0);
  if (!ok) {
    fail(victim + ": not restarted within " + std::to_string(timeout_s) + " s of signal " + std::to_string(sig));
    return -1;
  }
  if (!pidGone(old[victim])) fail(victim + ": old pid " + std::to_string(old[victim]) + " still there");
  return dt;
}

int caseKill9(Harness& h) {
  const std::string f = h.fake();
  h.start(h.writeConfig(svcLine("main", f + ", --exit-after, 60", "main: true, cpu_affinity: [0]") +
                            svcLine("a", f, kFast) + svcLine("b", f, kFast),
                        "strategy: one_for_one"));
  if (!h.waitFor([&] { return h.allRunning({"main", "a", "b"}); }, 15)) {
    fail("children not all RUNNING within 15 s");
    h.finish({});
    return 1;
  }
  // --status: the live table from another process.
  {
    const fs::path out = h.dir / "status.txt";
    const std::string cmd = h.bin + "/stickies-supervisor --status --config " + (h.dir / "config.yaml").string() +
                            " > " + out.string() + " 2>&1";
    const int r = std::system(cmd.c_str());
    const std::string s = readFile(out);
    note("--status output:\n" + s);
    if (r != 0 || s.find("RUNNING") == std::string::npos || s.find(" a ") == std::string::npos)
      fail("--status did not print the table");
  }
  double worst = 0;
  std::map<std::string, pid_t> old;
  for (int round = 0; round < 3; ++round) {
    const double dt = killAndWaitRestart(h, "a", SIGKILL, {"a"}, 5, &old);
    if (dt < 0) break;
    worst = std::max(worst, dt);
    note("measured: kill -9 -> new pid RUNNING in " + std::to_string(dt * 1e3) + " ms (round " +
         std::to_string(round + 1) + ")");
    if (h.pidOf("b") != old["b"]) fail("one_for_one restarted b too");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  if (worst > 2.0 * kSlow) fail("restart took " + std::to_string(worst) + " s (bound " + std::to_string(2.0 * kSlow) + " s)");
  const auto* a = h.child("a");
  if (!a || a->restarts != 3) fail("a: restarts " + std::to_string(a ? a->restarts : -1) + ", expected 3");
  if (a && a->last_exit.find("signal 9") == std::string::npos) fail("a: last_exit '" + (a ? a->last_exit : "") + "'");
  h.finish(pidsOf(h, {"main", "a", "b"}));
  return 0;
}

int caseSigstop(Harness& h) {
  const std::string f = h.fake();
  h.start(h.writeConfig(svcLine("main", f + ", --exit-after, 60", "main: true") + svcLine("a", f, kFast), ""));
  if (!h.waitFor([&] { return h.allRunning({"main", "a"}); }, 15)) {
    fail("children not all RUNNING within 15 s");
    h.finish({});
    return 1;
  }
  for (int round = 0; round < 2; ++round) {
    const double dt = killAndWaitRestart(h, "a", SIGSTOP, {"a"}, 5);
    if (dt < 0) break;
    note("measured: SIGSTOP -> detected, killed, new pid RUNNING in " + std::to_string(dt * 1e3) +
         " ms (liveness_timeout_s " + std::to_string(kLiveness) + ", heartbeat every 0.1 s)");
    if (dt > kLiveness + 1.0 * kSlow)
      fail("hang detection + restart took " + std::to_string(dt) + " s (bound " + std::to_string(kLiveness + 1.0 * kSlow) +
           " s)");
    const auto* a = h.child("a");
    if (!a || a->last_exit.find("hung") == std::string::npos) fail("a: last_exit '" + (a ? a->last_exit : "") + "'");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  h.finish(pidsOf(h, {"main", "a"}));
  return 0;
}

int caseFlat(Harness& h) {
  const std::string f = h.fake();
  // b's heartbeats arrive but its progress never moves while a's (its upstream) does: hung (rule b).
  h.start(h.writeConfig(svcLine("main", f + ", --exit-after, 60", "main: true") + svcLine("a", f, kFast) +
                            svcLine("b", f + ", --flat", kFast),
                        "strategy: one_for_one, max_restarts: 100"));
  if (!h.waitFor([&] { return h.allRunning({"main", "a", "b"}); }, 15)) {
    fail("children not all RUNNING within 15 s");
    h.finish({});
    return 1;
  }
  const pid_t b0 = h.pidOf("b");
  const auto t0 = Clock::now();
  if (!h.waitFor([&] { return h.pidOf("b") != b0 && h.pidOf("b") > 0; }, 6))
    fail("b (flat progress, upstream moving) was not restarted within 6 s");
  else
    note("measured: flat progress -> restarted after " + std::to_string(since(t0)) + " s (rule: 2 x liveness)");
  const auto* b = h.child("b");
  if (!b || b->last_exit.find("progress flat") == std::string::npos) fail("b: last_exit '" + (b ? b->last_exit : "") + "'");
  h.finish(pidsOf(h, {"main", "a", "b"}));
  return 0;
}

int caseCrashloop(Harness& h) {
  const std::string f = h.fake();
  const auto t0 = Clock::now();
  h.start(h.writeConfig(svcLine("main", f + ", --exit-after, 60", "main: true") +
                            svcLine("a", f + ", --crash-at-start, 1", kFast) + svcLine("p", f, kFast),
                        "max_restarts: 4, period_s: 10, backoff_initial_s: 0.05, backoff_max_s: 2"));
  if (!h.waitFor([&] { return h.poll(); }, 20)) fail("supervisor did not give up within 20 s");
  const double dt = since(t0);
  h.waitFor([] { return false; }, 0.2);  // late status / mode messages
  note("measured: crash loop (4 restarts allowed, backoff 0.05 s doubling) -> SAFE and exit in " + std::to_string(dt) + " s");
  if (h.rc() != 3) fail("exit " + std::to_string(h.rc()) + ", expected 3 (SAFE)");
  if (h.blank_requests == 0) fail("no MODE_BLANK request from the supervisor on STICKIES_MODE");
  if (!h.saw_safe) fail("no supervisor_t with state SAFE");
  const std::string log = h.log();
  if (log.find("SAFE") == std::string::npos || log.find("max_restarts=4") == std::string::npos)
    fail("the log does not say SAFE / max_restarts=4");
  // Backoff: 0.05 + 0.1 + 0.2 + 0.4 (+-20%) before the 5th failure.
  if (dt < 0.6) fail("gave up after " + std::to_string(dt) + " s: no backoff?");
  h.finish(pidsOf(h, {"main", "a", "p"}), 3);
  return 0;
}

int caseIgnoreTerm(Harness& h) {
  const std::string f = h.fake();
  h.start(h.writeConfig(svcLine("main", f + ", --exit-after, 60", "main: true") +
                            svcLine("stubborn", f + ", --ignore-term", "shutdown_timeout_s: 0.7"),
                        ""));
  if (!h.waitFor([&] { return h.allRunning({"main", "stubborn"}); }, 15)) {
    fail("children not all RUNNING within 15 s");
    h.finish({});
    return 1;
  }
  const pid_t p = h.pidOf("stubborn");
  const auto t0 = Clock::now();
  h.finish(pidsOf(h, {"main", "stubborn"}));
  const double dt = since(t0);
  note("measured: SIGTERM to the supervisor -> exit with the stubborn child SIGKILLed in " + std::to_string(dt) +
       " s (shutdown_timeout_s 0.7)");
  if (dt < 0.65) fail("stopped in " + std::to_string(dt) + " s: shutdown timeout not honoured?");
  if (dt > 0.7 + 3.0 * kSlow) fail("stop took " + std::to_string(dt) + " s");
  if (!pidGone(p)) fail("stubborn child survived");
  if (h.log().find("SIGKILL") == std::string::npos) fail("the log does not mention the SIGKILL");
  return 0;
}

int caseSupervisorKill(Harness& h) {
  const std::string f = h.fake();
  h.start(h.writeConfig(svcLine("main", f + ", --exit-after, 60", "main: true") +
                            svcLine("stubborn", f + ", --ignore-term", kFast) + svcLine("b", f, kFast),
                        ""));
  if (!h.waitFor([&] { return h.allRunning({"main", "stubborn", "b"}); }, 15)) {
    fail("children not all RUNNING within 15 s");
    h.finish({});
    return 1;
  }
  const std::vector<pid_t> pids = pidsOf(h, {"main", "stubborn", "b"});
  kill(h.sup, SIGKILL);
  waitpid(h.sup, &h.status, 0);
  h.exited = true;
  std::this_thread::sleep_for(std::chrono::seconds(1));
  for (pid_t p : pids)
    if (!pidGone(p)) fail("child " + std::to_string(p) + " outlived a SIGKILLed supervisor by 1 s");
  h.checkGone(pids);
  return 0;
}

int caseRestForOne(Harness& h) {
  const std::string f = h.fake();
  h.start(h.writeConfig(svcLine("main", f + ", --exit-after, 60", "main: true") + svcLine("a", f, kFast) +
                            svcLine("b", f, kFast) + svcLine("c", f, kFast),
                        "strategy: rest_for_one"));
  if (!h.waitFor([&] { return h.allRunning({"main", "a", "b", "c"}); }, 15)) {
    fail("children not all RUNNING within 15 s");
    h.finish({});
    return 1;
  }
  std::map<std::string, pid_t> old;
  const double dt = killAndWaitRestart(h, "b", SIGKILL, {"b", "c"}, 6, &old);
  if (dt >= 0) note("measured: kill -9 of b -> b and c RUNNING with new pids in " + std::to_string(dt * 1e3) + " ms");
  if (h.pidOf("a") != old["a"]) fail("a (before b) was restarted");
  if (h.pidOf("main") != old["main"]) fail("main was restarted");
  if (!pidGone(old["c"])) fail("c's old pid is still there");
  const auto* c = h.child("c");
  if (!c || c->restarts != 1) fail("c: restarts " + std::to_string(c ? c->restarts : -1) + ", expected 1");
  h.finish(pidsOf(h, {"main", "a", "b", "c"}));
  return 0;
}

/// The supervisor's waiting spare of `name` (its child with --standby and
/// --name NAME that is not the service's active, promoted process), or 0.
pid_t sparePidOf(const Harness& h, const std::string& name) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string d = e.path().filename().string();
    if (d.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string stat = readFile(e.path() / "stat");
    const size_t rp = stat.rfind(')');
    if (rp == std::string::npos) continue;
    std::istringstream rest(stat.substr(rp + 2));
    char state = 0;
    int ppid = 0;
    rest >> state >> ppid;
    if (ppid != h.sup || state == 'Z' || std::stol(d) == h.pidOf(name)) continue;
    std::string cmd = readFile(e.path() / "cmdline");
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    if (cmd.find(" --standby") != std::string::npos && cmd.find(" --name " + name + " ") != std::string::npos)
      return static_cast<pid_t>(std::stol(d));
  }
  return 0;
}

/// utime + stime of `pid` in clock ticks.
long cpuTicks(pid_t pid) {
  const std::string stat = readFile("/proc/" + std::to_string(pid) + "/stat");
  const size_t rp = stat.rfind(')');
  std::istringstream rest(rp == std::string::npos ? "" : stat.substr(rp + 2));
  std::string f;
  long ticks = 0;
  for (int k = 3; k <= 15 && rest >> f; ++k)
    if (k == 14 || k == 15) ticks += std::stol(f);
  return ticks;
}

/// What would deliver messages to `pid`: its UDP sockets bound to the LCM
/// `port`, and its links in a local bus's channel directories
/// (/dev/shm/stickies-bus-*/ch/CHANNEL/PID.N).
int subscriptionsOf(pid_t pid, int port) {
  std::set<std::string> inodes;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    std::error_code ec2;
    const std::string l = fs::read_symlink(e.path(), ec2).string();
    if (l.rfind("socket:[", 0) == 0) inodes.insert(l.substr(8, l.size() - 9));
  }
  int n = 0;
  std::istringstream udp(readFile("/proc/" + std::to_string(pid) + "/net/udp"));
  std::string line;
  std::getline(udp, line);  // header
  while (std::getline(udp, line)) {
    std::istringstream f(line);
    std::string sl, local, remote, st, queues, tr, retr, uid, timeout, inode;
    f >> sl >> local >> remote >> st >> queues >> tr >> retr >> uid >> timeout >> inode;
    const size_t colon = local.find(':');
    if (colon != std::string::npos && std::stoi(local.substr(colon + 1), nullptr, 16) == port && inodes.count(inode)) ++n;
  }
  const std::string mine = std::to_string(pid) + ".";
  for (const auto& bus : fs::directory_iterator("/dev/shm", ec)) {
    if (bus.path().filename().string().rfind("stickies-bus-", 0) != 0) continue;
    std::error_code ec2;
    for (const auto& ch : fs::directory_iterator(bus.path() / "ch", ec2)) {
      std::error_code ec3;
      for (const auto& link : fs::directory_iterator(ch.path(), ec3))
        if (link.path().filename().string().rfind(mine, 0) == 0) ++n;
    }
  }
  return n;
}

/// Standby on for "a": a spare waits (asleep, no CPU, no socket, no
/// heartbeat), kill -9 of a promotes exactly that process, a new spare
/// follows, a spare's own death is replaced without touching a, and the
/// spares go with the supervisor. `rest_for_one`: b (after a, standby too)
/// is stopped and replaced by its spare as well.
int caseStandby(Harness& h, bool rest_for_one) {
  const std::string f = h.fake();
  std::map<pid_t, std::string> heartbeat_pids;  // every pid heard, and as which service
  h.lcm->subscribe<heartbeat_t>("STICKIES_HEARTBEAT",
                                [&](const heartbeat_t& m, int64_t) { heartbeat_pids[m.pid] = m.service; });
  h.start(h.writeConfig(svcLine("main", f + ", --exit-after, 60", "main: true") + svcLine("a", f, kFast) +
                            svcLine("b", f, kFast),
                        std::string("strategy: ") + (rest_for_one ? "rest_for_one, standby: [a, b]" : "one_for_one, standby: [a]")));
  const std::vector<std::string> with_spare = rest_for_one ? std::vector<std::string>{"a", "b"} : std::vector<std::string>{"a"};
  const auto sparesUp = [&] {
    for (const auto& n : with_spare)
      if (sparePidOf(h, n) == 0) return false;
    return true;
  };
  const auto waiting = [&](const std::string& n, size_t count) {  // the spares' "waiting" log lines
    const std::string log = h.log(), line = n + ": standby: loaded, waiting";
    size_t k = 0;
    for (size_t p = log.find(line); p != std::string::npos; p = log.find(line, p + 1)) ++k;
    return k >= count;
  };
  if (!h.waitFor([&] { return h.allRunning({"main", "a", "b"}) && sparesUp() && waiting("a", 1); }, 15)) {
    fail("children and spares not all up within 15 s");
    h.finish({});
    return 1;
  }
  if (!rest_for_one && sparePidOf(h, "b") != 0) fail("b has a spare without standby");
  std::map<std::string, pid_t> spare;
  for (const auto& n : with_spare) spare[n] = sparePidOf(h, n);
  // Waiting: no CPU over 0.3 s (heartbeats of the others go on meanwhile), no socket, never heard.
  const long before = cpuTicks(spare["a"]);
  h.waitFor([] { return false; }, 0.3);
  const long after = cpuTicks(spare["a"]);
  const int subs = subscriptionsOf(spare["a"], h.port), active_subs = subscriptionsOf(h.pidOf("a"), h.port);
  note("spare of a: pid " + std::to_string(spare["a"]) + ", cpu ticks " + std::to_string(before) + " -> " +
       std::to_string(after) + ", subscriptions " + std::to_string(subs) + " (the active a: " +
       std::to_string(active_subs) + ")");
  if (after != before) fail("the waiting spare used CPU");
  if (subs != 0) fail("the waiting spare has " + std::to_string(subs) + " ways to be sent messages");
  if (active_subs == 0) fail("no subscription seen of the active a either: the check sees nothing");
  for (const auto& [n, p] : spare)
    if (heartbeat_pids.count(p)) fail("the spare of " + n + " published a heartbeat before promotion");
  std::map<std::string, pid_t> old;
  const std::vector<std::string> renewed = rest_for_one ? std::vector<std::string>{"a", "b"} : std::vector<std::string>{"a"};
  const double dt = killAndWaitRestart(h, "a", SIGKILL, renewed, 5, &old);
  if (dt >= 0) note("measured: kill -9 of a -> the spare RUNNING as a in " + std::to_string(dt * 1e3) + " ms");
  for (const auto& n : renewed)
    if (h.pidOf(n) != spare[n])
      fail(n + ": pid " + std::to_string(h.pidOf(n)) + " is not its spare's " + std::to_string(spare[n]));
  if (!rest_for_one && h.pidOf("b") != old["b"]) fail("one_for_one restarted b too");
  if (!pidGone(old["b"]) && rest_for_one) fail("rest_for_one left b's old process");
  const auto* a = h.child("a");
  if (!a || a->restarts != 1) fail("a: restarts " + std::to_string(a ? a->restarts : -1) + ", expected 1");
  // The promoted spare is heard as a, the old process is gone: one publisher per name.
  if (!h.waitFor([&] { return heartbeat_pids.count(spare["a"]) && h.allRunning({"a", "b"}); }, 3))
    fail("the promoted spare's heartbeat was not heard");
  else if (heartbeat_pids[spare["a"]] != "a") fail("the promoted spare is heard as '" + heartbeat_pids[spare["a"]] + "'");
  // Its first publish made its subscriptions (the heartbeat was that publish).
  if (subscriptionsOf(spare["a"], h.port) == 0) fail("the promoted spare did not subscribe");
  // A new spare comes once the takeover is done.
  pid_t next = 0;
  if (!h.waitFor([&] { return (next = sparePidOf(h, "a")) != 0 && next != spare["a"] && waiting("a", 2); }, 5))
    fail("no new spare of a");
  // The spare's own death: replaced, a untouched.
  if (next) {
    const pid_t a_pid = h.pidOf("a");
    kill(next, SIGKILL);
    pid_t third = 0;
    if (!h.waitFor([&] { return (third = sparePidOf(h, "a")) != 0 && third != next; }, 5))
      fail("the dead spare was not replaced");
    if (h.pidOf("a") != a_pid || !h.running("a")) fail("the spare's death touched a");
    if (h.child("a") && h.child("a")->restarts != 1) fail("the spare's death counted as a restart of a");
  }
  std::vector<pid_t> all = pidsOf(h, {"main", "a", "b"});
  for (const auto& n : with_spare) all.push_back(sparePidOf(h, n));
  h.finish(all);
  if (h.log().find("promoted the spare of a") == std::string::npos) fail("the log does not say the spare was promoted");
  return 0;
}

int caseBadConfig(Harness& h) {
  const std::string f = h.fake();
  const auto t0 = Clock::now();
  h.start(h.writeConfig(svcLine("main", f + ", --exit-after, 60", "main: true") +
                            svcLine("a", f + ", --crash-at-start, 2", kFast),
                        ""));
  if (!h.waitFor([&] { return h.poll(); }, 10)) fail("supervisor did not stop within 10 s");
  note("measured: exit code 2 -> run stopped in " + std::to_string(since(t0)) + " s");
  if (h.rc() != 1) fail("exit " + std::to_string(h.rc()) + ", expected 1");
  if (h.log().find("code 2") == std::string::npos) fail("the log does not explain the exit code 2");
  h.finish(pidsOf(h, {"main", "a"}), 1);
  // An unknown key in a services entry: exit 2, the message names the file and the key.
  const fs::path cfg = h.writeConfig(svcLine("main", f, "main: true, restarts: 3"), "");
  h.exited = false;
  h.start(cfg);
  if (!h.waitFor([&] { return h.poll(); }, 10)) fail("supervisor did not stop on an unknown key");
  const std::string log = h.log();
  if (h.rc() != 2 || log.find("config.yaml: services[0].restarts: unknown key") == std::string::npos)
    fail("unknown key: exit " + std::to_string(h.rc()) + ", log: " + log);
  // A failover policy that is neither safe nor takeover: exit 2, the key named.
  h.exited = false;
  h.start(h.writeConfig(svcLine("main", f, "main: true"), "reinit: {on_owner_lost: elect}"));
  if (!h.waitFor([&] { return h.poll(); }, 10)) fail("supervisor did not stop on a bad on_owner_lost");
  const std::string log2 = h.log();
  if (h.rc() != 2 ||
      log2.find("config.yaml: supervisor.reinit.on_owner_lost: must be safe or takeover, not 'elect'") == std::string::npos)
    fail("bad on_owner_lost: exit " + std::to_string(h.rc()) + ", log: " + log2);
  return 0;
}

/// Runs `argv` to completion; its stdout + stderr.
std::string runCapture(const std::vector<std::string>& argv, int* rc) {
  int fds[2];
  if (pipe(fds) != 0) return "";
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    close(fds[0]);
    std::vector<char*> a;
    for (const auto& x : argv) a.push_back(const_cast<char*>(x.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
  close(fds[1]);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<size_t>(n));
  close(fds[0]);
  int st = 0;
  waitpid(pid, &st, 0);
  *rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

/// Two supervisors on one machine, one per host name, sharing one config:
/// each runs its share, they see each other's status, only the configured
/// owner runs re-initialisation (and answers --reinit), and one dying does
/// not touch the other's children.
int caseTwoHosts(Harness& h) {
  const std::string f = h.fake();
  const fs::path cfg = h.writeConfig(svcLine("main", f + ", --exit-after, 60", "main: true, host: hostA") +
                                         svcLine("a", f, std::string(kFast) + ", host: hostA") +
                                         svcLine("b", f, std::string(kFast) + ", host: hostB"),
                                     "reinit: {owner: hostA}");
  std::map<std::string, supervisor_t> by_host;
  int init_requests = 0;
  h.lcm->subscribe<supervisor_t>("STICKIES_SUPERVISOR",
                                 [&](const supervisor_t& m, int64_t) { by_host[m.host] = m; });
  h.lcm->subscribe<stickies::mode_t>("STICKIES_MODE", [&](const stickies::mode_t& m, int64_t) {
    if (m.mode == stickies::mode_t::MODE_INIT && m.source == "supervisor" && m.request_id > 0) ++init_requests;
  });
  const std::string sup = h.bin + "/stickies-supervisor", c = cfg.string();
  auto startHost = [&](const std::string& host, const fs::path& log) {
    const pid_t pid = fork();
    if (pid == 0) {
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      execl(sup.c_str(), sup.c_str(), "--config", c.c_str(), "--no-analyze", "--host", host.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    return pid;
  };
  h.sup = startHost("hostA", h.dir / "supervisor.log");
  const pid_t sup_b = startHost("hostB", h.dir / "supervisor_b.log");
  auto childRunning = [&](const std::string& host, const std::string& name) {
    const auto it = by_host.find(host);
    if (it == by_host.end()) return false;
    for (const auto& ch : it->second.children)
      if (ch.name == name && ch.state == child_status_t::RUNNING && ch.pid > 0) return true;
    return false;
  };
  if (!h.waitFor([&] { return childRunning("hostA", "main") && childRunning("hostA", "a") && childRunning("hostB", "b"); },
                 15)) {
    fail("the two supervisors did not both report their children RUNNING within 15 s");
  } else {
    const supervisor_t& A = by_host["hostA"];
    const supervisor_t& B = by_host["hostB"];
    if (A.num_children != 2 || B.num_children != 1)
      fail("shares: hostA runs " + std::to_string(A.num_children) + " (want 2), hostB " +
           std::to_string(B.num_children) + " (want 1)");
    if (!A.reinit_owner || B.reinit_owner) fail("re-init owner: want hostA only");
    if (A.reinit_state != "INIT") fail("hostA re-init state '" + A.reinit_state + "', expected INIT (start-up)");
    // --status from a third process prints both tables.
    int rc = 0;
    const std::string st = runCapture({sup, "--status", "--config", c}, &rc);
    if (rc != 0 || st.find("supervisor host hostA") == std::string::npos ||
        st.find("supervisor host hostB") == std::string::npos || st.find("re-init: INIT") == std::string::npos)
      fail("--status (exit " + std::to_string(rc) + ") does not show both hosts and the re-init line:\n" + st);
    // --reinit: the owner (only) turns it into a MODE_INIT request of its own.
    const std::string rq = runCapture({sup, "--reinit", "--config", c}, &rc);
    if (rc != 0) fail("--reinit exit " + std::to_string(rc) + ": " + rq);
    if (!h.waitFor([&] { return init_requests >= 1; }, 5)) fail("no MODE_INIT request after --reinit");
    h.waitFor([] { return false; }, 0.5);  // a second one would come now
    if (init_requests != 1) fail(std::to_string(init_requests) + " MODE_INIT requests, expected 1 (the owner's)");
    if (!h.waitFor([&] { return by_host["hostA"].reinit_attempt == 1 && by_host["hostA"].reinit_request_id > 0; }, 3))
      fail("hostA's status does not show re-init attempt 1");
    const std::string log_b = readFile(h.dir / "supervisor_b.log");
    if (log_b.find("re-initialisation requested") != std::string::npos) fail("hostB acted on --reinit");
    note("two supervisors: hostA (owner) and hostB seen, --status shows both, --reinit -> 1 request by hostA");
    // hostB dies: hostA's children keep their pids; hostB's child goes with it.
    const pid_t a_pid = h.pidOf("a"), b_child = [&] {
      for (const auto& ch : by_host["hostB"].children)
        if (ch.name == "b") return static_cast<pid_t>(ch.pid);
      return pid_t{0};
    }();
    const int32_t a_before = [&] {
      for (const auto& ch : by_host["hostA"].children)
        if (ch.name == "a") return ch.pid;
      return 0;
    }();
    (void)a_pid;
    kill(sup_b, SIGKILL);
    waitpid(sup_b, nullptr, 0);
    h.waitFor([] { return false; }, 1.0);
    if (b_child > 0 && !pidGone(b_child)) {
      fail("hostB's child outlived its supervisor");
      kill(b_child, SIGKILL);
    }
    int32_t a_after = 0;
    for (const auto& ch : by_host["hostA"].children)
      if (ch.name == "a") a_after = ch.pid;
    if (a_after != a_before || a_before == 0) fail("hostA's child a changed when hostB died");
  }
  kill(sup_b, SIGKILL);
  waitpid(sup_b, nullptr, WNOHANG);
  std::vector<pid_t> pids;
  for (const auto& ch : by_host["hostA"].children) pids.push_back(ch.pid);
  h.finish(pids);
  return 0;
}

/// `stickies-supervisor --stop / --start / --restart NAME` against a running
/// supervisor: a stopped child stays stopped (no restart, no liveness kill)
/// while the others run on; start and restart give it a new pid; the main
/// service is refused.
int caseUserRequests(Harness& h) {
  const std::string f = h.fake();
  const fs::path cfg = h.writeConfig(svcLine("main", f + ", --exit-after, 60", "main: true") + svcLine("a", f, kFast) +
                                         svcLine("b", f, kFast),
                                     "");
  h.start(cfg);
  if (!h.waitFor([&] { return h.allRunning({"main", "a", "b"}); }, 15)) {
    fail("children not running");
    return 0;
  }
  const std::string sup = h.bin + "/stickies-supervisor";
  const auto ask = [&](const char* flag, const std::string& name, int want_rc) {
    int rc = -1;
    const auto t0 = Clock::now();
    const std::string out = runCapture({sup, "--config", cfg.string(), flag, name}, &rc);
    note("measured: " + std::string(flag) + " " + name + " answered in " + std::to_string(since(t0)) + " s: " + out);
    if (rc != want_rc) fail(std::string(flag) + " " + name + ": exit " + std::to_string(rc) + ", expected " +
                            std::to_string(want_rc) + "; output: " + out);
  };
  const pid_t a0 = h.pidOf("a"), b0 = h.pidOf("b");
  ask("--stop", "a", 0);
  // Stopped, and left alone: 3 liveness timeouts later it is still stopped, b still runs the same pid.
  h.waitFor([] { return false; }, 3 * kLiveness);
  const auto* a = h.child("a");
  if (!a || a->state != child_status_t::STOPPED || a->pid != 0) fail("a is not STOPPED after --stop");
  if (!pidGone(a0)) fail("a's process is still there after --stop");
  if (h.pidOf("b") != b0 || !h.running("b")) fail("b was touched by a's stop");
  ask("--start", "a", 0);
  if (!h.waitFor([&] { return h.running("a") && h.pidOf("a") != a0; }, 5)) fail("a not running again after --start");
  ask("--restart", "b", 0);
  if (!h.waitFor([&] { return h.running("b") && h.pidOf("b") != b0; }, 5)) fail("b not restarted by --restart");
  if (!pidGone(b0)) fail("b's old process is still there after --restart");
  ask("--stop", "main", 1);  // refused: the main service ends the run
  if (!h.running("main")) fail("main stopped by a refused --stop");
  ask("--stop", "nosuch", 1);
  if (h.log().find("asks to stop main: main is the main service") == std::string::npos)
    fail("the log does not say why --stop main was refused");
  h.finish(pidsOf(h, {"main", "a", "b"}));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"supervisor tests with real processes"};
  std::string which;
  Harness h;
  app.add_option("case", which, "kill9 | sigstop | flat | crashloop | ignore_term | supervisor_kill | rest_for_one | bad_config | two_hosts | user_requests | standby | standby_rest_for_one")
      ->required();
  app.add_option("--bin-dir,--bin", h.bin, "directory of stickies-supervisor and stickies-fake-service (--bin: the old name)")->required();
  app.add_option("--work", h.work, "output directory")->required();
  app.add_option("--port", h.port, "LCM port of this case")->required();
  CLI11_PARSE(app, argc, argv);
  signal(SIGPIPE, SIG_IGN);
  h.name = which;
  h.setup();
  const std::map<std::string, std::function<int(Harness&)>> cases = {
      {"kill9", caseKill9},          {"sigstop", caseSigstop},
      {"flat", caseFlat},            {"crashloop", caseCrashloop},
      {"ignore_term", caseIgnoreTerm}, {"supervisor_kill", caseSupervisorKill},
      {"rest_for_one", caseRestForOne}, {"bad_config", caseBadConfig},
      {"two_hosts", caseTwoHosts},   {"user_requests", caseUserRequests},
      {"standby", [](Harness& x) { return caseStandby(x, false); }},
      {"standby_rest_for_one", [](Harness& x) { return caseStandby(x, true); }}};
  const auto it = cases.find(which);
  if (it == cases.end()) {
    std::cerr << "unknown case " << which << "\n";
    return 2;
  }
  it->second(h);
  if (!h.exited) h.finish({}, -1);
  h.dumpLogOnFailure();
  std::cout << (g_failures ? "FAILED" : "PASSED") << " supervisor." << which << std::endl;
  return g_failures ? 1 : 0;
}
