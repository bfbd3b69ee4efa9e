// stickies-bench-transport: one-way latency between two processes for the
// transports of the loop. Not a Google Benchmark: it needs a second
// process, so it forks + execs itself as the sender.
//
//   stickies-bench-transport [--count N] [--rate HZ] [--port P] [--quick] [--modes a,b,...]
//
// The parent is the receiver; the child sends N messages paced at HZ
// (clock_nanosleep, absolute deadlines, like the loop's real-time rig). Every
// message carries its CLOCK_MONOTONIC send time, so the latency is truly one
// way (same machine, same clock): no ping-pong halving. The send time is taken
// right after the sender wakes up, before it copies the frame (so the frame
// modes include the 300 KB memcpy into the message / the ring slot). The
// receiver stamps on arrival in its handler, after it checked the payload.
// The first 32 messages are not timed (warm-up), only counted.
//
// Modes:
//   lcm200     a 200-byte LCM udpm message
//   lcm_frame  an inline 640x480 frame over LCM (recv_buf_size=4194304)
//   ring_lcm   the frame through the shm ring (common/transport/frame_ring.h)
//              + a 200-byte LCM notification; the receiver views the slot,
//              reads a checksum of it and checks stillValid()
//   unix200    a 200-byte datagram on a UNIX socketpair (an alternative
//              notification path for co-located processes, not LCM)
//   ring_unix  the shm ring + a 200-byte UNIX datagram notification
//   ep_lcm200  200 bytes through support::LcmEndpoint with the local bus off
//              (LCM alone, the services' code path)
//   bus200     the same with the local bus on (services/support/lcm_node.h:
//              a UNIX datagram to the receiver AND the LCM message; the
//              receiver keeps the first copy; a second one reaching the
//              handler counts as a bad payload)
// Each row also gives how late the sender's clock_nanosleep woke up (the
// floor any paced process on this machine sees).
//
// Exit status: 0, or 1 if --fail-on-loss and lcm200 / ring_lcm / ep_lcm200 /
// bus200 lost any or had bad payloads.
#include <sys/mman.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <lcm/lcm-cpp.hpp>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "support/lcm_node.h"
#include "support/sender_process.h"
#include "transport/frame_ring.h"
#include "util/stats.h"

