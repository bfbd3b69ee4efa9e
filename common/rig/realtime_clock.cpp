#include "rig/realtime_clock.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stickies::rig {

RealtimeClock::RealtimeClock(double camera_fps, double latency_frames, double device_latency_us, int observer_every)
    : period_us_(1e6 / camera_fps), latency_frames_(latency_frames),
      device_latency_frames_(device_latency_us / period_us_), observer_every_(observer_every) {
  if (!(camera_fps > 0.0) || !std::isfinite(camera_fps))
    throw std::invalid_argument("RealtimeClock: camera_fps must be finite and > 0");
  if (!(latency_frames >= 0.0) || !std::isfinite(latency_frames))
    throw std::invalid_argument("RealtimeClock: latency_frames must be finite and >= 0");
  if (!(device_latency_us >= 0.0) || !std::isfinite(device_latency_us))
    throw std::invalid_argument("RealtimeClock: device_latency_us must be finite and >= 0");
  if (observer_every < 0) throw std::invalid_argument("RealtimeClock: observer_every must be >= 0");
}

int64_t RealtimeClock::dueUs(int64_t frame) const {
  return start_us_ + static_cast<int64_t>(std::llround(static_cast<double>(frame) * period_us_));
}

double RealtimeClock::arrivalFrame(int64_t now_us) const {
  if (exposed_frame_ < 0) return -1.0;
  const double since = std::max(0.0, static_cast<double>(now_us - exposed_us_) / period_us_);
  // Capped just before the next exposure: a rig that fell behind shows it there.
  return static_cast<double>(exposed_frame_) + std::min(since, 1.0 - 1e-6);
}

double RealtimeClock::effectiveFrame(int64_t seq, int64_t now_us) const {
  return std::max(static_cast<double>(seq) + latency_frames_, arrivalFrame(now_us) + device_latency_frames_);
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
