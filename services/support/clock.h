#pragma once
// Wall-clock and monotonic time for the services, in microseconds.
#include <cstdint>
#include <ctime>

namespace stickies::support {

/// The environment's STICKIES_CLOCK_OFFSET_US (us, default 0), added to
/// every nowUtime(): Linux cannot shift CLOCK_REALTIME per network
/// namespace, so tests give one host's processes a clock of their own with
/// it (scripts/multihost). std::runtime_error naming the variable for a
/// value that is not an integer.
int64_t injectedClockOffsetUs();

/// CLOCK_REALTIME (plus the injected offset), us since the Unix epoch: the
/// time stamps in messages.
inline int64_t nowUtime() {
  static const int64_t offset = injectedClockOffsetUs();
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000 + offset;
}

/// CLOCK_MONOTONIC, us (timeouts and schedules).
inline int64_t monoUs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

}  // namespace stickies::support
