// stickies-bench-fanout: what a udpm message a process does not subscribe
// to costs it, and what a partition of the channels into groups (URLs)
// would save (docs/realtime.md, "wake-ups per frame").
//   stickies-bench-fanout [--frames N (4000)] [--rate HZ (400)] [--others K (10)] [--port P (7870)]
// A forked sender publishes, per frame, one 200-byte message on WANTED and K
// on other channels, at HZ frames a second. This process subscribes to
// WANTED only, and measures, per frame: its CPU time (every thread, LCM's
// receive thread included), its voluntary context switches (sleeps ended
// by a wake-up) and WANTED's one-way latency. Three layouts, each run once:
//   shared       the K others on WANTED's URL (today: one control URL)
//   partitioned  the K others on a second URL (port + 1) nobody here joins
//   local        WANTED comes as a UNIX datagram (a local bus), everything
//                still goes out on udpm (the mirror's part), and this
//                process joins no udpm group
// CPU times are skewed by a shared machine's load; the context switches
// are counts, but a loaded machine batches datagrams per wake-up.
#include <lcm/lcm-cpp.hpp>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "support/sender_process.h"
#include "util/stats.h"

namespace {

constexpr size_t kSize = 200;

using stickies::bench::monoNs;

double cpuUs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

long voluntarySwitches() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);  // every thread of the process
  return ru.ru_nvcsw;
}

