// stickies-loop-run: the closed-loop integration tests (ctest label "loop").
// Runs the real processes through stickies-supervisor in lock-step, then
// stickies-analyze (no figures), and checks report.json.
//
//   stickies-loop-run run         --name N --instance I [bounds] [--set K=V]...
//   stickies-loop-run determinism --name N --instance I [--set K=V]...
//   stickies-loop-run bad-config  --name N --instance I --expect TEXT... [--set K=V]...
//   stickies-loop-run recover     --name N --instance I --event leave|jump [bounds]
//   stickies-loop-run takeover    --name N --instance I --victim SERVICE
//   stickies-loop-run outage      --name N --instance I --victim SERVICE --at-frame F --outage-frames D
//
// recover: the sheet rests, then at --event-at-s it leaves the camera's view
// (and comes back --away-s later) or jumps by --jump-mm; the supervisor must
// re-initialise (or the loop follow) and the alignment be good again within
// --max-recovery-s of the moment the sheet is visible again / jumped.
//
// takeover: supervisor.standby on; once the loop tracks and the victim's
// spare waits, the victim is killed with SIGKILL; the supervisor must promote exactly that
// spare, which listens under the victim's name, and the loop must track
// and be aligned again on the last frames of the run.
//
// outage: rig.outage (rig/lockstep_outage.h): the victim is frozen before
// frame F, the sheet moves on for D frames, then it is killed and the
// supervisor's takeover completes with the simulated clock stopped. Every
// frame from F on is checked: init patterns (--max-init-frames, of them markers
// --max-marker-frames; both 0 unless given), at most --max-shown-from-event
// misaligned content frames, and aligned (TRACK content, fiducial tracked,
// true error < 2 px) on every frame from F + --max-aligned-after-frames to
// the end.
//
// Every test has its own name and run.instance I (its LCM ports and shm
// rings, util/run_instance.h), output in --work/N. So tests can run in
// parallel. After every supervisor run no process whose command line carries
// the test's run.instance may be left (the supervisor passes its --set
// options to every child); leftovers are killed by pid and fail the test.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "util/config.h"
#include "util/run_instance.h"
#include "util/stats.h"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

int g_failures = 0;

void fail(const std::string& what) {
  ++g_failures;
  std::cout << "FAIL: " << what << "\n";
}
void note(const std::string& what) { std::cout << what << "\n"; }

struct Options {
  std::string bin, config, work, name;
  std::vector<std::string> overlays;  ///< more configs merged over `config`, in order (--overlay)
  int instance = 0;
  double timeout_s = 150.0;
  double duration_s = 1.0;
  std::vector<std::string> sets;
  // run bounds
  double min_tracked_fraction = 0.9;
  int64_t max_dropped = 0, max_lost = 0, max_misaligned_shown = 0;
  double max_p95 = -1, max_p50 = -1, max_tracking_rms = -1;
  bool lossy_log = false;  ///< the log may miss messages (inline pixels on the logged control URL)
  bool no_sim_metadata = false;  ///< every STICKIES_FRAME has sim_time_us = -1 (the twin)
  // bad-config
  std::vector<std::string> expect;
  double max_seconds = 15.0;
  // recover
  std::string event = "leave";
  double event_at_s = 1.0, away_s = 0.5, jump_mm = 30.0, max_recovery_s = 0.05, hold_s = 0.1;
  double circle_hz = 0.0, circle_mm = 20.0;  ///< the sheet moves on this circle all along (0 Hz: rests)
  int64_t max_shown_from_event = -1;  ///< misaligned content frames allowed from the event on (-1: not checked)
  int64_t max_marker_frames_once_visible = -1;  ///< ARUCO / ARUCO_INV frames allowed once the sheet is back (-1: not checked)
  double max_p50_shift = -1;          ///< |alignment p50 after - before| bound, px: the same sheet points (-1: off)
  double max_allocs_per_frame = -1;   ///< heap allocations per frame of each pipeline service, steady state (-1: off)
  bool expect_reinit = true;
  bool expect_failed = false;
  // takeover, outage
  std::string victim = "controller";
  int64_t at_frame = 400, outage_frames = 8;
  int64_t max_aligned_after_frames = 20;  ///< outage: aligned on every frame from F + this on
  int64_t max_marker_frames = 0;          ///< outage: ARUCO / ARUCO_INV frames allowed from F on
  int64_t max_init_frames = 0;            ///< outage: init pattern frames (WHITE, BLACK, markers) allowed from F on
};

std::string instanceSet(const Options& o) { return std::string(stickies::kRunInstanceKey) + "=" + std::to_string(o.instance); }
/// What identifies this test's processes: the run.instance option as a whole argument.
std::string processTag(const Options& o) { return instanceSet(o) + " "; }

/// The --set options every run of this test gets: its own ports and rings (run.instance), duration.
std::vector<std::string> isolation(const Options& o) {
  return {instanceSet(o), "run.duration_s=" + std::to_string(o.duration_s)};
}

struct Result {
  int status = -1;  // waitpid status
  bool timed_out = false;
  double seconds = 0;
  std::string output;  // stdout + stderr
  bool exitedWith(int code) const { return !timed_out && WIFEXITED(status) && WEXITSTATUS(status) == code; }
  std::string describe() const {
    if (timed_out) return "timed out";
    if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
    if (WIFSIGNALED(status)) return "signal " + std::to_string(WTERMSIG(status));
    return "?";
  }
};

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string tail(const std::string& s, size_t n = 4000) { return s.size() > n ? "..." + s.substr(s.size() - n) : s; }

/// fork + execv with output to `log`; SIGTERM at the timeout, SIGKILL 20 s later.
Result runProcess(const std::vector<std::string>& argv, const fs::path& log, double timeout_s) {
  Result r;
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) {
    perror("fork");
    std::exit(2);
  }
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    std::vector<char*> a;
    for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    perror("execv");
    _exit(127);
  }
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  bool termed = false;
  for (;;) {
    const pid_t w = waitpid(pid, &r.status, WNOHANG);
    if (w == pid) break;
    const double e = elapsed();
    if (!termed && e > timeout_s) {
      r.timed_out = true;
      termed = true;
      kill(pid, SIGTERM);
    } else if (termed && e > timeout_s + 20.0) {
      kill(pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r.seconds = elapsed();
  r.output = readFile(log);
  return r;
}

/// Processes (other than this one) whose command line contains `tag`.
std::vector<std::pair<pid_t, std::string>> processesWith(const std::string& tag) {
  std::vector<std::pair<pid_t, std::string>> out;
  const pid_t self = getpid();
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string n = e.path().filename().string();
    if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(n));
    if (pid == self) continue;
    std::string cmd = readFile(e.path() / "cmdline");
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    if (cmd.find(tag) != std::string::npos) out.emplace_back(pid, cmd);
  }
  return out;
}

