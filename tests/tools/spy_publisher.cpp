// Publishes a few stickies messages so lcm-spy has something of ours to
// decode (tests/tools/lcm_spy_xvfb.sh): heartbeat_t on STICKIES_HEARTBEAT,
// frame_t (a small inline image) on STICKIES_FRAME, surface_t on
// STICKIES_SURFACE and tracking_status_t on STICKIES_TRACKING_STATUS.
//   stickies-spy-publisher URL [SECONDS=5] [HZ=20]
#include <lcm/lcm-cpp.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "stickies/frame_t.hpp"
#include "stickies/heartbeat_t.hpp"
#include "stickies/surface_t.hpp"
#include "stickies/tracking_status_t.hpp"

namespace {
int64_t now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s URL [SECONDS=5] [HZ=20]\n", argv[0]);
    return 2;
  }
  const std::string url = argv[1];
  const double seconds = argc > 2 ? std::atof(argv[2]) : 5.0;
  const double hz = argc > 3 ? std::atof(argv[3]) : 20.0;
  if (seconds <= 0 || hz <= 0) {
    std::fprintf(stderr, "spy_publisher: SECONDS and HZ must be > 0\n");
    return 2;
  }
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::fprintf(stderr, "spy_publisher: cannot open LCM at %s\n", url.c_str());
    return 1;
  }
  char host[256] = "unknown";
  gethostname(host, sizeof host - 1);

  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / hz));
  const int count = static_cast<int>(seconds * hz);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) {
    const int64_t t = now_us();

    stickies::frame_t f{};
    f.seq = i;
    f.exposure_utime = t;
    f.sim_time_us = static_cast<int64_t>(i * 1e6 / hz);
    f.publish_utime = t;
    f.pattern = (i % 2) ? stickies::frame_t::PATTERN_NOT_F : stickies::frame_t::PATTERN_F;
    f.projector_cmd_seq = -1;
    const double corners[4][2] = {{100, 80}, {540, 80}, {540, 400}, {100, 400}};
    for (int k = 0; k < 4; ++k) {
      f.projector_corners[k][0] = corners[k][0];
      f.projector_corners[k][1] = corners[k][1];
    }
    f.exposure_us = 2000.0f;
    f.gain = 1.0f;
    f.width = 640;
    f.height = 480;
    f.transport = stickies::frame_t::TRANSPORT_INLINE;
    f.roi_x = 0;
    f.roi_y = 0;
    f.roi_width = 32;
    f.roi_height = 24;
    f.data_size = f.roi_width * f.roi_height;
    f.data.resize(static_cast<size_t>(f.data_size));
    for (int p = 0; p < f.data_size; ++p) f.data[static_cast<size_t>(p)] = static_cast<uint8_t>((p + i) & 0xff);
    f.slot = -1;
    f.generation = 0;
    lcm.publish("STICKIES_FRAME", &f);

    stickies::surface_t s{};
    s.seq = i;
    s.exposure_utime = t;
    s.input_utime = t;
    s.publish_utime = now_us();
    s.templates_id = 1;
    s.status = stickies::surface_t::STATUS_TRACKED;
    for (int k = 0; k < 4; ++k) {
      s.corners[k][0] = corners[k][0] + 0.1 * i;
      s.corners[k][1] = corners[k][1];
    }
    s.iterations = 8;
    s.residual = 3.5f;
    s.gain = 1.0f;
    s.converged = true;
    lcm.publish("STICKIES_SURFACE", &s);

    if (i % 4 == 0) {
      stickies::heartbeat_t hb{};
      hb.utime = t;
      hb.service = "spy_publisher";
      hb.pid = static_cast<int32_t>(getpid());
      hb.host = host;
      hb.progress = i;
      hb.last_seq = i;
      hb.state = stickies::heartbeat_t::RUNNING;
      lcm.publish("STICKIES_HEARTBEAT", &hb);

      stickies::tracking_status_t ts{};
      ts.utime = t;
      ts.service = "surface_tracker";
      ts.seq = i;
      ts.state = stickies::tracking_status_t::STATE_TRACKING;
      ts.reason = "";
      ts.templates_id = 1;
      ts.init_attempts = 0;
      lcm.publish("STICKIES_TRACKING_STATUS", &ts);
    }
    next += period;
    std::this_thread::sleep_until(next);
  }
  return 0;
}
