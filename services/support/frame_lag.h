#pragma once
// How late a tracker gets to its frames, printed at exit: the time from the
// frame's arrival in the process (LCM's receive time) to the tracker
// starting on it (the queue), and from its exposure to then (the age: the
// same clock on one host; across hosts it includes the offset between
// their clocks). A growing queue is a tracker that fell behind. With an
// injected STICKIES_CLOCK_OFFSET_US both include it: LCM's receive times
// are not shifted.
// Samples go into storage reserved at construction (no allocation per
// frame); past `capacity` frames only the count grows.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace stickies::support {

class FrameLag {
 public:
  explicit FrameLag(size_t capacity = size_t{1} << 17);
  /// A frame started at `now_utime`; all three in us since the epoch.
  void started(int64_t exposure_utime, int64_t receive_utime, int64_t now_utime);
  /// "N frames: queue p50 .. p99 .. max .. ms, age p50 .. p99 .. ms".
  std::string summary() const;

 private:
  std::vector<double> queue_ms_, age_ms_;
  size_t capacity_;
  uint64_t count_ = 0;
};

}  // namespace stickies::support