/// Fails for, and kills, any process of this test still running.
void checkNoLeftovers(const Options& o) {
  // The supervisor reaps its children before it exits; allow a moment for
  // anything reparented to finish.
  std::vector<std::pair<pid_t, std::string>> left;
  for (int i = 0; i < 25; ++i) {
    left = processesWith(processTag(o));
    if (left.empty()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (const auto& [pid, cmd] : left) {
    fail("process left behind: pid " + std::to_string(pid) + ": " + cmd.substr(0, 200));
    kill(pid, SIGKILL);
  }
}

/// `--config FILE` for the loop config and each overlay, as the supervisor and stickies-analyze take them.
std::vector<std::string> configArgs(const Options& o) {
  std::vector<std::string> a = {"--config", o.config};
  for (const std::string& f : o.overlays) a.insert(a.end(), {"--config", f});
  return a;
}

/// The shm rings of this test's instance, as the services resolve them.
void removeRings(const Options& o) {
  try {
    std::vector<std::string> files = {o.config};
    files.insert(files.end(), o.overlays.begin(), o.overlays.end());
    stickies::Config c = stickies::Config::load(files);
    for (const std::string& s : o.sets) c.applyOverride(s);
    c.applyOverride(instanceSet(o));
    std::error_code ec;
    for (const char* key : {"transport.ring", "rig.camera_ring"})
      if (c.has(key)) fs::remove("/dev/shm" + c.get<std::string>(key), ec);
  } catch (const stickies::ConfigError& e) {
    fail(std::string("cannot resolve the rings to remove: ") + e.what());
  }
}

/// One supervised run into `out`, then stickies-analyze; the report (null on failure).
/// `expect_rc`: the supervisor's exit code (3 = SAFE); with a non-zero one
/// no analysis is run and an empty object is returned.
json loopRun(const Options& o, const fs::path& out, const std::vector<std::string>& extra, int expect_rc = 0,
             std::string* log = nullptr) {
  fs::remove_all(out);
  fs::create_directories(out);
  std::vector<std::string> sets = isolation(o);
  sets.push_back("run.out=" + out.string());
  sets.insert(sets.end(), o.sets.begin(), o.sets.end());
  sets.insert(sets.end(), extra.begin(), extra.end());
  std::vector<std::string> argv = {o.bin + "/stickies-supervisor", "--no-analyze"};
  for (const std::string& a : configArgs(o)) argv.push_back(a);
  for (const std::string& s : sets) argv.insert(argv.end(), {"--set", s});
  std::string cmdline;
  for (const std::string& a : argv) cmdline += a + " ";
  note("run: " + cmdline);
  const Result r = runProcess(argv, out / "supervisor.log", o.timeout_s);
  note("supervisor: " + r.describe() + " after " + std::to_string(r.seconds) + " s");
  checkNoLeftovers(o);
  if (log) *log = r.output;
  if (!r.exitedWith(expect_rc)) {
    fail("supervisor " + r.describe() + " (expected exit " + std::to_string(expect_rc) + "); log:\n" + tail(r.output));
    return nullptr;
  }
  // Exit 3 (SAFE after a failed re-initialisation) is still analysed: what
  // the loop showed meanwhile is what such a test checks.
  if (expect_rc != 0 && expect_rc != 3) return json::object();
  std::vector<std::string> a = {o.bin + "/stickies-analyze", (out / "loop.lcmlog").string(), "--out", out.string(),
                                "--no-plot"};
  for (const std::string& c : configArgs(o)) a.push_back(c);
  for (const std::string& s : sets) a.insert(a.end(), {"--set", s});
  const Result an = runProcess(a, out / "analyze.log", 120.0);
  if (!an.exitedWith(0)) {
    fail("stickies-analyze " + an.describe() + "; log:\n" + tail(an.output));
    return nullptr;
  }
  try {
    return json::parse(readFile(out / "report.json"));
  } catch (const std::exception& e) {
    fail(std::string("report.json: ") + e.what());
    return nullptr;
  }
}

double num(const json& j) { return j.is_number() ? j.get<double>() : NAN; }

void summarise(const json& r) {
  note("report: frames " + r["frames"].dump() + ", tracking phase " + r["tracking_phase_frames"].dump() +
       ", tracked " + r["tracked_frames"].dump() + ", misaligned shown " + r["misaligned_shown_frames"].dump() +
       ", log records missing " + r["log"]["records_missing_total"].dump() + ", dropped " +
       r["dropped_frames"].dump() + ", lost " + r["lost_frames"].dump() + ", reinit " + r["reinit_frames"].dump() +
       ", alignment p50 " + r["alignment_rms_px"]["p50"].dump() + " p95 " + r["alignment_rms_px"]["p95"].dump() +
       " max " + r["alignment_rms_px"]["max"].dump() + ", tracking surface p95 " +
       r["tracking_rms_px"]["surface"]["p95"].dump() + " fiducial p95 " +
       r["tracking_rms_px"]["fiducial"]["p95"].dump());
}

/// The twin: no pipeline service saw the simulator's metadata, so every
/// frame capture published has sim_time_us = -1 (and there were frames).
void checkNoSimMetadata(const Options& o, const json& r) {
  if (!o.no_sim_metadata) return;
  const int64_t captured = r.value("captured_frames", int64_t{-1});
  const int64_t with_sim = r.value("frames_with_sim_time", int64_t{-1});
  note("frames captured " + std::to_string(captured) + ", with the simulator's time " + std::to_string(with_sim));
  if (captured <= 0) fail("no STICKIES_FRAME in the log");
  if (with_sim != 0) fail(std::to_string(with_sim) + " STICKIES_FRAME carry sim_time_us != -1: simulator metadata reached the pipeline");
}

void checkBounds(const Options& o, const json& r) {
  summarise(r);
  checkNoSimMetadata(o, r);
  const int64_t expect_frames = std::llround(o.duration_s * 400.0);
  const int64_t frames = r.value("frames", int64_t{0});
  if (frames != expect_frames)
    fail("frames " + std::to_string(frames) + ", expected " + std::to_string(expect_frames) + " (duration x 400 Hz)");
  if (!r.value("has_truth", false)) fail("no ground truth in the log");
  const int64_t tracked = r.value("tracked_frames", int64_t{0});
  if (static_cast<double>(tracked) < o.min_tracked_fraction * static_cast<double>(frames))
    fail("tracked_frames " + std::to_string(tracked) + " < " + std::to_string(o.min_tracked_fraction) + " of " +
         std::to_string(frames));
  if (r.value("dropped_frames", int64_t{-1}) > o.max_dropped || r.value("dropped_frames", int64_t{-1}) < 0)
    fail("dropped_frames " + r["dropped_frames"].dump() + " > " + std::to_string(o.max_dropped));
  if (r.value("lost_frames", int64_t{-1}) > o.max_lost || r.value("lost_frames", int64_t{-1}) < 0)
    fail("lost_frames " + r["lost_frames"].dump() + " > " + std::to_string(o.max_lost));
  const int64_t shown = r.value("misaligned_shown_frames", int64_t{-1});
  if (shown < 0 || shown > o.max_misaligned_shown)
    fail("misaligned_shown_frames " + r["misaligned_shown_frames"].dump() + " > " +
         std::to_string(o.max_misaligned_shown));
  // The publishers' own counts against the log (log.records_missing).
  const json& lg = r["log"];
  if (!lg["records_missing_total"].is_number()) {
    fail("log.records_missing unknown: no publish counts in the run");
  } else if (lg["records_missing_total"].get<int64_t>() > 0) {
    if (o.lossy_log)
      note("note: the log misses records: " + lg["records_missing"].dump());
    else
      fail("the log misses records the loop published: " + lg["records_missing"].dump());
  }
  if (o.max_allocs_per_frame >= 0) {
    // The pipeline allocates nothing per frame once it tracks (the heartbeats'
    // heap_allocs; report.json services.NAME.steady). A sanitizer build has
    // its own allocator and counts nothing (null): then there is nothing to bound.
    for (const char* name : {"capture", "surface_tracker", "fiducial_tracker", "controller", "projector"}) {
      const json& st = r["services"].value(name, json::object()).value("steady", json());
      if (!st.is_object()) fail(std::string("no steady window for ") + name + " (too few heartbeats: run longer)");
      const json& apf = st.value("allocations_per_frame", json());
      if (apf.is_null()) continue;
      if (!(num(apf) <= o.max_allocs_per_frame))
        fail(std::string(name) + " allocates " + apf.dump() + " times per frame (bound " +
             std::to_string(o.max_allocs_per_frame) + ")");
    }
  }
  if (r["run"].value("ended", false) != true) fail("run_t END not in the log");
  if (r["run"].value("clock", std::string()) != "lockstep") fail("clock is not lockstep");
  const json& a = r["alignment_rms_px"];
  if (a.value("n", int64_t{0}) < tracked) fail("alignment measured on " + a["n"].dump() + " of the tracked frames");
  const double p50 = num(a["p50"]), p95 = num(a["p95"]);
  if (o.max_p95 > 0 && !(p95 <= o.max_p95))
    fail("alignment_rms_px.p95 " + a["p95"].dump() + " > " + std::to_string(o.max_p95));
  if (o.max_p50 > 0 && !(p50 <= o.max_p50))
    fail("alignment_rms_px.p50 " + a["p50"].dump() + " > " + std::to_string(o.max_p50));
  if (o.max_tracking_rms > 0) {
    for (const char* k : {"surface", "fiducial"}) {
      const double t = num(r["tracking_rms_px"][k]["p95"]);
      if (!(t <= o.max_tracking_rms))
        fail(std::string("tracking_rms_px.") + k + ".p95 " + std::to_string(t) + " > " +
             std::to_string(o.max_tracking_rms));
    }
  }
  // The deterministic channels: one frame, truth, surface and fiducial
  // message per camera frame; commands answer (almost) every frame.
  const json& m = r["messages"];
  for (const char* ch : {"STICKIES_SIM_CAMERA", "STICKIES_TRUTH", "STICKIES_FRAME", "STICKIES_SURFACE"}) {
    const int64_t n = m.contains(ch) ? m[ch].value("count", int64_t{0}) : 0;
    if (n == frames) continue;
    if (o.lossy_log && n >= frames * 95 / 100)
      std::printf("note: %s: %lld of %lld messages in the log (lcm-logger lost some)\n", ch,
                  static_cast<long long>(n), static_cast<long long>(frames));
    else
      fail(std::string(ch) + " count " + std::to_string(n) + " != frames " + std::to_string(frames));
  }
  for (const auto& [ch, v] : m.items())
    if (v.value("malformed", int64_t{0}) != 0) fail(ch + ": " + v["malformed"].dump() + " malformed messages");
}

int cmdRun(const Options& o) {
  const json r = loopRun(o, fs::path(o.work) / o.name, {});
  removeRings(o);
  if (!r.is_null()) checkBounds(o, r);
  return g_failures ? 1 : 0;
}

// ---- determinism --------------------------------------------------------

// What is excluded from the comparison, and why:
//   latency_ms                          wall-clock stage latencies
//   messages.STICKIES_HEARTBEAT         heartbeats are sent on a wall-clock period
//   messages.STICKIES_TRACKING_STATUS   the trackers' status is periodic on the wall clock
//   messages.STICKIES_PROJECTOR_STATE,  the projector announces its start-up state every
//   messages.STICKIES_SIM_PROJECTOR     0.5 s (wall) until the first command arrives
//   messages.LCM_SELF_TEST              one per LCM instance opened while the logger listens
//   messages.STICKIES_SUPERVISOR        the supervisor's status: 2 Hz on the wall clock + changes
//   services                            CPU, RSS and allocations from heartbeats (wall clock)
//   log.publish_counts                  what was published, the wall-clock channels included
// Everything else (frames, tracking, every RMS, gaps, init, the counts of
// the per-frame channels, run) must be identical, to the last bit.
json comparable(json r) {
  r.erase("latency_ms");
  r.erase("services");
  r["log"].erase("publish_counts");  // heartbeats, status and state messages are on the wall clock
  for (const char* ch : {"STICKIES_HEARTBEAT", "STICKIES_TRACKING_STATUS", "STICKIES_PROJECTOR_STATE",
                         "STICKIES_SIM_PROJECTOR", "LCM_SELF_TEST", "STICKIES_SUPERVISOR"})
    r["messages"].erase(ch);
  return r;
}

int cmdDeterminism(const Options& o) {
  const fs::path base = fs::path(o.work) / o.name;
  const json a = loopRun(o, base / "seed1_a", {"run.seed=1"});
  const json b = loopRun(o, base / "seed1_b", {"run.seed=1"});
  const json c = loopRun(o, base / "seed2", {"run.seed=2"});
  removeRings(o);
  if (a.is_null() || b.is_null() || c.is_null()) return 1;
  summarise(a);
  summarise(b);
  summarise(c);
  if (a["tracked_frames"].get<int64_t>() < a["frames"].get<int64_t>() / 2)
    fail("the loop did not track (a run that tracks nothing would be trivially deterministic)");
  const json ca = comparable(a), cb = comparable(b), cc = comparable(c);
  if (ca != cb) {
    fail("same config and seed, different reports");
    const json patch = json::diff(ca, cb);
    note("differences (JSON patch from run a to run b):\n" + patch.dump(1).substr(0, 6000));
  } else {
    note("seed 1 twice: identical reports (excluding latency_ms and the wall-clock message counts)");
  }
  if (ca["alignment_rms_px"] == cc["alignment_rms_px"])
    fail("seed 1 and seed 2 give the same alignment_rms_px: the seed does not reach the run");
  if (ca == cc) fail("seed 1 and seed 2 give identical reports");
  if (ca["run"]["seed"] != 1 || cc["run"]["seed"] != 2) fail("run.seed not in the report");
  return g_failures ? 1 : 0;
}

// ---- loss and recovery --------------------------------------------------

/// The event as a trajectory CSV (times in trajectory time; the rig adds hold_s).
fs::path writeEventTrajectory(const Options& o, const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path p = dir / ("event_" + o.event + ".csv");
  std::ofstream f(p);
  f << "t_s,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg\n";
  const double t0 = o.event_at_s - o.hold_s, eps = 1e-4;
  if (o.circle_hz > 0) {
    // On a circle all along, keyframes every 2.5 ms; the event is added on
    // top: leave = 1000 mm to the side for away_s, jump = a lasting shift.
    const double end = o.duration_s + 1.0, pi = 3.14159265358979323846;
    for (double t = 0; t <= end; t += 0.0025) {
      const double a = 2 * pi * o.circle_hz * t;
      double x = o.circle_mm * (std::cos(a) - 1.0), y = o.circle_mm * std::sin(a);
      if (o.event == "leave" && t >= t0 && t < t0 + o.away_s) x += 1000.0;
      if (o.event == "jump" && t >= t0) x += o.jump_mm, y += o.jump_mm / 2;
      f << t << "," << x << "," << y << ",0,0,0,0\n";
    }
    return p;
  }
  f << "0,0,0,0,0,0,0\n" << t0 << ",0,0,0,0,0,0\n";
  if (o.event == "leave") {  // far to the side: out of the camera's view, then back to rest
    f << t0 + eps << ",1000,0,0,0,0,0\n" << t0 + o.away_s - eps << ",1000,0,0,0,0,0\n";
    f << t0 + o.away_s << ",0,0,0,0,0,0\n";
  } else {  // a sudden shift within the view
    f << t0 + eps << "," << o.jump_mm << "," << o.jump_mm / 2 << ",0,0,0,0\n";
  }
  f << 1000 << "," << (o.event == "leave" ? 0.0 : o.jump_mm) << "," << (o.event == "leave" ? 0.0 : o.jump_mm / 2)
    << ",0,0,0,0\n";
  return p;
}

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

CsvTable readCsv(const fs::path& p) {
  CsvTable t;
  std::ifstream in(p);
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream ss(l);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    return out;
  };
  if (!std::getline(in, line)) return t;
  t.header = split(line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (const std::string& c : split(line)) row.push_back(std::strtod(c.c_str(), nullptr));  // "nan" -> NaN
    t.rows.push_back(std::move(row));
  }
  return t;
}

int cmdRecover(const Options& o) {
  if (o.event != "leave" && o.event != "jump") {
    std::cerr << "--event: leave or jump\n";
    return 2;
  }
  const fs::path out = fs::path(o.work) / o.name;
  const fs::path traj = writeEventTrajectory(o, fs::path(o.work) / (o.name + "_input"));
  std::string log;
  const json r = loopRun(o, out, {"rig.trajectory=" + traj.string(), "rig.hold_s=" + std::to_string(o.hold_s)},
                         o.expect_failed ? 3 : 0, &log);
  removeRings(o);
  if (r.is_null()) return 1;
  if (!o.expect_failed) checkNoSimMetadata(o, r);
  const bool reinit = log.find("re-init attempt 1 ") != std::string::npos;
  const bool recovered_log = log.find("after ") != std::string::npos && log.find("attempt(s)") != std::string::npos;
  if (o.expect_failed) {
    if (log.find("re-init FAILED") == std::string::npos) fail("no 're-init FAILED' line in the supervisor's output");
    if (log.find("SAFE") == std::string::npos) fail("the supervisor did not enter SAFE");
    if (log.find("projector blank requested") == std::string::npos) fail("no projector blank on SAFE");
    note(std::string("re-init failed as expected; SAFE: ") + (log.find("SAFE") != std::string::npos ? "yes" : "no"));
    // The sheet never came back: the searches must lock onto nothing. From
    // the loss on (lost_after_frames, and the frames already commanded: 50 ms)
    // every frame is untracked and shows no content, and nothing was re-acquired.
    if (log.find("re-acquired at frame") != std::string::npos) fail("the surface tracker re-acquired a sheet that is not there");
    const CsvTable t = readCsv(out / "frames.csv");
    const int c_t = t.col("t_s"), c_tracked = t.col("tracked"), c_shown = t.col("misaligned_shown");
    if (c_t < 0 || c_tracked < 0 || c_shown < 0) {
      fail("frames.csv lacks t_s, tracked or misaligned_shown");
      return 1;
    }
    int64_t away = 0, tracked_away = 0, shown_away = 0;
    for (const auto& row : t.rows) {
      if (row[static_cast<size_t>(c_t)] < o.event_at_s + 0.05) continue;
      ++away;
      tracked_away += row[static_cast<size_t>(c_tracked)] == 1;
      shown_away += row[static_cast<size_t>(c_shown)] == 1;
    }
    note(std::to_string(away) + " frames from 50 ms after the sheet left: " + std::to_string(tracked_away) +
         " tracked, " + std::to_string(shown_away) + " with content shown");
    if (away == 0) fail("no frames after the sheet left");
    if (tracked_away > 0) fail(std::to_string(tracked_away) + " frames tracked a sheet that is not there");
    if (shown_away > 0) fail(std::to_string(shown_away) + " frames showed content while the sheet was away");
    return g_failures ? 1 : 0;
  }
  summarise(r);
  if (o.expect_reinit && !reinit) fail("the supervisor never started a re-initialisation (no 're-init attempt 1')");
  if (o.expect_reinit && !recovered_log) fail("the supervisor never reported tracking again after a re-init");
  const CsvTable t = readCsv(out / "frames.csv");
  const int c_t = t.col("t_s"), c_align = t.col("alignment_rms"), c_track = t.col("track_cmd"),
            c_fid = t.col("fiducial_err");
  if (c_t < 0 || c_align < 0 || c_track < 0 || c_fid < 0) {
    fail("frames.csv lacks t_s, alignment_rms, track_cmd or fiducial_err");
    return 1;
  }
  // The moment the sheet is (again) where it can be found, in rig time.
  const double visible = o.event == "leave" ? o.event_at_s + o.away_s : o.event_at_s;
  auto good = [&](const std::vector<double>& row) {
    return row[static_cast<size_t>(c_track)] == 1 && std::isfinite(row[static_cast<size_t>(c_fid)]) &&
           row[static_cast<size_t>(c_align)] < 2.0;
  };
  // Before the event: tracking and aligned. Then the first misaligned frame
  // at or after the event, and the first good frame once the sheet is
  // visible again and the loss has shown.
  int before = 0, before_good = 0;
  double recovered = NAN, first_bad = NAN;
  for (const auto& row : t.rows) {
    const double ts = row[static_cast<size_t>(c_t)];
    if (ts > 0.5 && ts < o.event_at_s - 0.01) {
      ++before;
      before_good += good(row);
    }
    if (std::isnan(first_bad) && ts >= o.event_at_s && !good(row)) first_bad = ts;
    if (std::isnan(recovered) && ts >= visible && !std::isnan(first_bad) && good(row)) recovered = ts;
  }
  if (std::isnan(first_bad)) {
    note("the loop followed the event without a single misaligned frame");
    first_bad = recovered = o.event_at_s;
  }
  if (before == 0 || before_good < before * 9 / 10)
    fail("before the event only " + std::to_string(before_good) + " of " + std::to_string(before) + " frames aligned");
  if (std::isnan(recovered)) {
    fail("never aligned again after the sheet came back (t >= " + std::to_string(visible) + " s)");
    return 1;
  }
  const double recovery = recovered - std::max(visible, first_bad);
  note("event " + o.event + ": re-init " + (reinit ? "yes" : "no") + ", aligned again " +
       std::to_string(recovery * 1000.0) + " ms after the sheet was visible again / the first misaligned frame (bound " +
       std::to_string(o.max_recovery_s * 1000.0) + " ms)");
  if (!(recovery <= o.max_recovery_s))
    fail("recovery took " + std::to_string(recovery * 1000.0) + " ms > " + std::to_string(o.max_recovery_s * 1000.0) +
         " ms");
  // Every frame from the recovery to the end of the run: TRACK content, the
  // fiducial tracked, true alignment under 2 px; and no misaligned TRACK
  // content shown once the sheet is back.
  const int c_shown = t.col("misaligned_shown");
  if (o.max_shown_from_event >= 0 && c_shown >= 0) {
    // From the event itself: the frames already commanded when it happened
    // may show stale content; after that nothing untrusted may be seen.
    int64_t shown = 0;
    for (const auto& row : t.rows)
      if (row[static_cast<size_t>(c_t)] >= o.event_at_s && row[static_cast<size_t>(c_shown)] == 1) ++shown;
    note("misaligned content frames shown from the event on: " + std::to_string(shown) + " (bound " +
         std::to_string(o.max_shown_from_event) + ")");
    if (shown > o.max_shown_from_event)
      fail(std::to_string(shown) + " misaligned content frames shown from the event on > " +
           std::to_string(o.max_shown_from_event));
  }
  int after_n = 0, after_bad = 0, shown_after = 0;
  double first_bad_after = NAN;
  std::vector<double> after;
  for (const auto& row : t.rows) {
    const double ts = row[static_cast<size_t>(c_t)];
    if (c_shown >= 0 && ts >= visible + o.max_recovery_s && row[static_cast<size_t>(c_shown)] == 1) ++shown_after;
    if (ts < recovered) continue;
    ++after_n;
    const double a = row[static_cast<size_t>(c_align)];
    after.push_back(std::isfinite(a) ? a : INFINITY);
    if (!good(row)) {
      ++after_bad;
      if (std::isnan(first_bad_after)) first_bad_after = ts;
    }
  }
  if (c_shown < 0) fail("frames.csv lacks misaligned_shown");
  if (after_n == 0) fail("no frames after the recovery");
  if (after_bad > 0)
    fail(std::to_string(after_bad) + " of " + std::to_string(after_n) +
         " frames after the recovery not aligned (the first at t = " + std::to_string(first_bad_after) + " s)");
  if (shown_after > 0)
    fail(std::to_string(shown_after) + " frames showed TRACK content more than 2 px off after the sheet was back");
  if (o.max_p50_shift >= 0) {
    // Back on the same sheet points: the alignment is measured against the
    // first initialisation's anchor, so a lock on other points shifts p50.
    std::vector<double> pre, post;
    for (const auto& row : t.rows) {
      const double ts = row[static_cast<size_t>(c_t)], a = row[static_cast<size_t>(c_align)];
      if (!std::isfinite(a) || a < 0) continue;
      if (ts > 0.5 && ts < o.event_at_s - 0.01) pre.push_back(a);
      if (ts >= recovered + 0.1) post.push_back(a);
    }
    const double before_p50 = stickies::stats::median(pre), after_p50 = stickies::stats::median(post);
    note("alignment p50 before the event " + std::to_string(before_p50) + " px, from 0.1 s after the recovery " +
         std::to_string(after_p50) + " px (bound on the shift " + std::to_string(o.max_p50_shift) + ")");
    if (!(std::abs(after_p50 - before_p50) <= o.max_p50_shift))
      fail("alignment p50 moved by " + std::to_string(after_p50 - before_p50) + " px: not the same sheet points");
  }
  if (!after.empty()) {
    const double p95 = stickies::stats::percentile(after, 0.95);
    note("after recovery: " + std::to_string(after_n - after_bad) + "/" + std::to_string(after_n) +
         " frames aligned, alignment p95 " + std::to_string(p95) + " px over all of them");
    if (o.max_p95 > 0 && !(p95 <= o.max_p95))
      fail("alignment p95 after recovery " + std::to_string(p95) + " px > " + std::to_string(o.max_p95));
  }
  // Once the sheet can be seen again, re-acquisition finds it in the WHITE
  // frame: no marker is shown to the user (frames.csv pattern ARUCO 4 /
  // ARUCO_INV 5).
  if (o.max_marker_frames_once_visible >= 0) {
    const int c_pat = t.col("pattern");
    int64_t markers = 0;
    double first_marker = NAN;
    if (c_pat < 0) fail("frames.csv lacks pattern");
    for (const auto& row : t.rows) {
      if (c_pat < 0 || row[static_cast<size_t>(c_t)] < visible) continue;
      const double p = row[static_cast<size_t>(c_pat)];
      if (p == 4 || p == 5) {
        if (std::isnan(first_marker)) first_marker = row[static_cast<size_t>(c_t)];
        ++markers;
      }
    }
    note("init marker frames shown once the sheet was visible: " + std::to_string(markers) + " (bound " +
         std::to_string(o.max_marker_frames_once_visible) + ")");
    if (markers > o.max_marker_frames_once_visible)
      fail(std::to_string(markers) + " init marker frames shown once the sheet was visible (the first at t = " +
           std::to_string(first_marker) + " s)");
  }
  return g_failures ? 1 : 0;
}

// ---- bad configs --------------------------------------------------------

int cmdBadConfig(const Options& o) {
  const fs::path out = fs::path(o.work) / o.name;
  fs::remove_all(out);
  fs::create_directories(out);
  std::vector<std::string> sets = isolation(o);
  sets.insert(sets.end(), o.sets.begin(), o.sets.end());
  std::vector<std::string> argv = {o.bin + "/stickies-supervisor", "--no-analyze"};
  for (const std::string& a : configArgs(o)) argv.push_back(a);
  for (const std::string& s : sets) argv.insert(argv.end(), {"--set", s});
  const Result r = runProcess(argv, out / "supervisor.log", o.max_seconds + 30.0);
  note("supervisor: " + r.describe() + " after " + std::to_string(r.seconds) + " s; output:\n" + tail(r.output));
  checkNoLeftovers(o);
  removeRings(o);
  if (r.exitedWith(0) || r.timed_out) fail("supervisor " + r.describe() + ": expected a non-zero exit");
  if (r.seconds > o.max_seconds)
    fail("took " + std::to_string(r.seconds) + " s to fail, more than " + std::to_string(o.max_seconds) + " s");
  for (const std::string& e : o.expect)
    if (r.output.find(e) == std::string::npos) fail("the output does not contain '" + e + "'");
  return g_failures ? 1 : 0;
}

}  // namespace

