#include "rig/realtime_clock.h"

#include <cmath>
#include <stdexcept>

namespace stickies::rig {

RealtimeClock::RealtimeClock(double camera_fps, double device_latency_us, int observer_every)
    : period_us_(1e6 / camera_fps), device_latency_frames_(device_latency_us / period_us_),
      observer_every_(observer_every) {
  if (!(camera_fps > 0.0) || !std::isfinite(camera_fps))
    throw std::invalid_argument("RealtimeClock: camera_fps must be finite and > 0");
  if (!(device_latency_us >= 0.0) || !std::isfinite(device_latency_us))
    throw std::invalid_argument("RealtimeClock: device_latency_us must be finite and >= 0");
  if (observer_every < 0) throw std::invalid_argument("RealtimeClock: observer_every must be >= 0");
}

int64_t RealtimeClock::dueUs(int64_t frame) const {
  return start_us_ + static_cast<int64_t>(std::llround(static_cast<double>(frame) * period_us_));
}

double RealtimeClock::effectiveFrame(int64_t next_frame) const {
  // Just before the next exposure, so that it is shown there when the device adds no latency.
  return static_cast<double>(next_frame) - 1e-6 + device_latency_frames_;
}

bool RealtimeClock::observerFits(int64_t frame, int64_t now_us) {
  if (observer_waited_ >= observer_every_) {
    observer_waited_ = 0;
    return true;
  }
  if (now_us + static_cast<int64_t>(observer_us_) <= dueUs(frame + 1)) {
    observer_waited_ = 0;
    return true;
  }
  ++observer_waited_;
  ++observer_deferred_;
  return false;
}

void RealtimeClock::observerDrawn(int64_t cost_us) {
  observer_us_ = 0.8 * observer_us_ + 0.2 * static_cast<double>(cost_us);
}

}  // namespace stickies::rig
