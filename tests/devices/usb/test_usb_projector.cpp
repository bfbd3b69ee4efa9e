// The usb projector backend (services/projector/usb_*) against a board
// played by umockdev (fake_board.h): libusb, usbdevfs and the wire protocol
// are the real ones; only the kernel and the board are played.
//
// Run under umockdev-wrapper (tests/devices/usb/CMakeLists.txt does).
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <thread>
#include <vector>

#include <unistd.h>

#include <lcm/lcm-cpp.hpp>

#include "command_check.h"
#include "umockdev_board.h"
#include "geometry/homography.h"
#include "support/convert.h"
#include "usb_command.h"
#include "usb_config.h"
#include "usb_projector.h"
#include "util/stats.h"

namespace stickies::projector {
namespace {

using FakeBoard = dmd_board::UmockdevBoard;
using dmd_board::nowNs;

// Short backoff and timeouts so that the tests are quick; the defaults are
// for a real board.
Config usbConfig(const std::string& extra = "") {
  return Config::parse("backend: usb\nusb:\n  reconnect_initial_ms: 20\n  reconnect_max_ms: 200\n" + extra,
                       "test.yaml");
}

// Calls poll() (as the service loop does) until pred holds or timeout_s.
// sleep_us = 0 spins (the latency measurement).
bool pumpUntil(UsbProjector& p, const std::function<bool()>& pred, double timeout_s = 5.0, int sleep_us = 500) {
  const int64_t until = nowNs() + static_cast<int64_t>(timeout_s * 1e9);
  while (nowNs() < until) {
    p.poll();
    if (pred()) return true;
    if (sleep_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(sleep_us));
  }
  p.poll();
  return pred();
}

void pumpFor(UsbProjector& p, double seconds) {
  pumpUntil(p, [] { return false; }, seconds);
}

Quad quadAt(double t) {
  return rectQuad(300.0 + 40.0 * std::cos(t), 200.0 + 40.0 * std::sin(t), 320.0 + 10.0 * std::sin(2 * t), 300.0);
}

projector_cmd_t trackCmd(int64_t seq, double t) {
  projector_cmd_t c{};
  c.seq = seq;
  c.mode = projector_cmd_t::MODE_TRACK;
  c.request_id = -1;
  const Quad q = quadAt(t);
  support::fromQuad(q, c.fiducial_corners);
  support::fromQuad(q, c.goal_corners);
  const auto h = homographyFrom4(unitSquare(), q);
  support::fromMat3(h ? *h : Mat3::Identity(), c.content_h);
  support::fromQuad(rectQuad(351.5, 223.5, 320, 320), c.init_rect);
  return c;
}

projector_cmd_t modeCmd(int8_t mode, int64_t seq) {
  projector_cmd_t c{};
  c.seq = seq;
  c.mode = mode;
  c.request_id = mode == projector_cmd_t::MODE_INIT ? 5 : -1;
  support::fromQuad(rectQuad(351.5, 223.5, 320, 320), c.init_rect);
  support::fromMat3(Mat3::Identity(), c.content_h);
  return c;
}

// What the board must receive for `cmd` sent as the link's n-th command:
// encoded here independently of the backend's send path.
device::CommandFrame expectedFrame(const projector_cmd_t& cmd, uint32_t link_seq) {
  device::CommandFrame f{};
  EXPECT_EQ(device::encode(toBoardCommand(cmd, link_seq), f), device::WireError::kOk);
  return f;
}

class UsbBoard : public ::testing::Test {
 protected:
  void SetUp() override { spdlog::set_level(spdlog::level::warn); }
  std::unique_ptr<UsbProjector> connect(const Config& cfg = usbConfig()) {
    board.plug();
    auto p = makeUsbProjectorFor(cfg);
    EXPECT_TRUE(pumpUntil(*p, [&] { return p->link().connected(); })) << p->describe();
    return p;
  }
  FakeBoard board;
};

TEST_F(UsbBoard, Connects) {
  auto p = connect();
  ASSERT_TRUE(p->link().connected());
  EXPECT_EQ(board.claims(), 1);
  EXPECT_NE(p->describe().find("1209:0001, connected"), std::string::npos) << p->describe();
  // A status arrives without any command (the board reports periodically).
  EXPECT_TRUE(pumpUntil(*p, [&] { return p->binaryFrame() >= 0; }));
  EXPECT_EQ(p->link().status()->mode, device::BoardMode::kBlank);
}


// Every kind of command, byte for byte as encoded from the message, in
// order, link_seq 1, 2, 3, ...; fields the mode does not use go out as
// zeros (a HOLD standing in for a rejected command keeps its NaNs home).
TEST_F(UsbBoard, CommandsArriveByteExact) {
  auto p = connect();
  std::vector<projector_cmd_t> sent;
  sent.push_back(modeCmd(projector_cmd_t::MODE_INIT, -1));
  for (int i = 0; i < 150; ++i) sent.push_back(trackCmd(i, 0.05 * i));
  projector_cmd_t held = trackCmd(150, 0.0);
  held.mode = projector_cmd_t::MODE_HOLD;
  held.fiducial_corners[0][0] = std::numeric_limits<double>::quiet_NaN();
  sent.push_back(held);
  sent.push_back(modeCmd(projector_cmd_t::MODE_BLANK, -2));
  sent.push_back(modeCmd(projector_cmd_t::MODE_TEST, -2));
  sent.push_back(modeCmd(projector_cmd_t::MODE_HOLD, 151));
  for (const auto& c : sent) {
    EXPECT_TRUE(p->apply(c));
    p->poll();
  }
  ASSERT_TRUE(pumpUntil(*p, [&] { return board.receivedCount() >= sent.size(); }))
      << board.receivedCount() << " of " << sent.size();
  pumpFor(*p, 0.05);
  const auto got = board.received();
  ASSERT_EQ(got.size(), sent.size());
  for (size_t i = 0; i < sent.size(); ++i) {
    SCOPED_TRACE("command " + std::to_string(i));
    ASSERT_EQ(got[i].error, device::WireError::kOk);
    const device::CommandFrame want = expectedFrame(sent[i], static_cast<uint32_t>(i + 1));
    ASSERT_EQ(got[i].bytes.size(), want.size());
    EXPECT_TRUE(std::equal(want.begin(), want.end(), got[i].bytes.begin()));
    const device::BoardCommand& b = got[i].command;
    EXPECT_EQ(b.link_seq, i + 1);
    EXPECT_EQ(static_cast<int>(b.mode), sent[i].mode);
    EXPECT_EQ(b.frame_seq, sent[i].seq);
    if (sent[i].mode == projector_cmd_t::MODE_TRACK) {
      for (int k = 0; k < 8; ++k) EXPECT_EQ(b.fiducial_corners[k], float(sent[i].fiducial_corners[k / 2][k % 2]));
      for (int k = 0; k < 9; ++k) EXPECT_EQ(b.content_h[k], float(sent[i].content_h[k / 3][k % 3]));
    } else {
      for (float v : b.fiducial_corners) EXPECT_EQ(v, 0.0f);
    }
    if (sent[i].mode == projector_cmd_t::MODE_INIT) {
      EXPECT_EQ(b.init_rect[2], 671.5f);
    }
  }
  EXPECT_EQ(p->link().stats().commands_completed, sent.size());
  EXPECT_EQ(p->link().stats().commands_invalid, 0u);
  // The board saw no gap and rejected nothing.
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().status() && p->link().status()->applied_link_seq == sent.size(); }));
  EXPECT_EQ(p->link().status()->rejected, 0u);
  EXPECT_EQ(p->link().status()->faults, 0u);
  EXPECT_EQ(p->link().status()->mode, device::BoardMode::kTest);  // HOLD kept it
}

