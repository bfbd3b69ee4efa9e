#include "supervision/clock_offset.h"

#include <algorithm>

namespace stickies {

ClockOffsetEstimator::ClockOffsetEstimator(int window) : ring_(static_cast<size_t>(std::max(1, window))) {}

bool ClockOffsetEstimator::add(const ClockExchange& e) {
  if (e.t4 < e.t1 || e.t3 < e.t2 || e.delayUs() < 0) return false;
  ring_[next_] = e;
  next_ = (next_ + 1) % ring_.size();
  count_ = std::min(count_ + 1, ring_.size());
  return true;
}

ClockOffsetEstimate ClockOffsetEstimator::estimate() const {
  ClockOffsetEstimate r;
  r.samples = static_cast<int>(count_);
  if (count_ == 0) return r;
  // The oldest first, so that of equal delays the newest wins.
  const ClockExchange* best = nullptr;
  for (size_t i = 0; i < count_; ++i) {
    const ClockExchange& e = ring_[(next_ + ring_.size() - count_ + i) % ring_.size()];
    if (!best || e.delayUs() <= best->delayUs()) best = &e;
  }
  r.valid = true;
  r.offset_us = best->offsetUs();
  r.delay_us = best->delayUs();
  r.error_bound_us = (r.delay_us + 1) / 2;
  return r;
}

}  // namespace stickies
