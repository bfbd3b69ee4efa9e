#pragma once
// The POSIX shared-memory frame ring (DESIGN.md section 3): camera frames live
// in fixed slots of one shm object; an LCM notification carries only a SlotRef
// (slot + generation). Each slot is a seqlock: its generation is odd while the
// writer fills it, even when stable, and strictly increasing over the ring's
// whole life, so a notification that names an overwritten slot never matches.
//
// One writer per name (enforced with flock on the object), any number of
// readers in any processes. Layout of the object:
//   [RingHeader][SlotMeta x slots][pad to 64][payload slot 0][payload slot 1]...
// every payload starts at a multiple of 64 bytes.
//
// Write n (n = 0, 1, 2, ... over the ring's life) goes to slot n % slots; its
// generation is 2n+1 while being written and 2n+2 once committed. A fresh
// object starts n at the wall clock in microseconds, so even a ring that was
// unlinked and created again never reuses a generation an old notification
// may still carry. A writer that restarts with the same geometry attaches and
// continues n; a different geometry unlinks the old object, creates a new one
// (n continued) and bumps the epoch in the OLD header, which makes its readers
// reopen the name on their next call.
//
// Never-shrinking: the writer never truncates an object a reader may have
// mapped (it replaces it), so a reader never takes SIGBUS from this code.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace stickies::transport {

/// What a notification carries. slot = -1 means "no frame".
struct SlotRef {
  int32_t slot = -1;
  int64_t generation = 0;
};

/// The metadata stored with each frame (inside the seqlock).
struct FrameInfo {
  int64_t seq = 0;
  int32_t width = 0, height = 0, stride = 0;
  uint32_t bytes = 0;
};

/// Sizes accepted by create() (a larger ring is a configuration mistake).
inline constexpr int kMaxSlots = 4096;
inline constexpr size_t kMaxSlotBytes = size_t{1} << 30;

/// The single writer of a ring. Movable, not copyable. Not thread-safe: one
/// thread writes.
class FrameRingWriter {
 public:
  // Creates or attaches to the shm object `name` (e.g. "/stickies_frames") with
  // `slots` slots of `slot_bytes` each (see the file comment for restart and
  // geometry change). Touches every page. Throws std::runtime_error naming the
  // object and the errno text on failure, including when another live writer
  // holds the ring.
  static FrameRingWriter create(const std::string& name, int slots, size_t slot_bytes);

  FrameRingWriter(FrameRingWriter&& other) noexcept;
  FrameRingWriter& operator=(FrameRingWriter&& other) noexcept;
  FrameRingWriter(const FrameRingWriter&) = delete;
  FrameRingWriter& operator=(const FrameRingWriter&) = delete;
  ~FrameRingWriter();

  // Two-phase write without an extra copy: begin() marks the next slot as
  // being written (odd generation), stores `info` and returns the slot's pixels
  // (slotBytes() bytes, 64-byte aligned); commit() publishes it and returns the
  // ref the notification must carry. Calling begin() again before commit()
  // abandons the pending write and restarts it in the same slot. Throws
  // std::invalid_argument when info.bytes > slotBytes() or stride * height >
  // bytes, std::logic_error on commit() without begin(). No heap allocation.
  uint8_t* begin(const FrameInfo& info);
  SlotRef commit();
  /// begin + memcpy(info.bytes) + commit.
  SlotRef write(const FrameInfo& info, const uint8_t* pixels);

  int slots() const { return slots_; }
  size_t slotBytes() const { return slot_bytes_; }
  const std::string& name() const { return name_; }
  /// The index of the next write (generation of its commit = 2 * nextIndex() + 2).
  int64_t nextIndex() const { return next_; }
  /// Removes the name and bumps the epoch so readers look for a new ring. The
  /// mapping stays usable until destruction. Only the owner, only if asked.
  void unlink();

 private:
  FrameRingWriter() = default;
  void release() noexcept;

  std::string name_;
  int fd_ = -1;
  uint8_t* map_ = nullptr;
  size_t map_bytes_ = 0;
  int slots_ = 0;
  size_t slot_bytes_ = 0;
  size_t data_offset_ = 0;
  size_t slot_stride_ = 0;
  int64_t next_ = 0;      // index of the next write
  int64_t pending_ = -1;  // index begun and not committed, or -1
};

/// A reader of a ring, usually in another process. Not thread-safe (one per
/// thread); cheap to have several.
class FrameRingReader {
 public:
  /// Throws std::runtime_error if the object is missing, not initialised yet,
  /// truncated or not a frame ring (message names the object and the reason).
  static FrameRingReader open(const std::string& name);
  /// nullopt if the object does not exist or its writer is still initialising
  /// it; throws like open() for a foreign or corrupt object.
  static std::optional<FrameRingReader> tryOpen(const std::string& name);

  FrameRingReader(FrameRingReader&& other) noexcept;
  FrameRingReader& operator=(FrameRingReader&& other) noexcept;
  FrameRingReader(const FrameRingReader&) = delete;
  FrameRingReader& operator=(const FrameRingReader&) = delete;
  ~FrameRingReader();

  // Zero-copy: a view of the slot if it currently holds `ref.generation`
  // (info is consistent when returned); nullopt (and dropped() += 1) when the
  // ref is malformed, the slot is being written or was already overwritten.
  // After using the pixels the caller MUST call stillValid(ref); false means
  // the frame was torn while read: drop it (dropped() += 1).
  // If the writer re-initialised the ring (epoch change) view() first reopens
  // the name (this rare path allocates); pixels of earlier views stay mapped
  // (the last kMaxRetired replaced mappings are kept until destruction).
  // No heap allocation otherwise.
  struct View {
    const uint8_t* pixels;
    FrameInfo info;
  };
  std::optional<View> view(const SlotRef& ref);
  bool stillValid(const SlotRef& ref);
  /// Copies the frame into dst (capacity cap) and verifies it; false = dropped
  /// (counted once), also when info.bytes > cap. `info` may be null.
  bool copy(const SlotRef& ref, uint8_t* dst, size_t cap, FrameInfo* info);

  uint64_t dropped() const { return dropped_; }
  int slots() const { return slots_; }
  size_t slotBytes() const { return slot_bytes_; }
  const std::string& name() const { return name_; }
  /// How many times this reader reopened the ring after an epoch change.
  int remaps() const { return remaps_; }

  static constexpr size_t kMaxRetired = 8;

 private:
  struct Mapping {
    const uint8_t* map = nullptr;
    size_t bytes = 0;
  };
  FrameRingReader() = default;
  // 0 = ok (fills *out), 1 = missing or initialising (msg says which), 2 = bad.
  static int openMapping(const std::string& name, FrameRingReader* out, std::string* msg);
  void adopt(FrameRingReader&& fresh);
  void maybeRemap();
  bool refInRange(const SlotRef& ref) const;
  std::optional<View> viewNoCount(const SlotRef& ref);
  bool stillValidNoCount(const SlotRef& ref) const;
  void release() noexcept;

  std::string name_;
  Mapping current_;
  std::vector<Mapping> retired_;
  int slots_ = 0;
  size_t slot_bytes_ = 0;
  size_t data_offset_ = 0;
  size_t slot_stride_ = 0;
  uint64_t epoch_ = 0;
  uint64_t dropped_ = 0;
  int remaps_ = 0;
};

}  // namespace stickies::transport
