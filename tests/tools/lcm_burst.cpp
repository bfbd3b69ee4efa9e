// stickies-lcm-burst: the logger-completeness probe (tools.lcm_logger_complete).
//   stickies-lcm-burst publish URL CHANNEL N HZ BYTES   N messages, each
//       starting with its index (uint32), at HZ (0: as fast as possible)
//   stickies-lcm-burst count LOG CHANNEL N              how many of 0..N-1 the
//       lcm-logger log holds; prints "logged K of N, missing M"; exit 0 when
//       all are there, 1 when some are missing
#include <lcm/lcm.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

int publish(const char* url, const char* channel, long n, double hz, long bytes) {
  lcm_t* lcm = lcm_create(url);
  if (!lcm) {
    std::fprintf(stderr, "cannot open LCM URL %s\n", url);
    return 2;
  }
  std::vector<uint8_t> buf(static_cast<size_t>(std::max(4L, bytes)));
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < n; ++i) {
    const uint32_t k = static_cast<uint32_t>(i);
    std::memcpy(buf.data(), &k, sizeof k);
    if (lcm_publish(lcm, channel, buf.data(), static_cast<unsigned>(buf.size())) != 0) {
      std::fprintf(stderr, "publish %ld failed\n", i);
      lcm_destroy(lcm);
      return 2;
    }
    if (hz > 0)
      std::this_thread::sleep_until(t0 + std::chrono::duration<double>(static_cast<double>(i + 1) / hz));
  }
  lcm_destroy(lcm);
  return 0;
}

int count(const char* path, const char* channel, long n) {
  lcm_eventlog_t* log = lcm_eventlog_create(path, "r");
  if (!log) {
    std::fprintf(stderr, "cannot read %s\n", path);
    return 2;
  }
  std::vector<char> seen(static_cast<size_t>(n), 0);
  long logged = 0;
  while (lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(log)) {
    if (std::string(e->channel, static_cast<size_t>(e->channellen)) == channel && e->datalen >= 4) {
      uint32_t k = 0;
      std::memcpy(&k, e->data, sizeof k);
      if (k < static_cast<uint32_t>(n) && !seen[k]) {
        seen[k] = 1;
        ++logged;
      }
    }
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(log);
  std::printf("logged %ld of %ld, missing %ld\n", logged, n, n - logged);
  return logged == n ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "publish" && argc == 7) return publish(argv[2], argv[3], std::atol(argv[4]), std::atof(argv[5]), std::atol(argv[6]));
  if (cmd == "count" && argc == 5) return count(argv[2], argv[3], std::atol(argv[4]));
  std::fprintf(stderr,
               "usage: stickies-lcm-burst publish URL CHANNEL N HZ BYTES\n"
               "       stickies-lcm-burst count LOG CHANNEL N\n");
  return 2;
}
