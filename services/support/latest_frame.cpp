#include "support/latest_frame.h"

#include <algorithm>

namespace stickies::support {

void LatestFrame::put(const frame_t& m, int64_t receive_utime) {
  if (holding_) {
    ++superseded_count_;
    superseded_(held_, held_receive_utime_);
  }
  held_ = m;
  held_receive_utime_ = receive_utime;
  holding_ = true;
  max_burst_ = std::max(max_burst_, ++burst_);
}

bool LatestFrame::take(const Handler& handle) {
  burst_ = 0;
  if (!holding_) return false;
  holding_ = false;  // first: the handler may put() again (it does not today)
  handle(held_, held_receive_utime_);
  return true;
}

}  // namespace stickies::support
