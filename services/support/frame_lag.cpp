#include "support/frame_lag.h"

#include <spdlog/fmt/fmt.h>

#include "util/stats.h"

namespace stickies::support {

FrameLag::FrameLag(size_t capacity) : capacity_(capacity) {
  queue_ms_.reserve(capacity);
  age_ms_.reserve(capacity);
}

void FrameLag::started(int64_t exposure_utime, int64_t receive_utime, int64_t now_utime) {
  ++count_;
  if (queue_ms_.size() >= capacity_) return;
  queue_ms_.push_back(static_cast<double>(now_utime - receive_utime) / 1000.0);
  age_ms_.push_back(static_cast<double>(now_utime - exposure_utime) / 1000.0);
}

std::string FrameLag::summary() const {
  const stats::Summary q = stats::summarize(queue_ms_), a = stats::summarize(age_ms_);
  return fmt::format("{} frames: queue p50 {:.2f} p99 {:.2f} max {:.2f} ms, age p50 {:.2f} p99 {:.2f} max {:.2f} ms",
                     count_, q.p50, q.p99, q.max, a.p50, a.p99, a.max);
}

}  // namespace stickies::support
