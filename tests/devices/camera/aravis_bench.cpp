// stickies-aravis-bench: frame rate and latency through the real Aravis
// path. An in-process fake GigE camera (arv_gv_fake_camera_new on
// 127.0.0.1) is triggered by this tool at a target rate; the capture's
// aravis backend (AravisCamera, software trigger mode, nobody else
// triggering) streams it. Each frame carries, in its first 16 bytes, the
// time its trigger was written and the time the fake filled it, so that
// per frame
//   grid    trigger -> fill: the fake's own wait for its polling grid
//           (1 / trigger_frequency; a fake artefact, no real camera has it)
//   path    fill -> sink: GVSP packets over loopback, Aravis' stream
//           thread, the backend's pop and checks: what a real camera adds
//           to its exposure and wire time
//   total   trigger -> sink
// and, from the backend's own stage stamps (aravis_latency.h), path split
// into transfer (first packet -> last packet: the wire, here loopback) and
// ours (last packet -> sink returned: Aravis' hand-over, spin()'s pop,
// the mapping, the sink).
// Triggers that find the previous one not yet taken are counted as merged
// (the fake's trigger is a flag). Nothing is asserted on timing: ctest runs
// it briefly as a smoke test; docs/camera.md has the figures.
//
//   stickies-aravis-bench [--rates 400,750,1000] [--duration-s 5] [--packet-size 8192] [--grid-hz 5000]
//                         [--stream-priority normal|high|realtime]
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include <arv.h>
#include <spdlog/spdlog.h>

#include "aravis_camera.h"
#include "support/clock.h"
#include "util/stats.h"

namespace {

int64_t monoNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

struct Shared {
  std::atomic<int64_t> last_trigger_ns{0};
  std::atomic<int64_t> filled{0};
};

void fill(ArvBuffer* buffer, void* data, guint32, guint32, ArvPixelFormat) {
  auto* sh = static_cast<Shared*>(data);
  size_t n = 0;
  auto* px = static_cast<uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, &n)));
  if (!px) return;
  const int64_t stamps[2] = {sh->last_trigger_ns.load(), monoNs()};
  std::memcpy(px, stamps, sizeof stamps);
  sh->filled.fetch_add(1);
}

/// p: 0..100.
double pct(const std::vector<double>& v, double p) { return stickies::stats::percentile(v, p / 100.0); }

struct Result {
  double rate = 0, fps = 0;
  int64_t triggers = 0, merged = 0, delivered = 0, dropped = 0;
  std::vector<double> grid_us, path_us, total_us;
  double transfer_p50 = 0, transfer_p99 = 0, ours_p50 = 0, ours_p99 = 0;
};

