#include "support/latest_frame.h"

#include <algorithm>

namespace stickies::support {

void LatestFrame::dropOldest() {
  ++superseded_count_;
  const Slot& s = at(0);
  superseded_(s.frame, s.receive_utime);
  head_ = (head_ + 1) % kCapacity;
  --count_;
}

void LatestFrame::reserve(size_t data_bytes) {
  if (count_ > 0) return;
  for (Slot& s : slots_)
    if (s.frame.data.capacity() < data_bytes) s.frame.data.assign(data_bytes, 0);
}

void LatestFrame::put(const frame_t& m, int64_t receive_utime) {
  while (count_ > 0 && (count_ == kCapacity || m.exposure_utime - at(0).frame.exposure_utime > keep_within_us_))
    dropOldest();
  Slot& s = at(count_);
  s.frame = m;  // reuses the slot's buffer when it is large enough
  s.receive_utime = receive_utime;
  ++count_;
  max_burst_ = std::max(max_burst_, ++burst_);
}

bool LatestFrame::take(const Handler& handle) {
  burst_ = 0;
  if (count_ == 0) return false;
  const Slot& s = at(0);
  handle(s.frame, s.receive_utime);  // precondition: `handle` does not put()
  head_ = (head_ + 1) % kCapacity;
  --count_;
  return true;
}

}  // namespace stickies::support