std::string url(int port) { return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0&recv_buf_size=4194304"; }

// The sender: frame f's WANTED carries (f, send time); the others are padding.
enum class Layout { kShared, kPartitioned, kLocal };

const char* name(Layout l) { return l == Layout::kShared ? "shared" : l == Layout::kPartitioned ? "partitioned" : "local"; }

int runSender(int port, Layout layout, int frames, double rate, int others, int local_fd) {
  const bool partitioned = layout == Layout::kPartitioned;
  lcm::LCM a(url(port)), b(url(port + 1));
  lcm::LCM& other = partitioned ? b : a;
  if (!a.good() || !b.good()) return 2;
  std::vector<uint8_t> msg(kSize, 0);
  const int64_t period = static_cast<int64_t>(1e9 / rate), t0 = monoNs() + 300000000;  // the receiver settles
  for (int f = 0; f < frames; ++f) {
    const int64_t due = t0 + f * period;
    while (monoNs() < due) {
      const int64_t left = due - monoNs();
      if (left > 0) {
        timespec ts{0, static_cast<long>(left)};
        nanosleep(&ts, nullptr);
      }
    }
    // The others first, as the loop's other hops come before the next frame's.
    for (int k = 0; k < others; ++k) {
      const std::string ch = "OTHER_" + std::to_string(k);
      other.publish(ch, msg.data(), static_cast<unsigned>(msg.size()));
    }
    const int64_t now = monoNs();
    std::memcpy(msg.data(), &f, sizeof f);
    std::memcpy(msg.data() + 8, &now, sizeof now);
    if (local_fd >= 0) (void)send(local_fd, msg.data(), msg.size(), 0);
    a.publish("WANTED", msg.data(), static_cast<unsigned>(msg.size()));
  }
  return 0;
}

struct Result {
  int received = 0;
  double cpu_us_per_frame = 0, switches_per_frame = 0, p50_us = 0, p99_us = 0;
};

struct Listener {
  std::vector<double> lat_us;
  int64_t first = -1, last = -1;
  void handle(const lcm::ReceiveBuffer* rb, const std::string&) { onBytes(rb->data, rb->data_size); }
  void onBytes(const void* data, size_t n) {
    if (n < 16) return;
    int64_t sent = 0;
    std::memcpy(&sent, static_cast<const uint8_t*>(data) + 8, sizeof sent);
    lat_us.push_back(static_cast<double>(monoNs() - sent) * 1e-3);
  }
};

Result runLayout(const char* self, int port, Layout layout, int frames, double rate, int others) {
  Listener l;
  l.lat_us.reserve(static_cast<size_t>(frames));
  std::optional<lcm::LCM> lcm;  // not opened for kLocal: the process joins no group
  int sv[2] = {-1, -1};
  if (layout == Layout::kLocal) {
    if (socketpair(AF_UNIX, SOCK_DGRAM, 0, sv) != 0) {
      std::perror("socketpair");
      std::exit(2);
    }
  } else {
    lcm.emplace(url(port));
    if (!lcm->good()) {
      std::fprintf(stderr, "stickies-bench-fanout: cannot open %s\n", url(port).c_str());
      std::exit(2);
    }
    lcm->subscribe("WANTED", &Listener::handle, &l);
  }
  stickies::bench::SenderProcess sender(self, {std::to_string(port), std::to_string(static_cast<int>(layout)),
                                               std::to_string(frames), std::to_string(rate), std::to_string(others),
                                               std::to_string(sv[1])}, sv[0]);
  if (sv[1] >= 0) close(sv[1]);
  uint8_t buf[4096];
  // Count from the first WANTED to the last: start-up and the tail are not the steady state.
  double cpu0 = 0;
  long sw0 = 0;
  bool started = false;
  const auto receive = [&](int timeout_ms) {
    int got = 0;
    if (lcm) {
      got = lcm->handleTimeout(timeout_ms);
    } else {
      pollfd pfd{sv[0], POLLIN, 0};
      if (poll(&pfd, 1, timeout_ms) > 0) {
        for (ssize_t n; (n = recv(sv[0], buf, sizeof buf, MSG_DONTWAIT)) > 0; ++got)
          l.onBytes(buf, static_cast<size_t>(n));
      }
    }
    if (!started && !l.lat_us.empty()) {
      started = true;
      cpu0 = cpuUs();
      sw0 = voluntarySwitches();
      l.lat_us.clear();
    }
    return got;
  };
  // The first is not counted.
  stickies::bench::receiveUntil(sender, receive, [&] { return static_cast<int>(l.lat_us.size()) >= frames - 1; });
  Result r;
  const double cpu1 = cpuUs();
  const long sw1 = voluntarySwitches();
  sender.wait();
  if (sv[0] >= 0) close(sv[0]);
  r.received = static_cast<int>(l.lat_us.size());
  const double n = std::max(1, r.received);
  r.cpu_us_per_frame = (cpu1 - cpu0) / n;
  r.switches_per_frame = static_cast<double>(sw1 - sw0) / n;
  if (!l.lat_us.empty()) {
    r.p50_us = stickies::stats::percentile(l.lat_us, 0.5);
    r.p99_us = stickies::stats::percentile(l.lat_us, 0.99);
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 8 && std::string(argv[1]) == "--child")
    return runSender(std::atoi(argv[2]), static_cast<Layout>(std::atoi(argv[3])), std::atoi(argv[4]),
                     std::atof(argv[5]), std::atoi(argv[6]), std::atoi(argv[7]));
  int frames = 4000, port = 7870, others = 10;
  double rate = 400;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s: %s needs a value\n", argv[0], a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--frames") frames = std::atoi(next());
    else if (a == "--rate") rate = std::atof(next());
    else if (a == "--others") others = std::atoi(next());
    else if (a == "--port") port = std::atoi(next());
    else {
      std::fprintf(stderr, "usage: %s [--frames N (4000)] [--rate HZ (400)] [--others K (10)] [--port P (7870)]\n",
                   argv[0]);
      return 2;
    }
  }
  if (frames < 10 || !(rate > 0 && rate <= 20000) || others < 0 || others > 100 || port < 1024 || port > 65000) {
    std::fprintf(stderr, "%s: need --frames >= 10, --rate in (0, 20000], --others in [0, 100], --port in [1024, 65000]\n",
                 argv[0]);
    return 2;
  }
  std::printf("# stickies-bench-fanout: %d frames at %g Hz, 1 wanted + %d other 200 B messages a frame\n", frames, rate,
              others);
  std::printf("%-12s %9s %14s %16s %10s %10s\n", "layout", "received", "cpu_us/frame", "wakeups/frame", "p50_us",
              "p99_us");
  int rc = 0;
  for (const Layout layout : {Layout::kShared, Layout::kPartitioned, Layout::kLocal}) {
    const Result r = runLayout(argv[0], port, layout, frames, rate, others);
    std::printf("%-12s %9d %14.1f %16.2f %10.1f %10.1f\n", name(layout), r.received,
                r.cpu_us_per_frame, r.switches_per_frame, r.p50_us, r.p99_us);
    std::fflush(stdout);
    if (r.received < (frames - 1) / 2) rc = 1;
  }
  return rc;
}
