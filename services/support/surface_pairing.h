#pragma once
// When the fiducial tracker looks at a surface answer: it needs the frame of
// the same seq (support/frame_inbox.h). On one socket (transport.mode shm:
// frame notifications and answers both on the control URL) a frame comes
// before its answer. Inline, frames come on the bulk URL and answers on the
// control URL, each read by its own LCM receive thread, so an answer, or a
// burst of them, can come before its frame; an answer looked at then finds
// no frame and is lost although its frame is on the way.
//
// Rule (inputs in, answers handed to `look` out, in the order received):
//   - an answer whose seq is at most the newest frame received, and none
//     waiting: now (its frame is in the inbox, or was lost or has left it:
//     frames of one channel arrive in order, so it will not come any more);
//   - else it waits, at most `capacity` of them (one more: the oldest is
//     looked at now, and finds no frame);
//   - a frame arrives: every waiting answer of that seq or older, now;
//   - an answer that waited longer than `max_wait_us` (monotonic us): now
//     (its frame was lost and no newer one came).
// Every answer is handed to `look` exactly once. No LCM, no clock: the
// service passes the newest frame seq and the time. The waiting answers are
// kept in preallocated slots: after the first ones, nothing is allocated.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "stickies/surface_t.hpp"

namespace stickies::support {

class SurfacePairing {
 public:
  using Look = std::function<void(const surface_t&)>;
  static constexpr size_t kDefaultCapacity = 32;
  static constexpr int64_t kDefaultMaxWaitUs = 100000;
  /// `look` must not call back into this object.
  explicit SurfacePairing(Look look, size_t capacity = kDefaultCapacity, int64_t max_wait_us = kDefaultMaxWaitUs);

  /// Surface answer `s`, received at `now_us`; `newest_frame_seq`: the newest
  /// frame received so far (-1: none).
  void onSurface(const surface_t& s, int64_t newest_frame_seq, int64_t now_us);
  /// Frame `seq` was received: the waiting answers of it and older are looked at.
  void onFrame(int64_t seq);
  /// The answers that waited longer than max_wait_us are looked at.
  void tick(int64_t now_us);

  size_t waiting() const { return count_; }
  /// Answers that had to wait for their frame, and of them those given up
  /// (capacity or time) before it came.
  uint64_t waited() const { return waited_; }
  uint64_t gaveUp() const { return gave_up_; }

 private:
  struct Waiting {
    surface_t answer;
    int64_t since_us = 0;
  };
  const Waiting& front() const { return slots_[head_]; }
  /// Looks at the oldest waiting answer and forgets it.
  void release();

  Look look_;
  std::vector<Waiting> slots_;  ///< a ring of `capacity`
  size_t head_ = 0, count_ = 0;
  int64_t max_wait_us_;
  uint64_t waited_ = 0, gave_up_ = 0;
};

}  // namespace stickies::support