// ---- warm standby takeover ---------------------------------------------

/// This test's process named `service` (--name SERVICE), spare or not; 0 when none.
pid_t serviceProcess(const Options& o, const std::string& service, bool spare) {
  for (const auto& [pid, cmd] : processesWith(processTag(o)))
    if (cmd.find(" --name " + service + " ") != std::string::npos &&
        (cmd.find(" --standby") != std::string::npos) == spare)
      return pid;
  return 0;
}

int cmdTakeover(const Options& o) {
  std::atomic<bool> done{false};
  pid_t victim = 0, spare = 0;
  int64_t kill_utime = 0;
  std::thread killer([&] {
    // The loop must be tracking (the owner's "tracking" line) and the
    // victim's spare up and waiting for a while first.
    const fs::path sup_log = fs::path(o.work) / o.name / "supervisor.log";
    auto since = std::chrono::steady_clock::time_point{};
    while (!done.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (readFile(sup_log).find("supervisor: tracking (templates") == std::string::npos) continue;
      const pid_t a = serviceProcess(o, o.victim, false), s = serviceProcess(o, o.victim, true);
      if (!a || !s) continue;
      if (since == std::chrono::steady_clock::time_point{}) since = std::chrono::steady_clock::now();
      if (std::chrono::steady_clock::now() - since < std::chrono::milliseconds(500)) continue;
      victim = a;
      spare = s;
      kill_utime = std::chrono::duration_cast<std::chrono::microseconds>(
                       std::chrono::system_clock::now().time_since_epoch()).count();
      kill(victim, SIGKILL);
      return;
    }
  });
  std::string log;
  const json r = loopRun(o, fs::path(o.work) / o.name, {"supervisor.standby=true"}, 0, &log);
  done = true;
  killer.join();
  removeRings(o);
  if (!victim) {
    fail("the run ended before " + o.victim + "'s spare was up: nothing was killed (longer --duration-s?)");
    return 1;
  }
  note("killed " + o.victim + " pid " + std::to_string(victim) + "; its spare was pid " + std::to_string(spare));
  const std::string promoted = "promoted the spare of " + o.victim + " (pid " + std::to_string(spare) + ",";
  if (log.find(promoted) == std::string::npos) fail("the supervisor log has no '" + promoted + "'");
  if (log.find(o.victim + " listening") == std::string::npos ||
      log.find("ms after promotion") == std::string::npos)
    fail("the promoted spare was never heard as " + o.victim);
  if (r.is_null()) return 1;
  summarise(r);
  // The frames exposed after the kill (wall clock): tracking back, aligned at the end.
  const CsvTable t = readCsv(fs::path(o.work) / o.name / "frames.csv");
  const int c_exp = t.col("exposure_utime"), c_tracked = t.col("tracked"), c_align = t.col("alignment_rms");
  if (c_exp < 0 || c_tracked < 0 || c_align < 0) {
    fail("frames.csv lacks exposure_utime / tracked / alignment_rms");
    return 1;
  }
  std::vector<const std::vector<double>*> after;
  for (const auto& row : t.rows)
    if (row[static_cast<size_t>(c_exp)] > static_cast<double>(kill_utime)) after.push_back(&row);
  note(std::to_string(after.size()) + " frames exposed after the kill");
  constexpr size_t kTail = 40;  // 0.1 s at 400 fps
  if (after.size() < 2 * kTail) {
    fail("only " + std::to_string(after.size()) + " frames after the kill (longer --duration-s?)");
    return 1;
  }
  size_t bad = 0;
  for (size_t k = after.size() - kTail; k < after.size(); ++k) {
    const auto& row = *after[k];
    if (row[static_cast<size_t>(c_tracked)] != 1 || !(row[static_cast<size_t>(c_align)] < 2.0)) ++bad;
  }
  if (bad) fail(std::to_string(bad) + " of the last " + std::to_string(kTail) + " frames not tracked and aligned");
  return g_failures ? 1 : 0;
}