Result run(double rate, double seconds, int packet_size, double grid_hz, const std::string& priority) {
  using namespace stickies;
  Result r;
  r.rate = rate;
  ArvGvFakeCamera* gv = arv_gv_fake_camera_new("127.0.0.1", "STKBENCH");
  if (!gv || !arv_gv_fake_camera_is_running(gv)) {
    std::fprintf(stderr, "no fake GigE camera on 127.0.0.1 (port 3956 taken?)\n");
    std::exit(1);
  }
  ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(gv);
  arv_fake_camera_set_trigger_frequency(fake, grid_hz);
  Shared sh;
  arv_fake_camera_set_fill_pattern(fake, &fill, &sh);

  std::ostringstream y;
  y << "aravis:\n  device: 127.0.0.1\n  trigger: software\n  gain: 1\n  buffers: 64\n  frame_timeout_ms: 5000\n"
    << "  stream_priority: " << priority << "\n  gige: {packet_size: " << packet_size << "}\n";
  const capture::AravisConfig cfg = capture::parseAravisConfig(Config::parse(y.str(), "bench"));
  support::LcmEndpoint lcm("udpm://239.255.76.67:7806?ttl=0");
  std::optional<capture::AravisCamera> cam;
  cam.emplace(cfg, lcm, Channels{});
  std::atomic<bool> measuring{false};
  cam->start([&](const capture::CapturedFrame& f) {
    const int64_t now = monoNs();
    int64_t st[2];
    std::memcpy(st, f.pixels, sizeof st);
    if (!measuring.load() || st[0] == 0) return;
    ++r.delivered;
    r.grid_us.push_back((st[1] - st[0]) / 1e3);
    r.path_us.push_back((now - st[1]) / 1e3);
    r.total_us.push_back((now - st[0]) / 1e3);
  });
  // Wait for the stream, then trigger from a thread of our own at `rate`.
  const int64_t give_up = support::monoUs() + 10000000;
  while (!cam->streaming() && support::monoUs() < give_up) cam->spin(20);
  if (!cam->streaming()) {
    std::fprintf(stderr, "the backend did not open the fake: %s\n", cam->lastError().c_str());
    std::exit(1);
  }
  std::atomic<bool> stop{false};
  std::thread trig([&] {
    const int64_t period = static_cast<int64_t>(1e9 / rate);
    int64_t next = monoNs() + 100000000;  // 0.1 s to settle
    measuring.store(true);
    while (!stop.load()) {
      timespec ts{static_cast<time_t>(next / 1000000000), static_cast<long>(next % 1000000000)};
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
      guint32 pending = 0;
      arv_fake_camera_read_register(fake, ARV_FAKE_CAMERA_REGISTER_TRIGGER_SOFTWARE, &pending);
      if (pending) ++r.merged;
      sh.last_trigger_ns.store(monoNs());
      arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_TRIGGER_SOFTWARE, 1);
      ++r.triggers;
      next += period;
    }
  });
  const int64_t t0 = support::monoUs();
  const int64_t end = t0 + static_cast<int64_t>((seconds + 0.1) * 1e6);
  while (support::monoUs() < end) cam->spin(20);
  stop.store(true);
  trig.join();
  const int64_t tail = support::monoUs() + 200000;  // the last frames in flight
  while (support::monoUs() < tail) cam->spin(20);
  r.fps = r.delivered / seconds;
  r.dropped = static_cast<int64_t>(cam->dropped());
  using capture::LatencyStage;
  r.transfer_p50 = cam->latency().percentileUs(LatencyStage::kTransfer, 0.5);
  r.transfer_p99 = cam->latency().percentileUs(LatencyStage::kTransfer, 0.99);
  r.ours_p50 = cam->latency().percentileUs(LatencyStage::kOurs, 0.5);
  r.ours_p99 = cam->latency().percentileUs(LatencyStage::kOurs, 0.99);
  cam.reset();  // the client goes before the fake camera
  g_object_unref(gv);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> rates = {400, 750, 1000};
  double seconds = 5.0, grid_hz = 5000.0;
  int packet_size = 8192;
  std::string priority = "normal";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--seconds") std::fprintf(stderr, "stickies-aravis-bench: --seconds is deprecated, use --duration-s\n");
    if (a == "--duration-s" || a == "--seconds") seconds = std::stod(v);
    else if (a == "--packet-size") packet_size = std::stoi(v);
    else if (a == "--grid-hz") grid_hz = std::stod(v);
    else if (a == "--stream-priority") priority = v;
    else if (a == "--rates") {
      rates.clear();
      std::stringstream ss(v);
      std::string t;
      while (std::getline(ss, t, ',')) rates.push_back(std::stod(t));
    } else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  spdlog::set_level(spdlog::level::warn);
  std::printf("640x480 Mono8, packet size %d, fake trigger grid %.0f Hz, stream thread %s, %.1f s per rate\n",
              packet_size, grid_hz, priority.c_str(), seconds);
  std::printf("%8s %8s %9s %7s %8s %8s | %-23s | %-23s | %-23s | %-17s | %-15s\n", "rate", "fps", "triggers", "merged",
              "frames", "dropped", "grid us p50/p99/max", "path us p50/p99/max", "total us p50/p99/max",
              "transfer p50/p99", "ours p50/p99");
  int failures = 0;
  for (double rate : rates) {
    const Result r = run(rate, seconds, packet_size, grid_hz, priority);
    std::printf("%8.0f %8.1f %9lld %7lld %8lld %8lld | %6.0f %7.0f %8.0f | %6.0f %7.0f %8.0f | %6.0f %7.0f %8.0f | "
                "%8.0f %8.0f | %7.0f %7.0f\n",
                r.rate, r.fps, static_cast<long long>(r.triggers), static_cast<long long>(r.merged),
                static_cast<long long>(r.delivered), static_cast<long long>(r.dropped), pct(r.grid_us, 50),
                pct(r.grid_us, 99), pct(r.grid_us, 100), pct(r.path_us, 50), pct(r.path_us, 99), pct(r.path_us, 100),
                pct(r.total_us, 50), pct(r.total_us, 99), pct(r.total_us, 100), r.transfer_p50, r.transfer_p99,
                r.ours_p50, r.ours_p99);
    if (r.delivered == 0) ++failures;
  }
  return failures ? 1 : 0;
}