// A command the protocol refuses never leaves the host and leaves no gap.
TEST_F(UsbBoard, InvalidCommandIsNotSent) {
  auto p = connect();
  projector_cmd_t bad = trackCmd(1, 0.0);
  bad.content_h[2][2] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(p->apply(bad));
  projector_cmd_t far = trackCmd(2, 0.0);
  far.fiducial_corners[1][0] = 1e6;
  EXPECT_FALSE(p->apply(far));
  projector_cmd_t mode = trackCmd(3, 0.0);
  mode.mode = 9;
  EXPECT_FALSE(p->apply(mode));
  EXPECT_TRUE(p->apply(trackCmd(4, 0.0)));
  ASSERT_TRUE(pumpUntil(*p, [&] { return board.receivedCount() == 1; }));
  EXPECT_EQ(board.received()[0].command.link_seq, 1u);
  EXPECT_EQ(board.received()[0].command.frame_seq, 4);
  EXPECT_EQ(p->link().stats().commands_invalid, 3u);
}

// The board's counter reaches binaryFrame(), from its latest status.
TEST_F(UsbBoard, StatusReachesBinaryFrame) {
  auto p = connect();
  ASSERT_TRUE(p->apply(trackCmd(10, 0.3)));
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().status() && p->link().status()->applied_link_seq == 1; }));
  const device::BoardStatus s1 = *p->link().status();
  EXPECT_EQ(s1.mode, device::BoardMode::kTrack);
  EXPECT_EQ(s1.applied_frame_seq, 10);
  EXPECT_NE(s1.phase, device::Phase::kNone);
  EXPECT_EQ(s1.temperature_centi_c, 4200);
  EXPECT_EQ(p->binaryFrame(), static_cast<int64_t>(s1.binary_frame));
  const auto sent = board.statusSent();
  EXPECT_TRUE(std::find(sent.begin(), sent.end(), s1) != sent.end());
  // 2400 binary frames/s on the board: 0.2 s later the counter moved on.
  pumpFor(*p, 0.2);
  EXPECT_GT(p->binaryFrame(), static_cast<int64_t>(s1.binary_frame) + 100);
  EXPECT_EQ(static_cast<uint64_t>(p->binaryFrame()), board.statusSent().back().binary_frame);
  EXPECT_GE(p->link().stats().status_ok, 5u);
  EXPECT_EQ(p->link().stats().status_invalid, 0u);
}

