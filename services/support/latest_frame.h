#pragma once
// The newest STICKIES_FRAMEs a tracker has received and not yet handled, for
// frames on the bulk URL (transport.mode: inline). LCM queues every inline
// frame for its subscriber: a tracker that fell behind (descheduled, a slow
// initialisation) would work through the queue one old frame at a time,
// each answer later than the one before, and the crops capture chooses from
// those late answers miss the moving sheet. (The shm ring has no such
// queue: a frame older than the ring is gone.) So the frame handler only
// put()s, and the tracker take()s after the endpoint is drained.
//
// Rule: the frames kept are those exposed at most `keep_within_us` before
// the newest one put, at most kCapacity of them, handed out oldest first by
// take(). A frame that falls out (older than that, or the oldest of a full
// set) is handed to the `superseded` callback, so that the tracker still
// answers it (as dropped). With keep_within_us = 0 only the newest is kept.
// A tracker a few frames behind (after the first initialisation it is up to
// 9 behind for a moment) thus catches up without dropping, since a frame
// takes it a fraction of a frame period; one far behind still jumps.
// LCM keeps the order of one channel, so the frames come oldest first.
// Copies reuse the slots' buffers: a steady stream of one size allocates
// nothing once every slot has held a frame, or once reserve() sized them all
// (the service does so at its first frame, a whole one: the first frames
// kept come right after the first initialisation, when the tracker is
// behind, and copying them into fresh buffers faulted their pages in then).
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>

#include "stickies/frame_t.hpp"

namespace stickies::support {

class LatestFrame {
 public:
  static constexpr size_t kCapacity = 8;
  using Handler = std::function<void(const frame_t&, int64_t receive_utime)>;
  /// `superseded`: called with a kept frame that newer ones push out.
  /// `keep_within_us` >= 0: exposure time span kept behind the newest frame.
  explicit LatestFrame(Handler superseded, int64_t keep_within_us = 0)
      : superseded_(std::move(superseded)), keep_within_us_(keep_within_us) {}

  /// Sets keep_within_us (>= 0), e.g. from the config once it is read.
  void keepWithin(int64_t keep_within_us) { keep_within_us_ = keep_within_us; }
  /// Every slot's pixel buffer at least `data_bytes` (capacity), its pages
  /// written now. A no-op when they are that large, and while frames are
  /// kept (it would overwrite their pixels).
  void reserve(size_t data_bytes);
  /// Keeps `m` (received at `receive_utime`, us since the epoch).
  void put(const frame_t& m, int64_t receive_utime);
  /// Hands the oldest kept frame to `handle` (which must not put()) and
  /// forgets it; false when none is kept.
  bool take(const Handler& handle);

  /// Frames handed to `superseded` so far.
  uint64_t superseded() const { return superseded_count_; }
  /// The most frames put between two take()s (1 = the tracker kept up).
  int maxBurst() const { return max_burst_; }
  size_t kept() const { return count_; }

 private:
  struct Slot {
    frame_t frame{};
    int64_t receive_utime = 0;
  };
  Slot& at(size_t i) { return slots_[(head_ + i) % kCapacity]; }
  void dropOldest();

  Handler superseded_;
  int64_t keep_within_us_ = 0;
  std::array<Slot, kCapacity> slots_{};
  size_t head_ = 0, count_ = 0;
  int burst_ = 0, max_burst_ = 0;
  uint64_t superseded_count_ = 0;
};

}  // namespace stickies::support
