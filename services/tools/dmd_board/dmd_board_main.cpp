// stickies-dmd-board: the twin's DMD controller board, at its USB wire
// interface (configs/twin.yaml, docs/twin.md). It is the projector's launcher:
//
//   umockdev-wrapper stickies-dmd-board <stickies-projector> [the service's arguments]
//
// It forks before anything else. The child plays the board: a umockdev
// testbed holding a USB device that speaks docs/projector-protocol.md
// (version 3) through usbdevfs (umockdev_board.h). The parent then execs the
// projector with UMOCKDEV_DIR set to that testbed, so the projector keeps the
// pid the supervisor started (its heartbeats are checked against it) and its
// usb backend finds the board as it would find a real one. The board dies
// with the projector (PR_SET_PDEATHSIG) and comes back with its restart.
//
// The board's two sides:
//   - every command the projector sends over USB goes, decoded, to the
//     virtual rig's projector (STICKIES_SIM_PROJECTOR): rig_sim learns what
//     is projected only through this board;
//   - the rig is the DMD's sequencer and mirrors: what it reports it showed
//     (STICKIES_SIM_PROJECTOR_STATUS, after each rendered frame) is what the
//     board's version-3 status says is on the mirrors since which binary
//     frame.
#include <poll.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "stickies/projector_device_status_t.hpp"
#include "support/lcm_node.h"
#include "support/service_main.h"
#include "umockdev_board.h"
#include "usb_command.h"
#include "util/channels.h"
#include "stickies_version.h"

namespace stickies {
namespace {

constexpr int kReadyTimeoutMs = 20000;  ///< the board's testbed up before the projector starts

int runBoard(const support::ServiceContext& ctx, int ready_fd) {
  const Config rig = ctx.root.sectionOr("rig");
  dmd_board::UmockdevBoard::Options o;
  o.mirrors_from_show = true;
  o.keep_record = false;
  o.binary_per_slot = rig.get<int>("binary_per_camera", 6);
  const Config usb = ctx.root.sectionOr("projector").sectionOr("usb");
  if (usb.has("serial") && !usb.get<std::string>("serial").empty()) o.serial = usb.get<std::string>("serial");
  dmd_board::UmockdevBoard board(o);
  board.plug();
  const std::string dir = board.testbedDir() + "\n";
  if (::write(ready_fd, dir.data(), dir.size()) != static_cast<ssize_t>(dir.size())) return 1;
  ::close(ready_fd);

  const Channels ch = parseChannels(ctx.root);
  support::LcmEndpoint lcm(support::parseLcmUrls(ctx.root).control);
  int64_t statuses = 0, bad = 0, forwarded = 0;
  lcm.subscribe<projector_device_status_t>(ch.sim_projector_status, [&](const projector_device_status_t& m, int64_t) {
    const bool mode_ok = m.mode == projector_cmd_t::MODE_TRACK || m.mode == projector_cmd_t::MODE_INIT ||
                         m.mode == projector_cmd_t::MODE_BLANK || m.mode == projector_cmd_t::MODE_TEST;
    if (!mode_ok || m.binary_frame < 0 || m.first_binary_frame < 0 || m.first_binary_frame > m.binary_frame ||
        m.sequence_start_binary_frame < 0 || m.sequence_start_binary_frame > m.binary_frame) {
      if (bad++ % 1000 == 0) spdlog::warn("dmd_board: a rig status the board cannot show ignored ({} so far)", bad);
      return;
    }
    dmd_board::UmockdevBoard::Mirrors now;
    now.binary_frame = static_cast<uint64_t>(m.binary_frame);
    now.mode = static_cast<device::BoardMode>(m.mode);
    now.frame_seq = m.cmd_seq;
    now.since = static_cast<uint64_t>(m.first_binary_frame);
    now.sequence_start = static_cast<uint64_t>(m.sequence_start_binary_frame);
    board.show(now);
    ++statuses;
  });
  spdlog::info("dmd_board: board {} on the umockdev testbed {}; commands to {}, mirrors from {}", o.serial,
               board.testbedDir(), ch.sim_projector, ch.sim_projector_status);
  while (!ctx.stopRequested()) {
    lcm.handle(1);
    for (const device::BoardCommand& c : board.takeCommands()) {
      lcm.publish(ch.sim_projector, projector::fromBoardCommand(c));
      ++forwarded;
    }
  }
  spdlog::info("dmd_board: {} commands to the rig, {} statuses of its mirrors, {} ignored", forwarded, statuses, bad);
  return 0;
}

/// The testbed's directory from the board (one line), or "" after the timeout.
std::string awaitBoard(int fd) {
  std::string line;
  pollfd p{fd, POLLIN, 0};
  while (line.find('\n') == std::string::npos) {
    if (::poll(&p, 1, kReadyTimeoutMs) <= 0) return "";
    char buf[512];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) return "";
    line.append(buf, static_cast<size_t>(n));
  }
  return line.substr(0, line.find('\n'));
}

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) {
  constexpr const char* kUsage =
      "usage: umockdev-wrapper stickies-dmd-board <projector binary> [its arguments]\n"
      "The twin's DMD board at its USB wire interface: the projector's launcher in configs/twin.yaml\n"
      "(docs/twin.md). The arguments after the projector binary are the service's own (--config ...).\n"
      "  -h, --help     this text\n"
      "  --version      the version\n";
  if (argc == 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (argc == 2 && std::strcmp(argv[1], "--version") == 0) {
    std::puts("stickies-dmd-board " STICKIES_VERSION);
    return 0;
  }
  if (argc < 2 || argv[1][0] == '-') {
    std::fputs(kUsage, stderr);
    return 2;
  }
  int fds[2];
  if (::pipe(fds) != 0) return std::perror("stickies-dmd-board: pipe"), 1;
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) return std::perror("stickies-dmd-board: fork"), 1;
  if (pid == 0) {
    ::close(fds[0]);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // the board goes with its projector
    if (::getppid() != parent) return 1;
    // The service's own arguments (argv[1] stands in for the program name),
    // under a name of its own: its log is logs/dmd_board.log, not the projector's.
    std::vector<char*> args(argv + 1, argv + argc);
    static char kName[] = "dmd_board";
    for (size_t i = 0; i + 1 < args.size(); ++i)
      if (std::strcmp(args[i], "--name") == 0) args[i + 1] = kName;
    return stickies::support::runService("dmd_board", static_cast<int>(args.size()), args.data(),
                                         [&](const stickies::support::ServiceContext& ctx) {
                                           return stickies::runBoard(ctx, fds[1]);
                                         });
  }
  ::close(fds[1]);
  const std::string dir = stickies::awaitBoard(fds[0]);
  ::close(fds[0]);
  if (dir.empty()) {
    std::fprintf(stderr, "stickies-dmd-board: the board did not come up (is this under umockdev-wrapper?)\n");
    ::kill(pid, SIGTERM);
    return 1;
  }
  ::setenv("UMOCKDEV_DIR", dir.c_str(), 1);
  ::execv(argv[1], argv + 1);
  std::fprintf(stderr, "stickies-dmd-board: exec %s: %s\n", argv[1], std::strerror(errno));
  ::kill(pid, SIGTERM);
  return 1;
}