// Pulled out three times: the link notices, refuses commands meanwhile
// (counted, no crash, no hang), comes back on the new device node, resends
// the mode the board had, and the commands flow again.
TEST_F(UsbBoard, UnplugReplug) {
  auto p = connect();
  int64_t seq = 0;
  for (int round = 0; round < 3; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const size_t before = board.receivedCount();
    for (int i = 0; i < 20; ++i) ASSERT_TRUE(p->apply(trackCmd(seq++, 0.1 * i)));
    ASSERT_TRUE(pumpUntil(*p, [&] { return board.receivedCount() == before + 20; }));
    const std::string old_node = board.devnode();
    board.unplug();
    ASSERT_TRUE(pumpUntil(*p, [&] { return !p->link().connected(); }, 3.0));
    EXPECT_EQ(p->binaryFrame(), -1);
    const uint64_t offline = p->link().stats().commands_offline;
    for (int i = 0; i < 10; ++i) {
      EXPECT_FALSE(p->apply(trackCmd(seq++, 0.0)));
      pumpFor(*p, 0.01);
    }
    EXPECT_EQ(p->link().stats().commands_offline, offline + 10);
    const size_t while_away = board.receivedCount();
    board.plug();
    EXPECT_NE(board.devnode(), old_node);
    ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().connected(); }, 5.0));
    // First on the new connection: the last mode again (the last TRACK), link_seq 1.
    ASSERT_TRUE(pumpUntil(*p, [&] { return board.receivedCount() == while_away + 1; }));
    const auto first = board.received().back().command;
    EXPECT_EQ(first.link_seq, 1u);
    EXPECT_EQ(first.mode, device::BoardMode::kTrack);
    EXPECT_EQ(first.frame_seq, seq - 1);
    ASSERT_TRUE(p->apply(trackCmd(seq++, 0.0)));
    ASSERT_TRUE(pumpUntil(*p, [&] { return board.receivedCount() == while_away + 2; }));
    EXPECT_EQ(board.received().back().command.link_seq, 2u);
    EXPECT_TRUE(pumpUntil(*p, [&] { return p->binaryFrame() >= 0; }));
  }
  EXPECT_EQ(p->link().stats().connects, 4u);
  EXPECT_EQ(p->link().stats().disconnects, 3u);
  EXPECT_EQ(p->link().stats().commands_resent, 3u);
}