// ---- outage on the simulated clock -------------------------------------

int cmdOutage(const Options& o) {
  const int64_t F = o.at_frame, D = o.outage_frames;
  // The supervisor's hang rules run on the wall clock: off, so that only the
  // rig's schedule decides when the victim is replaced (rig/lockstep_outage.h).
  std::string log;
  const json r = loopRun(o, fs::path(o.work) / o.name,
                         {"rig.outage.service=" + o.victim, "rig.outage.at_frame=" + std::to_string(F),
                          "rig.outage.frames=" + std::to_string(D), "supervisor.hang_after_ms=0",
                          "supervisor.liveness_timeout_s=30"},
                         0, &log);
  removeRings(o);
  if (r.is_null()) return 1;
  summarise(r);
  const std::string frozen = "rig_sim: outage: " + o.victim + " (pid ";
  const std::string frozen_at = "frozen before frame " + std::to_string(F) + ";";
  const std::string taken = "rig_sim: outage: " + o.victim + " killed before frame " + std::to_string(F + D) + "; replaced";
  if (log.find(frozen) == std::string::npos || log.find(frozen_at) == std::string::npos)
    fail("no '" + frozen + "... " + frozen_at + "' line from rig_sim");
  if (log.find(taken) == std::string::npos) fail("no '" + taken + "' line from rig_sim");
  if (log.find("resume sent") == std::string::npos) fail("the resume templates were not heard after the takeover");
  if (log.find("replaced within the outage") != std::string::npos)
    fail("the victim was replaced within the outage: the run is not deterministic");
  if (log.find(o.victim + " listening") == std::string::npos || log.find("(start 1)") == std::string::npos)
    fail("the supervisor never heard " + o.victim + "'s replacement listening");
  const int64_t frames = r.value("frames", int64_t{0});
  if (frames != std::llround(o.duration_s * 400.0)) fail("frames " + std::to_string(frames) + " != duration x 400 Hz");

  const CsvTable t = readCsv(fs::path(o.work) / o.name / "frames.csv");
  const int c_seq = t.col("seq"), c_align = t.col("alignment_rms"), c_track = t.col("track_cmd"),
            c_fid = t.col("fiducial_err"), c_shown = t.col("misaligned_shown"), c_pat = t.col("pattern");
  if (c_seq < 0 || c_align < 0 || c_track < 0 || c_fid < 0 || c_shown < 0 || c_pat < 0) {
    fail("frames.csv lacks seq, alignment_rms, track_cmd, fiducial_err, misaligned_shown or pattern");
    return 1;
  }
  auto at = [](const std::vector<double>& row, int c) { return row[static_cast<size_t>(c)]; };
  auto good = [&](const std::vector<double>& row) {
    return at(row, c_track) == 1 && std::isfinite(at(row, c_fid)) && at(row, c_align) < 2.0;
  };
  int64_t before = 0, before_good = 0, shown = 0, init_frames = 0, markers = 0, last_bad = -1, after = 0;
  double first_init = NAN;
  for (const auto& row : t.rows) {
    const int64_t seq = std::llround(at(row, c_seq));
    if (seq >= 200 && seq < F) {
      ++before;
      before_good += good(row);
    }
    if (seq < F) continue;
    ++after;
    const double p = at(row, c_pat);
    if (p == 2 || p == 3 || p == 4 || p == 5) {  // WHITE, BLACK, ARUCO, ARUCO_INV
      if (std::isnan(first_init)) first_init = static_cast<double>(seq);
      ++init_frames;
      markers += p == 4 || p == 5;
    }
    shown += at(row, c_shown) == 1;
    if (!good(row)) last_bad = seq;
  }
  if (before == 0 || before_good < before * 9 / 10)
    fail("before the outage only " + std::to_string(before_good) + " of " + std::to_string(before) + " frames aligned");
  if (after < 2 * o.max_aligned_after_frames) fail("too few frames after the outage (longer --duration-s)");
  const int64_t aligned_after = last_bad < 0 ? 0 : last_bad + 1 - F;
  note("outage of " + o.victim + " at frame " + std::to_string(F) + " for " + std::to_string(D) +
       " frames: aligned on every frame from " + std::to_string(aligned_after) + " frames (" +
       std::to_string(aligned_after * 2.5) + " ms) after the event on (bound " +
       std::to_string(o.max_aligned_after_frames) + "); misaligned content frames from the event " +
       std::to_string(shown) + " (bound " + std::to_string(o.max_shown_from_event) + "); init pattern frames " +
       std::to_string(init_frames) + " (bound " + std::to_string(o.max_init_frames) + "), of them markers " +
       std::to_string(markers) + " (bound " + std::to_string(o.max_marker_frames) + ")");
  if (init_frames > o.max_init_frames || markers > o.max_marker_frames)
    fail(std::to_string(init_frames) + " init pattern frames (" + std::to_string(markers) +
         " markers) shown after the event (the first: frame " + std::to_string(static_cast<int64_t>(first_init)) + ")");
  if (o.max_shown_from_event >= 0 && shown > o.max_shown_from_event)
    fail(std::to_string(shown) + " misaligned content frames from the event on > " +
         std::to_string(o.max_shown_from_event));
  if (aligned_after > o.max_aligned_after_frames)
    fail("frame " + std::to_string(last_bad) + " not aligned: " + std::to_string(aligned_after) +
         " frames after the event > " + std::to_string(o.max_aligned_after_frames));
  return g_failures ? 1 : 0;
}

