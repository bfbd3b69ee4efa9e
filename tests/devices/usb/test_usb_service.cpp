// stickies-projector itself with projector.backend=usb, as a child process
// of this test: its libusb sees this process's umockdev testbed (the child
// inherits LD_PRELOAD and UMOCKDEV_DIR) and talks to the fake board across
// the process boundary. LCM on udpm port 7820 (this test's own).
//
// Checked: the service runs without the board (heartbeats, no crash), finds
// it when it is plugged, forwards commands from STICKIES_PROJECTOR_CMD to
// the board in order, reports the board's binary frame in
// STICKIES_PROJECTOR_STATE, survives an unplug / replug while commands
// flow, and exits 0 on SIGTERM.
#include <gtest/gtest.h>

#include <signal.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "device/command_origin.h"
#include "umockdev_board.h"
#include "geometry/homography.h"
#include "stickies/heartbeat_t.hpp"
#include "stickies/projector_cmd_t.hpp"
#include "stickies/projector_state_t.hpp"
#include "support/convert.h"
#include "util/stats.h"

extern char** environ;

namespace stickies {
namespace {

using FakeBoard = dmd_board::UmockdevBoard;
using dmd_board::nowNs;

// Each test its own pair of ports (7820-7839 are this folder's).
std::string lcmUrl(int port) {
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0&recv_buf_size=4194304";
}

struct Listener {
  std::vector<projector_state_t> states;
  int heartbeats = 0;
  pid_t pid = 0;
  void onState(const lcm::ReceiveBuffer*, const std::string&, const projector_state_t* m) { states.push_back(*m); }
  void onHeartbeat(const lcm::ReceiveBuffer*, const std::string&, const heartbeat_t* m) {
    if (m->service == "projector" && m->pid == pid) ++heartbeats;
  }
};

projector_cmd_t track(int64_t seq) {
  projector_cmd_t c{};
  c.seq = seq;
  c.mode = projector_cmd_t::MODE_TRACK;
  c.request_id = -1;
  // A triangle wave (0.5 px per frame, back and forth): the projector's gate
  // rejects corners faster than projector.max_corner_step_px (40 px per
  // frame), and the old sawtooth jumped 49.5 px back every 100 frames.
  const Quad q = rectQuad(300.0 + 0.5 * static_cast<double>(std::abs(seq % 200 - 100)), 200.0, 320.0, 300.0);
  support::fromQuad(q, c.fiducial_corners);
  support::fromQuad(q, c.goal_corners);
  support::fromMat3(*homographyFrom4(unitSquare(), q), c.content_h);
  return c;
}

/// Handles `lcm` for `seconds`, or until `until` holds (checked after every
/// round); returns whether it held at the end (false without a condition).
bool spinLcm(lcm::LCM& lcm, double seconds, const std::function<bool()>& until) {
  const int64_t end = nowNs() + static_cast<int64_t>(seconds * 1e9);
  while (nowNs() < end) {
    lcm.handleTimeout(5);
    if (until && until()) return true;
  }
  return until ? until() : false;
}

class Service {
 public:
  /// `log`: where its stdout and stderr go ("" = inherited).
  Service(int port, const std::vector<std::string>& extra = {}, const std::string& log = "") {
    std::vector<std::string> args = {STICKIES_PROJECTOR_BIN,
                                     "--config",
                                     std::string(STICKIES_SOURCE_DIR) + "/configs/sim.yaml",
                                     "--set", "projector.backend=usb",
                                     "--set", "lcm.url=" + lcmUrl(port),
                                     "--set", "lcm.bulk_url=" + lcmUrl(port + 1),
                                     // every channel on the control URL, where the test listens
                                     // (sim.yaml puts STICKIES_PROJECTOR_STATE on a group of its own)
                                     "--set", "lcm.groups=[]",
                                     "--set", "projector.usb.reconnect_initial_ms=20",
                                     "--set", "projector.usb.reconnect_max_ms=200"};
    for (const auto& e : extra) args.insert(args.end(), {"--set", e});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (!log.empty()) {
      posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
    }
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Service() {
    if (pid_ > 0 && stop() == -1 && running()) {  // its summary line helps when a test failed
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  pid_t pid() const { return pid_; }
  bool running() {
    if (exited_) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      status_ = status;
    }
    return !exited_;
  }
  /// SIGTERM, then the exit code (-1 when it had to be killed).
  int stop() {
    if (running()) ::kill(pid_, SIGTERM);
    const int64_t until = nowNs() + 10'000'000'000LL;
    while (running() && nowNs() < until) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (running()) return -1;
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

TEST(UsbService, EndToEnd) {
  FakeBoard board;
  lcm::LCM lcm(lcmUrl(7820));
  ASSERT_TRUE(lcm.good());
  Listener l;
  lcm.subscribe("STICKIES_PROJECTOR_STATE", &Listener::onState, &l);
  lcm.subscribe("STICKIES_HEARTBEAT", &Listener::onHeartbeat, &l);
  // A state after every board status too (what a capture mapping exposures needs).
  Service svc(7820, {"projector.state_per_report=true"});
  ASSERT_GT(svc.pid(), 0);
  l.pid = svc.pid();
  auto spin = [&](double seconds, const std::function<bool()>& until = {}) { return spinLcm(lcm, seconds, until); };

  auto trackSeqs = [&] {
    std::vector<int64_t> seqs;
    for (const auto& r : board.received())
      if (r.error == device::WireError::kOk && r.command.mode == device::BoardMode::kTrack)
        seqs.push_back(r.command.frame_seq);
    return seqs;
  };
  auto diagnose = [&] {
    const auto s = trackSeqs();
    return "board has " + std::to_string(board.receivedCount()) + " commands, " + std::to_string(s.size()) +
           " TRACK, last " + (s.empty() ? std::string("none") : std::to_string(s.back())) + "; " +
           std::to_string(l.states.size()) + " states, " + std::to_string(l.heartbeats) + " heartbeats, service " +
           (svc.running() ? "running" : "exited");
  };

  // No board: alive (heartbeats every 0.5 s), nothing sent anywhere. The
  // first heartbeat waits for the process to start (seconds on a loaded machine).
  ASSERT_TRUE(spin(20.0, [&] { return l.heartbeats > 0; })) << "no heartbeat from the service";
  const int first = l.heartbeats;
  spin(1.5);
  ASSERT_TRUE(svc.running());
  EXPECT_GE(l.heartbeats, first + 2);
  EXPECT_EQ(board.receivedCount(), 0u);

  // Plugged: the start-up INIT announcement reaches the board.
  board.plug();
  ASSERT_TRUE(spin(10.0, [&] { return board.receivedCount() >= 1; })) << diagnose();
  EXPECT_EQ(board.received()[0].command.mode, device::BoardMode::kInit);
  EXPECT_EQ(board.received()[0].command.frame_seq, -1);

  std::map<int64_t, int64_t> published_ns;  // seq -> when it left this process (steady clock, as the board's)
  auto publishRange = [&](int64_t from, int64_t to) {
    for (int64_t s = from; s < to; ++s) {
      const projector_cmd_t c = track(s);
      published_ns[s] = nowNs();
      lcm.publish("STICKIES_PROJECTOR_CMD", &c);
      spin(0.002);
    }
  };

  publishRange(0, 200);
  ASSERT_TRUE(spin(10.0, [&] { auto s = trackSeqs(); return !s.empty() && s.back() == 199; })) << diagnose();
  {
    const auto seqs = trackSeqs();
    ASSERT_EQ(seqs.size(), 200u);  // none lost on a quiet link, none twice
    for (int64_t i = 0; i < 200; ++i) EXPECT_EQ(seqs[static_cast<size_t>(i)], i);
    // LCM publish -> service -> libusb -> umockdev -> board, one clock.
    std::vector<double> us;
    for (const auto& r : board.received()) {
      if (r.command.mode != device::BoardMode::kTrack) continue;
      us.push_back(static_cast<double>(r.recv_ns - published_ns.at(r.command.frame_seq)) / 1e3);
    }
    std::printf("LCM command to board: p50 %.0f us, p99 %.0f us, max %.0f us (%zu commands, 1 every 2 ms)\n",
                stats::percentile(us, 0.50), stats::percentile(us, 0.99), stats::percentile(us, 1.0), us.size());
    EXPECT_GT(stats::percentile(us, 0.0), 0.0);
    // Field by field as the service forwarded them.
    const auto got = board.received();
    const projector_cmd_t want = track(150);
    for (const auto& r : got) {
      if (r.command.mode != device::BoardMode::kTrack || r.command.frame_seq != 150) continue;
      for (int k = 0; k < 8; ++k) EXPECT_EQ(r.command.fiducial_corners[k], float(want.fiducial_corners[k / 2][k % 2]));
    }
  }
  // The state names the board's binary frame once a status arrived.
  ASSERT_TRUE(spin(5.0, [&] { return !l.states.empty() && l.states.back().cmd_seq == 199; })) << diagnose();
  publishRange(200, 210);
  ASSERT_TRUE(spin(5.0, [&] { return !l.states.empty() && l.states.back().cmd_seq == 209; })) << diagnose();
  const projector_state_t st = l.states.back();
  // The forward log capture predicts with (device/shown_prediction.h): every
  // state names the newest command handed over, counted one by one; the
  // projector's own (the start-up INIT, seq -1, announced while the board
  // was missing) is published before it is sent, when no command is applied.
  {
    int64_t last = 0, skips = 0;
    bool announced = false;
    for (const projector_state_t& s : l.states) {
      EXPECT_GE(s.forwarded, last) << "the count never goes back";
      if (s.forwarded > last + 1) ++skips;
      last = s.forwarded;
      if (s.forwarded_seq == device::kStartupSeq && s.forwarded_announced) {
        announced = true;
        EXPECT_EQ(static_cast<int>(s.forwarded_mode), static_cast<int>(projector_cmd_t::MODE_INIT));
        EXPECT_LT(s.cmd_seq, 0) << "announced before any loop command was applied";
      }
    }
    EXPECT_EQ(skips, 0) << "one publication per command handed over";
    EXPECT_TRUE(announced);
    EXPECT_EQ(st.forwarded_seq, 209);
    EXPECT_EQ(static_cast<int>(st.forwarded_mode), static_cast<int>(projector_cmd_t::MODE_TRACK));
    EXPECT_FALSE(st.forwarded_announced) << "a loop command is published once the device took it";
    const projector_cmd_t want = track(209);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(st.forwarded_fiducial[k][0], want.fiducial_corners[k][0]);
  }
  EXPECT_GE(st.binary_frame, 0);
  EXPECT_LE(static_cast<uint64_t>(st.binary_frame), board.statusSent().back().binary_frame);
  EXPECT_EQ(static_cast<int>(st.mode), static_cast<int>(projector_cmd_t::MODE_TRACK));
  // Protocol version 3: the board's statuses say what it shows since which
  // binary frame, so the state carries a shown history capture can map
  // exposures with (the command in effect once the board put it up).
  ASSERT_TRUE(spin(5.0, [&] {
    const projector_state_t& b = l.states.back();
    return b.shown_count > 0 && b.shown[static_cast<size_t>(b.shown_count - 1)].cmd_seq == 209;
  })) << diagnose() << ", shown entries " << l.states.back().shown_count;
  {
    const projector_state_t& b = l.states.back();
    const shown_state_t& e = b.shown[static_cast<size_t>(b.shown_count - 1)];
    EXPECT_EQ(static_cast<int>(e.mode), static_cast<int>(projector_cmd_t::MODE_TRACK));
    const projector_cmd_t want = track(209);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(e.fiducial_corners[k][0], want.fiducial_corners[k][0], 1e-3);
    EXPECT_EQ(e.first_binary_frame % 6, 0) << "the board switches at a slot start";
    EXPECT_LT(e.first_binary_frame, b.shown_known_to);
    EXPECT_EQ(b.status_dropped, 0) << "every board status named a command the service forwarded";
    for (int32_t i = 1; i < b.shown_count; ++i)
      EXPECT_GT(b.shown[static_cast<size_t>(i)].first_binary_frame, b.shown[static_cast<size_t>(i - 1)].first_binary_frame);
  }

  // Unplugged while commands flow: the service keeps running; replugged: they flow again.
  board.unplug();
  publishRange(210, 300);
  ASSERT_TRUE(svc.running());
  const int beats = l.heartbeats;
  spin(1.0);
  EXPECT_GT(l.heartbeats, beats);
  board.plug();
  // The last mode asked for while it was away (TRACK 299) is re-sent first.
  ASSERT_TRUE(spin(10.0, [&] { auto s = trackSeqs(); return !s.empty() && s.back() == 299; })) << diagnose();
  publishRange(300, 320);
  ASSERT_TRUE(spin(10.0, [&] { auto s = trackSeqs(); return !s.empty() && s.back() == 319; })) << diagnose();
  {
    const auto seqs = trackSeqs();
    for (size_t i = 1; i < seqs.size(); ++i) EXPECT_GE(seqs[i], seqs[i - 1]) << "out of order at " << i;
  }
  EXPECT_TRUE(svc.running());
  EXPECT_EQ(svc.stop(), 0);
}


size_t countLines(const std::string& path, const std::string& what) {
  std::ifstream f(path);
  std::string line;
  size_t n = 0;
  while (std::getline(f, line)) n += line.find(what) != std::string::npos;
  return n;
}

// Garbage from the controller side (NaN, Inf, a bow-tie, a jump far beyond
// projector.max_corner_step_px) between good commands: the board receives
// only finite, convex, slowly moving fiducial corners, and a homography
// that is finite, whatever the mode of the command (a rejected command is
// answered with a HOLD that carries the last good geometry).
TEST(UsbService, GarbageGeometryNeverReachesTheBoard) {
  FakeBoard board;
  lcm::LCM lcm(lcmUrl(7824));
  ASSERT_TRUE(lcm.good());
  Listener l;
  lcm.subscribe("STICKIES_HEARTBEAT", &Listener::onHeartbeat, &l);
  Service svc(7824);
  ASSERT_GT(svc.pid(), 0);
  l.pid = svc.pid();
  auto spin = [&](double seconds, const std::function<bool()>& until = {}) { return spinLcm(lcm, seconds, until); };
  ASSERT_TRUE(spin(20.0, [&] { return l.heartbeats > 0; })) << "no heartbeat from the service";
  board.plug();
  ASSERT_TRUE(spin(10.0, [&] { return board.receivedCount() >= 1; }));
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  int bad_sent = 0;
  for (int64_t s = 0; s < 120; ++s) {
    projector_cmd_t c = track(s);
    switch (s % 6) {
      case 1: c.fiducial_corners[2][0] = nan; ++bad_sent; break;
      case 3: c.content_h[1][1] = inf; ++bad_sent; break;
      case 4:  // TL and TR swapped: a bow-tie
        std::swap(c.fiducial_corners[0][0], c.fiducial_corners[1][0]);
        ++bad_sent;
        break;
      case 5:
        for (auto& p : c.fiducial_corners) p[0] += 500.0;  // a 500 px jump in one frame
        ++bad_sent;
        break;
      default: break;
    }
    lcm.publish("STICKIES_PROJECTOR_CMD", &c);
    spin(0.002);
  }
  ASSERT_TRUE(spin(10.0, [&] {
    const auto r = board.received();
    return !r.empty() && r.back().command.frame_seq >= 119;
  })) << "the board got " << board.receivedCount() << " commands";
  int track_cmds = 0;
  for (const auto& r : board.received()) {
    if (r.error != device::WireError::kOk) continue;
    const auto& cmd = r.command;
    for (float v : cmd.fiducial_corners) ASSERT_TRUE(std::isfinite(v)) << "frame " << cmd.frame_seq;
    for (float v : cmd.content_h) ASSERT_TRUE(std::isfinite(v)) << "frame " << cmd.frame_seq;
    for (float v : cmd.init_rect) ASSERT_TRUE(std::isfinite(v)) << "frame " << cmd.frame_seq;
    if (cmd.mode != device::BoardMode::kTrack) continue;
    ++track_cmds;
    Quad q;
    for (int k = 0; k < 4; ++k) q[k] = Eigen::Vector2d(cmd.fiducial_corners[2 * k], cmd.fiducial_corners[2 * k + 1]);
    EXPECT_EQ(checkQuad(q), QuadStatus::kOk) << "frame " << cmd.frame_seq;
    EXPECT_LT(cmd.fiducial_corners[0], 400.0f) << "frame " << cmd.frame_seq << ": the 500 px jump got through";
  }
  EXPECT_GE(track_cmds, 40);  // the good ones (every 6th + 2 of 6) went through
  EXPECT_GT(bad_sent, 60);
  EXPECT_EQ(svc.stop(), 0);
}

// Real time (the watchdog on): the board missing at start, then present,
// then pulled while the controller has gone quiet. Each state change is
// logged once: no line repeated per loop turn or per retry.
TEST(UsbService, LogsOncePerStateChange) {
  FakeBoard board;
  const std::string log = "/tmp/stk_usb_service_" + std::to_string(::getpid()) + ".log";
  lcm::LCM lcm(lcmUrl(7822));
  ASSERT_TRUE(lcm.good());
  Listener l;
  lcm.subscribe("STICKIES_HEARTBEAT", &Listener::onHeartbeat, &l);
  Service svc(7822, {"rig.clock=realtime", "projector.watchdog_ms=100"}, log);
  ASSERT_GT(svc.pid(), 0);
  l.pid = svc.pid();
  auto spin = [&](double seconds, const std::function<bool()>& until = {}) { return spinLcm(lcm, seconds, until); };
  ASSERT_TRUE(spin(20.0, [&] { return l.heartbeats > 0; })) << "no heartbeat from the service";
  spin(1.5);  // no board: ~10 retries at up to 200 ms
  board.plug();
  ASSERT_TRUE(spin(10.0, [&] { return board.receivedCount() >= 1; }));
  for (int64_t s = 0; s < 20; ++s) {
    const projector_cmd_t c = track(s);
    lcm.publish("STICKIES_PROJECTOR_CMD", &c);
    spin(0.0025);
  }
  // Seq 19 reached the board. Not necessarily last: once commands stop, the
  // projector's own hide (hide_after_ms, 10 ms) follows it, and a test that
  // polls slower than that (the service runs SCHED_FIFO as root) misses the
  // moment when 19 was the last.
  ASSERT_TRUE(spin(10.0, [&] {
    for (const auto& r : board.received())
      if (r.command.frame_seq == 19) return true;
    return false;
  }));
  board.unplug();  // and no more commands: the watchdog blanks, the board cannot take it
  spin(1.5);
  ASSERT_TRUE(svc.running());
  EXPECT_EQ(svc.stop(), 0);
  EXPECT_EQ(countLines(log, "content blanked"), 1u);
  EXPECT_EQ(countLines(log, "not on the bus"), 1u);
  EXPECT_EQ(countLines(log, "connected: bus 1"), 1u);
  EXPECT_EQ(countLines(log, "lost: gone"), 1u);
  EXPECT_LE(countLines(log, "not available"), 3u);  // one line per distinct reason
  EXPECT_LE(countLines(log, "[warning]"), 8u);
  std::ifstream f(log);
  std::printf("%s", std::string(std::istreambuf_iterator<char>(f), {}).c_str());
  std::remove(log.c_str());
}
}  // namespace
}  // namespace stickies