// No board at start: the service would keep running; the link retries with
// a growing period and connects once the board appears.
TEST_F(UsbBoard, MissingBoardAtStart) {
  auto p = makeUsbProjectorFor(usbConfig());
  const int64_t t0 = nowNs();
  pumpFor(*p, 0.5);
  EXPECT_FALSE(p->link().connected());
  EXPECT_FALSE(p->apply(modeCmd(projector_cmd_t::MODE_INIT, -1)));
  EXPECT_EQ(p->binaryFrame(), -1);
  // 20, 40, 80, 160, 200 ms...: a handful of attempts in 0.5 s, not hundreds.
  const uint64_t attempts = p->link().stats().open_attempts;
  EXPECT_GE(attempts, 3u);
  EXPECT_LE(attempts, 8u);
  const int64_t t_plug = nowNs();
  board.plug();
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().connected(); }, 3.0));
  std::printf("board found %.1f ms after it was plugged (%.0f ms after start), %llu attempts, hotplug %s\n",
              (nowNs() - t_plug) / 1e6, (nowNs() - t0) / 1e6,
              static_cast<unsigned long long>(p->link().stats().open_attempts),
              p->link().hotplugAvailable() ? "yes" : "no");
  // The INIT asked for while away is the board's first command.
  ASSERT_TRUE(pumpUntil(*p, [&] { return board.receivedCount() == 1; }));
  EXPECT_EQ(board.received()[0].command.mode, device::BoardMode::kInit);
}

TEST_F(UsbBoard, StallsAreCleared) {
  auto p = connect();
  board.stallNextCommand();
  ASSERT_TRUE(p->apply(trackCmd(1, 0.0)));  // stalls: this one is lost
  ASSERT_TRUE(pumpUntil(*p, [&] { return board.clearHalts(0x01) == 1; }));
  EXPECT_EQ(p->link().stats().command_stalls, 1u);
  ASSERT_TRUE(p->apply(trackCmd(2, 0.0)));
  ASSERT_TRUE(pumpUntil(*p, [&] { return board.receivedCount() == 1; }));
  EXPECT_EQ(board.received()[0].command.frame_seq, 2);
  // The board notices the lost one as a gap in link_seq and says so.
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().status() && p->link().status()->applied_link_seq == 2; }));
  EXPECT_TRUE(p->link().status()->faults & device::fault::kSequenceGap);

  board.stallNextStatus();
  const uint64_t ok = p->link().stats().status_ok;
  ASSERT_TRUE(pumpUntil(*p, [&] { return board.clearHalts(0x81) == 1; }));
  EXPECT_EQ(p->link().stats().status_stalls, 1u);
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().stats().status_ok > ok + 2; }));
  EXPECT_TRUE(p->link().connected());
}

// Replies the host must refuse: counted, ignored, and the next good one is used.
TEST_F(UsbBoard, ShortAndGarbageStatusIgnored) {
  auto p = connect();
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().status().has_value(); }));
  for (auto kind : {FakeBoard::BadReply::kShort, FakeBoard::BadReply::kGarbage, FakeBoard::BadReply::kBadCrc,
                    FakeBoard::BadReply::kOversized, FakeBoard::BadReply::kBadField, FakeBoard::BadReply::kShort})
    board.sendBadReply(kind);
  ASSERT_TRUE(pumpUntil(*p, [&] { return board.badRepliesSent() == 6; }));
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().stats().status_invalid == 6; }));
  EXPECT_EQ(p->link().stats().status_short, 2u);
  ASSERT_TRUE(p->apply(trackCmd(77, 0.0)));
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().status()->applied_frame_seq == 77; }));
  // Every status the host kept is one the board sent as valid.
  const auto valid = board.statusSent();
  EXPECT_TRUE(std::find(valid.begin(), valid.end(), *p->link().status()) != valid.end());
  EXPECT_EQ(p->link().stats().status_invalid, 6u);
  EXPECT_TRUE(p->link().connected());
}