namespace {

constexpr int kW = 640, kH = 480, kFrame = kW * kH;
constexpr uint32_t kMagic = 0x5354424bu;  // "STBK"
constexpr size_t kSmall = 200;
// The first messages are counted for loss but not timed (page faults of the
// ring's 16 slots and of the buffers on first use).
constexpr int64_t kWarmup = 32;

struct Header {
  uint32_t magic;
  int32_t slot;
  int64_t seq;
  int64_t send_ns;
  int64_t wake_late_ns;
  int64_t generation;
  uint64_t checksum;  // frame modes: sum of every 64th byte
};

using stickies::bench::monoNs;

uint64_t checksum(const uint8_t* p, size_t n) {
  uint64_t s = 0;
  for (size_t i = 0; i < n; i += 64) s += p[i];
  return s;
}

std::string lcmUrl(int port, bool big) {
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0" + (big ? "&recv_buf_size=4194304" : "");
}

bool usesRing(const std::string& m) { return m == "ring_lcm" || m == "ring_unix"; }
bool usesUnix(const std::string& m) { return m == "unix200" || m == "ring_unix"; }
// support::LcmEndpoint, as the services use it: with the local bus (bus200) or
// without (ep_lcm200, LCM alone through the same code).
bool usesEndpoint(const std::string& m) { return m == "bus200" || m == "ep_lcm200"; }
std::string busFor(const std::string& mode, const std::string& ring) {
  return mode == "bus200" ? "/dev/shm" + ring + "_bus" : "off";
}

// ---- sender (the child) ----------------------------------------------------
int runSender(const std::string& mode, int port, int count, double rate, int unix_fd, const std::string& ring) {
  lcm::LCM lcm(lcmUrl(port, mode == "lcm_frame"));
  if (!usesUnix(mode) && !lcm.good()) {
    std::fprintf(stderr, "sender: LCM init failed\n");
    return 2;
  }
  std::optional<stickies::support::LcmEndpoint> ep;
  if (usesEndpoint(mode)) ep.emplace(lcmUrl(port, false), busFor(mode, ring));
  const std::string channel = "BENCH";
  std::vector<uint8_t> src(kFrame);
  for (int i = 0; i < kFrame; ++i) src[static_cast<size_t>(i)] = static_cast<uint8_t>((i * 7) ^ (i >> 9));
  std::vector<uint8_t> msg(mode == "lcm_frame" ? sizeof(Header) + kFrame : kSmall, 0);
  std::optional<stickies::transport::FrameRingWriter> writer;
  if (usesRing(mode)) writer.emplace(stickies::transport::FrameRingWriter::create(ring, 16, kFrame));
  const int64_t period = static_cast<int64_t>(std::llround(1e9 / rate));
  int64_t next = monoNs() + 300000000;  // let the receiver settle
  for (int i = 0; i < count; ++i) {
    next += period;
    timespec ts{static_cast<time_t>(next / 1000000000), static_cast<long>(next % 1000000000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    Header h{};
    h.magic = kMagic;
    h.seq = i;
    h.send_ns = monoNs();
    h.wake_late_ns = h.send_ns - next;
    h.slot = -1;
    // Vary the frame a little so nothing can be cached away.
    src[static_cast<size_t>(i) % kFrame] ^= 1;
    if (mode == "lcm_frame") {
      std::memcpy(msg.data() + sizeof(Header), src.data(), kFrame);
      h.checksum = checksum(msg.data() + sizeof(Header), kFrame);
    } else if (usesRing(mode)) {
      stickies::transport::FrameInfo info{i, kW, kH, kW, static_cast<uint32_t>(kFrame)};
      uint8_t* px = writer->begin(info);
      std::memcpy(px, src.data(), kFrame);
      h.checksum = checksum(px, kFrame);
      const stickies::transport::SlotRef ref = writer->commit();
      h.slot = ref.slot;
      h.generation = ref.generation;
    }
    std::memcpy(msg.data(), &h, sizeof h);
    if (usesUnix(mode)) {
      if (send(unix_fd, msg.data(), msg.size(), 0) < 0) std::perror("sender: send");
    } else if (ep) {
      ep->publishBytes(channel, msg.data(), msg.size());
    } else {
      lcm.publish("BENCH", msg.data(), static_cast<unsigned>(msg.size()));
    }
  }
  return 0;
}

// ---- receiver (the parent) -------------------------------------------------
struct Row {
  std::string mode;
  int sent = 0, received = 0, bad = 0;
  std::vector<double> lat_us, late_us;
};

/// p: 0..100.
double pct(const std::vector<double>& v, double p) { return stickies::stats::percentile(v, p / 100.0); }

struct Receiver {
  Row* row;
  std::vector<char> seen;
  std::optional<stickies::transport::FrameRingReader> reader;
  std::string ring;
  std::string mode;

  void onBytes(const uint8_t* data, size_t n) {
    if (n < sizeof(Header)) {
      ++row->bad;
      return;
    }
    Header h;
    std::memcpy(&h, data, sizeof h);
    if (h.magic != kMagic || h.seq < 0 || h.seq >= static_cast<int64_t>(seen.size())) {
      ++row->bad;
      return;
    }
    bool ok = true;
    if (mode == "lcm_frame") {
      ok = n == sizeof(Header) + kFrame && checksum(data + sizeof(Header), kFrame) == h.checksum;
    } else if (usesRing(mode)) {
      if (!reader) reader = stickies::transport::FrameRingReader::tryOpen(ring);
      const stickies::transport::SlotRef ref{h.slot, h.generation};
      auto v = reader ? reader->view(ref) : std::nullopt;
      ok = v && checksum(v->pixels, v->info.bytes) == h.checksum && reader->stillValid(ref);
    }
    const int64_t now = monoNs();
    if (!ok) {
      ++row->bad;
      return;
    }
    if (seen[static_cast<size_t>(h.seq)]) {
      if (usesEndpoint(mode)) ++row->bad;  // the endpoint must have dropped the second copy
      return;
    }
    seen[static_cast<size_t>(h.seq)] = 1;
    ++row->received;
    if (h.seq < kWarmup) return;  // first use of every ring slot / socket buffer page: start-up, not steady state
    row->lat_us.push_back(static_cast<double>(now - h.send_ns) / 1e3);
    row->late_us.push_back(static_cast<double>(h.wake_late_ns) / 1e3);
  }
  void handle(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    onBytes(static_cast<const uint8_t*>(rbuf->data), rbuf->data_size);
  }
};

Row runMode(const char* self, const std::string& mode, int port, int count, double rate) {
  Row row;
  row.mode = mode;
  row.sent = count;
  const std::string ring = "/stk_bench_transport_" + std::to_string(getpid());
  Receiver rx;
  rx.row = &row;
  rx.seen.assign(static_cast<size_t>(count), 0);
  rx.ring = ring;
  rx.mode = mode;
  lcm::LCM lcm(lcmUrl(port, mode == "lcm_frame"));
  std::optional<stickies::support::LcmEndpoint> ep;
  int sv[2] = {-1, -1};
  if (usesEndpoint(mode)) {
    ep.emplace(lcmUrl(port, false), busFor(mode, ring));
    ep->subscribeBytes("BENCH", [&rx](const uint8_t* d, size_t n, int64_t) { rx.onBytes(d, n); });
  } else if (usesUnix(mode)) {
    if (socketpair(AF_UNIX, SOCK_DGRAM, 0, sv) != 0) {
      std::perror("socketpair");
      std::exit(2);
    }
  } else {
    if (!lcm.good()) {
      std::fprintf(stderr, "LCM init failed for %s\n", lcmUrl(port, false).c_str());
      std::exit(2);
    }
    lcm.subscribe("BENCH", &Receiver::handle, &rx);
  }
  stickies::bench::SenderProcess sender(self, {mode, std::to_string(port), std::to_string(count), std::to_string(rate),
                                               std::to_string(sv[1]), ring}, sv[0]);
  if (sv[1] >= 0) close(sv[1]);
  std::vector<uint8_t> buf(kFrame + 4096);
  // Receive until every message arrived, or 1 s of silence after the sender exited.
  const auto receive = [&](int timeout_ms) {
    if (usesUnix(mode)) {
      timeval tv{0, timeout_ms * 1000};
      setsockopt(sv[0], SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
      const ssize_t n = recv(sv[0], buf.data(), buf.size(), 0);
      if (n <= 0) return 0;
      rx.onBytes(buf.data(), static_cast<size_t>(n));
      return 1;
    }
    return ep ? ep->handle(timeout_ms) : lcm.handleTimeout(timeout_ms);
  };
  stickies::bench::receiveUntil(sender, receive, [&] { return row.received >= count; });
  sender.wait();
  if (!sender.ok()) std::fprintf(stderr, "%s: sender failed\n", mode.c_str());
  if (sv[0] >= 0) close(sv[0]);
  if (usesRing(mode)) shm_unlink(ring.c_str());
  ep.reset();
  if (mode == "bus200") std::filesystem::remove_all(busFor(mode, ring));
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 8 && std::string(argv[1]) == "--child")
    return runSender(argv[2], std::atoi(argv[3]), std::atoi(argv[4]), std::atof(argv[5]), std::atoi(argv[6]), argv[7]);
  int count = 4000, port = 7860;
  double rate = 400;
  bool fail_on_loss = false;
  std::string modes = "lcm200,lcm_frame,ring_lcm,unix200,ring_unix,ep_lcm200,bus200";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--count") count = std::atoi(next().c_str());
    else if (a == "--rate") rate = std::atof(next().c_str());
    else if (a == "--port") port = std::atoi(next().c_str());
    else if (a == "--modes") modes = next();
    else if (a == "--quick") count = 200;
    else if (a == "--fail-on-loss") fail_on_loss = true;
    else {
      std::printf(
          "usage: %s [--count N (4000)] [--rate HZ (400)] [--port P (7860)] [--quick (200 messages)]\n"
          "          [--modes lcm200,lcm_frame,ring_lcm,unix200,ring_unix,ep_lcm200,bus200] [--fail-on-loss]\n",
          argv[0]);
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  if (count < 1 || rate <= 0) {
    std::fprintf(stderr, "--count and --rate must be > 0\n");
    return 2;
  }
  std::vector<std::string> list;
  std::stringstream ss(modes);
  for (std::string m; std::getline(ss, m, ',');) list.push_back(m);
  for (const std::string& m : list)
    if (m != "lcm200" && m != "lcm_frame" && m != "ring_lcm" && m != "unix200" && m != "ring_unix" &&
        !usesEndpoint(m)) {
      std::fprintf(stderr, "unknown mode %s\n", m.c_str());
      return 2;
    }
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) < 0) load[0] = load[1] = load[2] = NAN;
  std::printf("stickies-bench-transport: one-way latency (us, CLOCK_MONOTONIC send -> receive), %d messages at %g Hz, "
              "load average %.2f %.2f %.2f\n",
              count, rate, load[0], load[1], load[2]);
  std::printf("%-10s %6s %6s %5s %8s %8s %8s %8s | %10s %10s\n", "mode", "sent", "recv", "lost", "p50_us", "p99_us",
              "max_us", "mean_us", "wake_p50", "wake_p99");
  std::fflush(stdout);
  int failures = 0;
  for (const std::string& m : list) {
    const Row r = runMode(argv[0], m, port, count, rate);
    double mean = 0;
    for (double v : r.lat_us) mean += v;
    mean = r.lat_us.empty() ? NAN : mean / static_cast<double>(r.lat_us.size());
    const int lost = r.sent - r.received;
    std::printf("%-10s %6d %6d %5d %8.1f %8.1f %8.1f %8.1f | %10.1f %10.1f%s\n", m.c_str(), r.sent, r.received, lost,
                pct(r.lat_us, 50), pct(r.lat_us, 99), pct(r.lat_us, 100), mean, pct(r.late_us, 50),
                pct(r.late_us, 99), r.bad ? "  (bad payloads!)" : "");
    std::fflush(stdout);
    if ((m == "lcm200" || m == "ring_lcm" || usesEndpoint(m)) && (lost > 0 || r.bad > 0)) ++failures;
  }
  std::printf("wake_*: how late the sender's clock_nanosleep woke up (us).\n");
  return fail_on_loss && failures ? 1 : 0;
}
