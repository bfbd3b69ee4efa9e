#pragma once
// The last few STICKIES_FRAME notifications a tracker has received, by seq,
// and their pixels: in the shared-memory ring (TRANSPORT_SHM: a zero-copy
// view, checked again with release()) or copied out of the message
// (TRANSPORT_INLINE: into a preallocated full-size image; a region of
// interest is placed where it belongs, the rest is left black).
// The trackers never see which transport was used, except that a tracker
// asks covers() whether the pixels it is about to use were carried: a quad
// that left an inline crop is a counted drop, not a track on black.
#include <vector>
#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "stickies/frame_t.hpp"
#include "transport/frame_ring.h"
#include "util/prefaulted_buffer.h"

namespace stickies::support {

/// The detail of a tracker's FRAME_DROPPED answer when its quads were not
/// inside the frame's inline crop; capture answers it with a whole frame.
inline constexpr const char* kOutsideCropDetail = "the quads left the frame's region of interest";

/// What a tracker needs of a frame_t, without its strings and vectors.
struct FrameMeta {
  int64_t seq = -1;
  int64_t exposure_utime = 0;
  int64_t sim_time_us = -1;
  int64_t receive_utime = 0;
  int8_t pattern = frame_t::PATTERN_BLANK;
  int64_t projector_cmd_seq = -1;
  double projector_corners[4][2] = {};
  int width = 0, height = 0;
  int8_t transport = frame_t::TRANSPORT_SHM;
  transport::SlotRef ref;
  cv::Rect carried;  ///< the pixels present, px: the whole image but for an inline region of interest
};

class FrameInbox {
 public:
  static constexpr int kCapacity = 8;
  /// `max_width` x `max_height`: the largest frame. `capacity`: the frames
  /// kept (the newest, by seq). The first inline frame allocates the
  /// buffers of all slots at its size, at once, with every page written
  /// (util/prefaulted_buffer.h), and they are reused: copied into fresh
  /// slots one by one, the whole frames of the first initialisation spent
  /// about half of their copy faulting pages in, just when the tracker was
  /// behind (docs/multihost.md, "Start-up"). A larger frame later grows its
  /// own slot only.
  FrameInbox(int max_width, int max_height, int capacity = kCapacity);

  /// Stores the notification (and, inline, the pixels). False for a frame
  /// that is malformed (sizes, ROI, data_size), logged and counted.
  bool add(const frame_t& msg, int64_t receive_utime);
  /// The stored metadata of `seq`, or null.
  const FrameMeta* find(int64_t seq) const;
  const FrameMeta* latest() const;
  int capacity() const { return static_cast<int>(entries_.size()); }

  /// The pixels of `seq`; empty Mat when the frame is gone (not stored,
  /// ring slot overwritten, ring not found). Must be followed by release().
  cv::Mat acquire(int64_t seq);
  /// True when the pixels used since acquire() were intact (the ring slot
  /// was not overwritten meanwhile). False = the result must be dropped.
  bool release(int64_t seq);

  /// True when the rectangle [x0, x0 + width) x [y0, y0 + height) of frame
  /// `seq` was carried; false (counted in outsideCrop()) when part of it is
  /// missing, or the frame is not stored.
  bool covers(int64_t seq, int x0, int y0, int width, int height);

  uint64_t dropped() const { return dropped_; }
  /// Frames refused by covers(): the quads had left the region of interest.
  uint64_t outsideCrop() const { return outside_crop_; }
  uint64_t malformed() const { return malformed_; }
  /// Bytes of the slots' inline pixel buffers (all made at the first inline frame).
  size_t bufferBytes() const;

 private:
  struct Entry {
    FrameMeta meta;
    cv::Mat pixels;  ///< inline transport: full-size copy (in arena_, or its own when a larger frame came)
  };
  Entry* entry(int64_t seq);
  /// The first inline frame: every slot width x height in arena_; later
  /// `landing` alone, grown to at least width x height.
  void allocate(Entry& landing, int width, int height);
  bool ensureRing(const std::string& name);
  std::vector<Entry> entries_;
  std::optional<PrefaultedBuffer> arena_;  ///< every slot's pixels, from the first inline frame
  int max_w_, max_h_;
  std::optional<transport::FrameRingReader> ring_;
  std::string ring_name_;
  uint64_t dropped_ = 0, malformed_ = 0, outside_crop_ = 0;
  int64_t last_ring_attempt_us_ = 0;
};

}  // namespace stickies::support