// The status endpoint goes quiet: the read times out (counted, logged once)
// and commands keep flowing meanwhile: they never wait behind a status read.
TEST_F(UsbBoard, SilentBoardTimesOut) {
  auto p = connect(usbConfig("  status_timeout_ms: 100\n"));
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().status().has_value(); }));
  board.setSilent(true);
  for (int i = 0; i < 50; ++i) {
    ASSERT_TRUE(p->apply(trackCmd(i, 0.02 * i)));
    pumpFor(*p, 0.01);
  }
  ASSERT_TRUE(pumpUntil(*p, [&] { return board.receivedCount() == 50; }));
  EXPECT_GE(p->link().stats().status_timeouts, 2u);
  board.setSilent(false);
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().status()->applied_link_seq == 50; }));
  EXPECT_TRUE(p->link().connected());
}

bool sawGap(const FakeBoard& board) {
  for (const auto& st : board.statusSent())
    if (st.faults & device::fault::kSequenceGap) return true;
  return false;
}

// More commands than transfers + queue: the oldest waiting ones are
// dropped (counted), the newest go out in order, the board flags the gap.
TEST_F(UsbBoard, QueueOverflowDropsOldest) {
  auto p = connect(usbConfig("  transfers_in_flight: 2\n  queue_depth: 8\n"));
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(p->apply(trackCmd(i, 0.0)));  // no poll(): nothing completes
  ASSERT_TRUE(pumpUntil(*p, [&] { return board.receivedCount() == 10; }));
  pumpFor(*p, 0.05);
  const auto got = board.received();
  ASSERT_EQ(got.size(), 10u);
  // 0 and 1 in flight at once, 42..49 the newest that waited.
  EXPECT_EQ(got[0].command.frame_seq, 0);
  EXPECT_EQ(got[1].command.frame_seq, 1);
  for (int k = 0; k < 8; ++k) EXPECT_EQ(got[2 + k].command.frame_seq, 42 + k);
  EXPECT_EQ(p->link().stats().commands_dropped, 40u);
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().status()->applied_link_seq == 50; }));
  EXPECT_TRUE(sawGap(board));
  EXPECT_EQ(p->link().stats().status_invalid, 0u);  // so the host got that status too
}

// A wedged board that stops taking commands: each one times out after
// command_timeout_ms (counted), the link stays up, and the commands sent
// once the board takes them again arrive.
TEST_F(UsbBoard, CommandTimeouts) {
  auto p = connect(usbConfig("  command_timeout_ms: 50\n"));
  board.setStuck(true);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(p->apply(trackCmd(i, 0.0)));
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().stats().command_timeouts == 3; }, 3.0))
      << p->link().stats().command_timeouts;
  EXPECT_EQ(board.receivedCount(), 0u);
  EXPECT_TRUE(p->link().connected());
  board.setStuck(false);
  ASSERT_TRUE(p->apply(trackCmd(10, 0.0)));
  ASSERT_TRUE(pumpUntil(*p, [&] { return board.receivedCount() == 1; }));
  EXPECT_EQ(board.received()[0].command.frame_seq, 10);
  EXPECT_EQ(board.received()[0].command.link_seq, 4u);  // 1..3 timed out: the board sees the gap
  EXPECT_EQ(p->link().stats().commands_completed, 1u);
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().status()->applied_link_seq == 4; }));
  EXPECT_TRUE(sawGap(board));
}

// A second program (here a second link) cannot claim the interface while
// the first holds it: BUSY, retried, and it takes over once the first closes.
TEST_F(UsbBoard, SecondHostWaitsForTheInterface) {
  auto first = connect();
  auto second = makeUsbProjectorFor(usbConfig());
  pumpFor(*second, 0.3);
  EXPECT_FALSE(second->link().connected());
  EXPECT_GE(second->link().stats().open_attempts, 2u);
  first.reset();
  ASSERT_TRUE(pumpUntil(*second, [&] { return second->link().connected(); }, 3.0));
  ASSERT_TRUE(second->apply(trackCmd(5, 0.0)));
  ASSERT_TRUE(pumpUntil(*second, [&] { return board.receivedCount() == 1; }));
}

