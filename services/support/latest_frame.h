#pragma once
// The newest STICKIES_FRAME a tracker has received and not yet handled, for
// frames on the bulk URL (transport.mode: inline). LCM queues every inline
// frame for its subscriber: a tracker that fell behind (descheduled, a slow
// initialisation) would work through the queue one old frame at a time,
// each answer later than the one before, and the crops capture chooses from
// those late answers miss the moving sheet. (The shm ring has no such
// queue: a frame older than the ring is gone.) So the frame handler only
// put()s, and the tracker take()s after the endpoint is drained: it is
// never more than one frame behind what has arrived.
//
// Rule: put() keeps the frame given; a frame already held is handed to the
// `superseded` callback first, so that the tracker still answers it (as
// dropped). LCM keeps the order of one channel, so the held frame is the
// newest. Copies reuse the held frame's buffers: a steady stream of one
// size allocates nothing.
#include <cstdint>
#include <functional>

#include "stickies/frame_t.hpp"

namespace stickies::support {

class LatestFrame {
 public:
  using Handler = std::function<void(const frame_t&, int64_t receive_utime)>;
  /// `superseded`: called with a held frame that a newer one replaces.
  explicit LatestFrame(Handler superseded) : superseded_(std::move(superseded)) {}

  /// Holds `m` (received at `receive_utime`, us since the epoch).
  void put(const frame_t& m, int64_t receive_utime);
  /// Hands the held frame to `handle` and forgets it; false when none is held.
  bool take(const Handler& handle);

  /// Frames handed to `superseded` so far.
  uint64_t superseded() const { return superseded_count_; }
  /// The most frames put between two take()s (1 = the tracker kept up).
  int maxBurst() const { return max_burst_; }

 private:
  Handler superseded_;
  frame_t held_{};
  int64_t held_receive_utime_ = 0;
  bool holding_ = false;
  int burst_ = 0, max_burst_ = 0;
  uint64_t superseded_count_ = 0;
};

}  // namespace stickies::support