int main(int argc, char** argv) {
  CLI::App app{"stickies closed-loop integration tests"};
  app.require_subcommand(1);
  Options o;
  auto common = [&](CLI::App* s) {
    s->add_option("--bin-dir,--bin", o.bin, "directory of the stickies binaries (--bin: the old name)")->required();
    s->add_option("--config", o.config, "loop config (configs/sim.yaml)")->required();
    s->add_option("--overlay", o.overlays, "a config merged over --config (repeatable, in order)");
    s->add_option("--work", o.work, "output root")->required();
    s->add_option("--name", o.name, "test name: output dir and shm ring names")->required();
    s->add_option("--instance", o.instance, "run.instance: this test's LCM ports and shm rings")->required();
    s->add_option("--timeout-s", o.timeout_s, "per supervisor run");
    s->add_option("--duration-s", o.duration_s, "simulated seconds");
    s->add_option("--set", o.sets, "extra config overrides");
    s->add_flag("--no-sim-metadata", o.no_sim_metadata,
                "every STICKIES_FRAME must carry sim_time_us = -1 (the twin: no simulator metadata in the pipeline)");
  };
  CLI::App* run = app.add_subcommand("run", "one run, bounds on report.json");
  common(run);
  run->add_option("--min-tracked-fraction", o.min_tracked_fraction);
  run->add_option("--max-dropped", o.max_dropped);
  run->add_option("--max-lost", o.max_lost);
  run->add_option("--max-misaligned-shown", o.max_misaligned_shown,
                  "frames in which TRACK content was shown more than 2 px off");
  run->add_option("--max-p95", o.max_p95, "alignment_rms_px.p95 bound, px");
  run->add_option("--max-p50", o.max_p50, "alignment_rms_px.p50 bound, px");
  run->add_option("--max-tracking-rms", o.max_tracking_rms, "tracking_rms_px.{surface,fiducial}.p95 bound, px");
  run->add_option("--max-allocs-per-frame", o.max_allocs_per_frame,
                  "heap allocations per frame of every pipeline service in its steady window");
  run->add_flag("--lossy-log", o.lossy_log,
                "accept up to 5% of the per-frame messages missing from the log (inline pixels: lcm-logger on "
                "the control URL drops datagrams when it is starved of CPU; the loop itself is checked by the report)");
  CLI::App* det = app.add_subcommand("determinism", "seed 1 twice, seed 2 once");
  common(det);
  CLI::App* bad = app.add_subcommand("bad-config", "expects a quick non-zero exit naming the key");
  common(bad);
  bad->add_option("--expect", o.expect, "text the output must contain (repeatable)");
  bad->add_option("--max-seconds", o.max_seconds, "it must fail within this time");
  CLI::App* rec = app.add_subcommand("recover", "a loss (the sheet leaves the view / jumps) and the recovery");
  common(rec);
  rec->add_option("--event", o.event, "leave | jump");
  rec->add_option("--event-at-s", o.event_at_s, "rig time of the event, s");
  rec->add_option("--away-s", o.away_s, "leave: how long the sheet is out of view, s");
  rec->add_option("--jump-mm", o.jump_mm, "jump: shift in x (y: half of it), mm");
  rec->add_option("--max-recovery-s", o.max_recovery_s, "aligned again within this time of the sheet being visible");
  rec->add_option("--max-p95", o.max_p95, "alignment p95 over every frame after the recovery, px");
  rec->add_option("--circle-hz", o.circle_hz, "the sheet moves on a circle at this rate all along (0: rests)");
  rec->add_option("--circle-mm", o.circle_mm, "radius of that circle, mm");
  rec->add_option("--max-p50-shift", o.max_p50_shift, "|alignment p50 after - before| bound, px");
  rec->add_option("--max-shown-from-event", o.max_shown_from_event,
                  "misaligned content frames allowed from the event on (frames.csv misaligned_shown)");
  rec->add_option("--max-marker-frames-once-visible", o.max_marker_frames_once_visible,
                  "init marker frames (ARUCO, ARUCO_INV) allowed once the sheet is visible again");
  rec->add_flag("!--no-reinit", o.expect_reinit, "the loop may follow the event without a re-initialisation");
  rec->add_flag("--expect-failed", o.expect_failed, "the re-init must fail: FAILED, SAFE, exit 3");
  CLI::App* take = app.add_subcommand("takeover", "standby on: kill -9 a service, its spare takes over");
  common(take);
  take->add_option("--victim", o.victim, "the service to kill (a pipeline service)");
  CLI::App* out = app.add_subcommand("outage", "rig.outage: a service away for some frames while the sheet moves");
  common(out);
  out->add_option("--victim", o.victim, "the pipeline service that is away")->required();
  out->add_option("--at-frame", o.at_frame, "the frame before which it is frozen");
  out->add_option("--outage-frames", o.outage_frames, "frames rendered while it is away (then killed and replaced)");
  out->add_option("--max-aligned-after-frames", o.max_aligned_after_frames,
                  "every frame from this many after the event on is aligned");
  out->add_option("--max-shown-from-event", o.max_shown_from_event, "misaligned content frames allowed from the event on");
  out->add_option("--max-marker-frames", o.max_marker_frames, "ARUCO / ARUCO_INV frames allowed from the event on");
  out->add_option("--max-init-frames", o.max_init_frames,
                  "init pattern frames (WHITE, BLACK, ARUCO, ARUCO_INV) allowed from the event on");
  CLI11_PARSE(app, argc, argv);
  signal(SIGPIPE, SIG_IGN);
  // Relative paths mean the caller's directory, whatever directory the children run in.
  for (std::string* path : {&o.bin, &o.config, &o.work}) *path = std::filesystem::absolute(*path).string();
  for (std::string& path : o.overlays) path = std::filesystem::absolute(path).string();
  if (o.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos) {
    std::cerr << "--name: lower-case letters, digits and _ only\n";
    return 2;
  }
  int rc = 2;
  if (*run) rc = cmdRun(o);
  if (*det) rc = cmdDeterminism(o);
  if (*bad) rc = cmdBadConfig(o);
  if (*rec) rc = cmdRecover(o);
  if (*take) rc = cmdTakeover(o);
  if (*out) rc = cmdOutage(o);
  note(rc == 0 ? "PASS" : "FAILED (" + std::to_string(g_failures) + " check(s))");
  return rc;
}