// With libusb hotplug (libusb 1.0.26 here has it) a board that appears is
// opened at once, not at the next backoff retry 2 s later.
TEST_F(UsbBoard, HotplugArrivalConnectsAtOnce) {
  auto p = makeUsbProjectorFor(
      Config::parse("usb:\n  reconnect_initial_ms: 2000\n  reconnect_max_ms: 2000\n", "test.yaml"));
  ASSERT_TRUE(p->link().hotplugAvailable()) << "libusb here has no hotplug: the backoff is all there is";
  pumpFor(*p, 0.2);  // the first attempt failed; the next retry is 2 s away
  ASSERT_EQ(p->link().stats().open_attempts, 1u);
  const int64_t t0 = nowNs();
  board.plug();
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().connected(); }, 1.5));
  const double ms = (nowNs() - t0) / 1e6;
  std::printf("hotplug: connected %.1f ms after the board appeared\n", ms);
  EXPECT_LT(ms, 1500.0);
  EXPECT_EQ(p->link().stats().open_attempts, 2u);
}

TEST_F(UsbBoard, SerialMustMatch) {
  board.plug();
  auto wrong = makeUsbProjectorFor(usbConfig("  serial: STK-OTHER\n"));
  pumpFor(*wrong, 0.3);
  EXPECT_FALSE(wrong->link().connected());
  EXPECT_GE(wrong->link().stats().open_attempts, 2u);
  EXPECT_EQ(board.claims(), 0);
  wrong.reset();
  auto right = makeUsbProjectorFor(usbConfig("  serial: STK-TEST-0001\n"));
  ASSERT_TRUE(pumpUntil(*right, [&] { return right->link().connected(); }));
  EXPECT_NE(right->describe().find("serial STK-TEST-0001"), std::string::npos);
}

