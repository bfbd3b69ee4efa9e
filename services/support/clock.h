#pragma once
// Wall-clock and monotonic time for the services, in microseconds.
#include <cstdint>
#include <ctime>

namespace stickies::support {

/// CLOCK_REALTIME, us since the Unix epoch (the time stamps in messages).
inline int64_t nowUtime() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

/// CLOCK_MONOTONIC, us (timeouts and schedules).
inline int64_t monoUs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

}  // namespace stickies::support