TEST_F(UsbBoard, ConfigErrors) {
  auto expectError = [](const std::string& yaml, const std::string& what) {
    try {
      makeUsbProjectorFor(Config::parse("usb:\n" + yaml, "hw.yaml"));
      ADD_FAILURE() << "no error for " << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expectError("  vid: 0x10000\n", "hw.yaml: usb.vid: must be a 16-bit vendor id");
  expectError("  pid: -1\n", "hw.yaml: usb.pid:");
  expectError("  endpoint_in: 0x01\n", "hw.yaml: usb.endpoint_in: must be an IN endpoint");
  expectError("  endpoint_out: 0x81\n", "hw.yaml: usb.endpoint_out: must be an OUT endpoint");
  expectError("  command_timeout_ms: 0\n", "hw.yaml: usb.command_timeout_ms");
  expectError("  reconnect_initial_ms: 500\n  reconnect_max_ms: 100\n", "hw.yaml: usb.reconnect_max_ms");
  expectError("  vendor: 1\n", "hw.yaml: usb.vendor: unknown key");
  expectError("  vid: abc\n", "hw.yaml: usb.vid");
  // Hex is how USB ids are written.
  const UsbConfig u = parseUsbConfig(Config::parse("vid: 0x1d50\npid: 0x6018\n", "hw.yaml"));
  EXPECT_EQ(u.vid, 0x1d50);
  EXPECT_EQ(u.pid, 0x6018);
}

// The udev rule, the hardware config and the defaults name the same board.
TEST_F(UsbBoard, UdevRuleAndHardwareConfigAgree) {
  std::ifstream rule_file(std::string(STICKIES_SOURCE_DIR) + "/configs/udev/71-stickies-dmd.rules");
  ASSERT_TRUE(rule_file.good());
  std::string line, rule;
  while (std::getline(rule_file, line))
    if (!line.empty() && line[0] != '#') rule += line;
  char want[128];
  const UsbConfig defaults;
  std::snprintf(want, sizeof want, "ATTR{idVendor}==\"%04x\", ATTR{idProduct}==\"%04x\"", defaults.vid, defaults.pid);
  EXPECT_NE(rule.find(want), std::string::npos) << rule;
  EXPECT_NE(rule.find("SUBSYSTEM==\"usb\""), std::string::npos);
  EXPECT_NE(rule.find("TAG+=\"uaccess\""), std::string::npos);
  const Config hw = Config::load(std::string(STICKIES_SOURCE_DIR) + "/configs/hardware/basler_acA640-750um.yaml");
  const Config proj = hw.section("projector");
  EXPECT_EQ(proj.get<std::string>("backend"), "usb");
  const UsbConfig u = parseUsbConfig(proj.section("usb"));
  EXPECT_EQ(u.vid, defaults.vid);
  EXPECT_EQ(u.pid, defaults.pid);
  EXPECT_EQ(u.endpoint_out, defaults.endpoint_out);
  EXPECT_EQ(u.endpoint_in, defaults.endpoint_in);
}

// A recorded session (an LCM log of STICKIES_PROJECTOR_CMD, written here in
// lcm-logger's format: start-up INIT, 400 TRACK frames on a circle, a
// command the projector must reject, a mode change, BLANK) is played back
// through the projector service's gate (checkCommand; rejected -> HOLD) into
// the backend: every command reaches the board, in the log's order.
TEST_F(UsbBoard, ReplayRecordedSession) {
  const std::string log_path = (std::filesystem::temp_directory_path() /
                                ("stk_usb_replay_" + std::to_string(::getpid()) + ".lcmlog")).string();
  const std::string channel = "STICKIES_PROJECTOR_CMD";
  std::vector<projector_cmd_t> session;
  session.push_back(modeCmd(projector_cmd_t::MODE_INIT, -1));
  for (int i = 0; i < 400; ++i) {
    session.push_back(trackCmd(i, 2.0 * std::numbers::pi * 4.0 * i / 400.0));
    if (i == 200) {  // a degenerate quad: the projector refuses to show it
      projector_cmd_t bad = trackCmd(i, 0.0);
      for (auto& corner : bad.fiducial_corners) corner[0] = corner[1] = 10.0;
      session.push_back(bad);
    }
  }
  session.push_back(modeCmd(projector_cmd_t::MODE_INIT, -2));
  session.push_back(modeCmd(projector_cmd_t::MODE_BLANK, -2));
  {
    lcm::LogFile log(log_path, "w");
    ASSERT_TRUE(log.good());
    int64_t t = 1700000000000000;
    for (auto& c : session) {
      c.publish_utime = c.exposure_utime = c.input_utime = (t += 2500);
      std::vector<uint8_t> buf(static_cast<size_t>(c.getEncodedSize()));
      c.encode(buf.data(), 0, static_cast<int>(buf.size()));
      lcm::LogEvent ev{};
      ev.timestamp = t;
      ev.channel = channel;
      ev.datalen = static_cast<int32_t>(buf.size());
      ev.data = buf.data();
      ASSERT_EQ(log.writeEvent(&ev), 0);
    }
  }

  auto p = connect();
  const CommandLimits limits{};
  std::vector<projector_cmd_t> applied;
  {
    lcm::LogFile log(log_path, "r");
    ASSERT_TRUE(log.good());
    while (const lcm::LogEvent* ev = log.readNextEvent()) {
      if (ev->channel != channel) continue;
      projector_cmd_t m;
      ASSERT_GE(m.decode(ev->data, 0, ev->datalen), 0);
      if (!checkCommand(m, limits).empty()) m.mode = projector_cmd_t::MODE_HOLD;  // as the service does
      ASSERT_TRUE(p->apply(m));
      applied.push_back(m);
      p->poll();
    }
  }
  std::filesystem::remove(log_path);
  ASSERT_EQ(applied.size(), session.size());
  ASSERT_TRUE(pumpUntil(*p, [&] { return board.receivedCount() >= applied.size(); }, 20.0))
      << board.receivedCount() << " of " << applied.size();
  const auto got = board.received();
  ASSERT_EQ(got.size(), applied.size());
  int holds = 0;
  for (size_t i = 0; i < applied.size(); ++i) {
    ASSERT_EQ(got[i].error, device::WireError::kOk) << i;
    const device::CommandFrame want = expectedFrame(applied[i], static_cast<uint32_t>(i + 1));
    ASSERT_TRUE(std::equal(want.begin(), want.end(), got[i].bytes.begin())) << "command " << i;
    holds += got[i].command.mode == device::BoardMode::kHold;
  }
  EXPECT_EQ(holds, 1);  // the rejected one, as HOLD
  EXPECT_EQ(p->link().stats().commands_dropped, 0u);
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().status()->applied_link_seq == applied.size(); }));
  EXPECT_EQ(p->link().status()->mode, device::BoardMode::kBlank);
  EXPECT_EQ(p->link().status()->faults, 0u);
}

// Figures for docs/projector-protocol.md ("Tested against"): a command's
// round trip (apply -> board -> status naming it back at the host) one at a
// time, then a burst. Bounds are loose: the machine is shared.
TEST_F(UsbBoard, RoundTripRate) {
  auto p = connect();
  ASSERT_TRUE(pumpUntil(*p, [&] { return p->link().status().has_value(); }));
  const int n = 1000;
  std::vector<double> rtt_us;
  const uint64_t ioctls0 = board.ioctls(), empty0 = board.emptyReaps();
  const int64_t t_start = nowNs();
  for (int i = 1; i <= n; ++i) {
    const int64_t t0 = nowNs();
    ASSERT_TRUE(p->apply(trackCmd(i, 0.01 * i)));
    ASSERT_TRUE(pumpUntil(
        *p, [&] { return p->link().status() && p->link().status()->applied_link_seq == static_cast<uint32_t>(i); },
        5.0, 0));
    rtt_us.push_back((nowNs() - t0) / 1e3);
  }
  const double rt_per_s = n / ((nowNs() - t_start) / 1e9);
  const double ioctls_per_rt = double(board.ioctls() - ioctls0) / n;
  const double empty_per_rt = double(board.emptyReaps() - empty0) / n;
  const double p50 = stats::percentile(rtt_us, 0.50), p99 = stats::percentile(rtt_us, 0.99),
               worst = stats::percentile(rtt_us, 1.0);

  const int burst = 3000;
  const size_t before = board.receivedCount();
  const uint64_t ioctls1 = board.ioctls();
  const int64_t b0 = nowNs();
  for (int i = 0; i < burst; ++i) {
    // At most 32 outstanding (in flight + queued), so that none is dropped.
    ASSERT_TRUE(pumpUntil(*p, [&] { return board.receivedCount() + 32 > before + i; }, 5.0, 0));
    ASSERT_TRUE(p->apply(trackCmd(n + i, 0.01 * i)));
  }
  ASSERT_TRUE(pumpUntil(*p, [&] { return board.receivedCount() == before + burst; }, 30.0, 0));
  const double burst_per_s = burst / ((nowNs() - b0) / 1e9);
  const double ioctls_per_cmd = double(board.ioctls() - ioctls1) / burst;
  const auto got = board.received();
  for (int i = 0; i < burst; ++i) ASSERT_EQ(got[before + i].command.frame_seq, n + i);  // in order
  const auto& st = p->link().stats();
  std::printf("round trips: %d in sequence, %.0f /s, latency p50 %.0f us, p99 %.0f us, max %.0f us; "
              "%.1f ioctls each (%.1f empty reaps)\n",
              n, rt_per_s, p50, p99, worst, ioctls_per_rt, empty_per_rt);
  std::printf("burst: %d commands in %.2f s = %.0f commands/s (up to 32 outstanding, %d transfers in flight), "
              "dropped %llu\n",
              burst, burst / burst_per_s, burst_per_s, UsbConfig{}.transfers_in_flight,
              static_cast<unsigned long long>(st.commands_dropped));
  std::printf("burst: %.1f ioctls per command\n", ioctls_per_cmd);
  // Sanity, not a performance gate: measured 250-990 /s and 270-800 /s at
  // load 6-9 on 2 vCPUs (docs/projector-protocol.md).
  EXPECT_GT(rt_per_s, 50.0);
  EXPECT_LT(p50, 20000.0);
  EXPECT_GT(burst_per_s, 50.0);
}
}  // namespace
}  // namespace stickies::projector
