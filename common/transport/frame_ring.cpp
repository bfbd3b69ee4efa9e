#include "transport/frame_ring.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <new>
#include <stdexcept>
#include <utility>

namespace stickies::transport {
namespace {

constexpr uint64_t kMagic = 0x31474e49524b5453ull;  // "STKRING1" little-endian
constexpr uint32_t kVersion = 1;
constexpr size_t kAlign = 64;

// The mapped header. Geometry fields are written once, before `magic` is
// published with release; readers load `magic` with acquire and then validate
// every field against what they compute themselves.
struct alignas(64) RingHeader {
  std::atomic<uint64_t> magic;
  uint32_t version;
  uint32_t header_bytes;  // sizeof(RingHeader)
  uint32_t meta_bytes;    // sizeof(SlotMeta)
  int32_t slots;
  uint64_t slot_bytes;
  uint64_t slot_stride;
  uint64_t data_offset;
  uint64_t total_bytes;
  alignas(64) std::atomic<uint64_t> epoch;  // bumped when this object is retired
  std::atomic<int64_t> next;                // index of the next write
  std::atomic<int32_t> writer_pid;          // informational
};

// One seqlock per slot: `generation` odd while the writer fills the slot.
// The metadata are atomics (relaxed) so that a racing read is not a data race.
struct alignas(64) SlotMeta {
  std::atomic<int64_t> generation;
  std::atomic<int64_t> seq;
  std::atomic<int32_t> width;
  std::atomic<int32_t> height;
  std::atomic<int32_t> stride;
  std::atomic<uint32_t> bytes;
};

static_assert(sizeof(RingHeader) == 128);
static_assert(sizeof(SlotMeta) == 64);
static_assert(std::atomic<int64_t>::is_always_lock_free && std::atomic<uint64_t>::is_always_lock_free &&
                  std::atomic<int32_t>::is_always_lock_free && std::atomic<uint32_t>::is_always_lock_free,
              "shared-memory atomics must be lock-free");

struct Layout {
  size_t slot_stride;
  size_t data_offset;
  size_t total;
};

constexpr size_t roundUp(size_t v, size_t a) { return (v + a - 1) / a * a; }

// slots <= kMaxSlots and slot_bytes <= kMaxSlotBytes keep this far from overflow.
Layout layoutFor(int slots, size_t slot_bytes) {
  Layout l{};
  l.slot_stride = roundUp(slot_bytes, kAlign);
  l.data_offset = roundUp(sizeof(RingHeader) + static_cast<size_t>(slots) * sizeof(SlotMeta), kAlign);
  l.total = l.data_offset + static_cast<size_t>(slots) * l.slot_stride;
  return l;
}

std::string prefix(const std::string& name) { return "frame ring '" + name + "': "; }

[[noreturn]] void throwSys(const std::string& name, const char* what, int err) {
  throw std::runtime_error(prefix(name) + what + " failed: " + std::strerror(err));
}

void checkName(const std::string& name) {
  if (name.size() < 2 || name[0] != '/' || name.find('/', 1) != std::string::npos || name.size() > 250)
    throw std::runtime_error(prefix(name) + "invalid shm name (must be \"/word\", no other '/', < 251 chars)");
}

RingHeader* headerOf(uint8_t* map) { return std::launder(reinterpret_cast<RingHeader*>(map)); }
const RingHeader* headerOf(const uint8_t* map) {
  return std::launder(reinterpret_cast<const RingHeader*>(map));
}
SlotMeta* metaOf(uint8_t* map, int slot) {
  return std::launder(reinterpret_cast<SlotMeta*>(map + sizeof(RingHeader)) + slot);
}
const SlotMeta* metaOf(const uint8_t* map, int slot) {
  return std::launder(reinterpret_cast<const SlotMeta*>(map + sizeof(RingHeader)) + slot);
}

// Start of the write index of a fresh ring: the wall clock in microseconds, so
// a ring created again under the same name never reuses a generation.
int64_t clockStart() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return std::max<int64_t>(0, static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000);
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  int release() { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

void lockOrThrow(int fd, const std::string& name) {
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    int err = errno;
    if (err == EWOULDBLOCK)
      throw std::runtime_error(prefix(name) + "another writer holds the ring (flock: " + std::strerror(err) + ")");
    throwSys(name, "flock", err);
  }
}

}  // namespace

// ---------------------------------------------------------------- writer

FrameRingWriter::FrameRingWriter(FrameRingWriter&& o) noexcept
    : name_(std::move(o.name_)),
      fd_(std::exchange(o.fd_, -1)),
      map_(std::exchange(o.map_, nullptr)),
      map_bytes_(std::exchange(o.map_bytes_, 0)),
      slots_(std::exchange(o.slots_, 0)),
      slot_bytes_(std::exchange(o.slot_bytes_, 0)),
      data_offset_(o.data_offset_),
      slot_stride_(o.slot_stride_),
      next_(o.next_),
      pending_(std::exchange(o.pending_, -1)) {}

FrameRingWriter& FrameRingWriter::operator=(FrameRingWriter&& o) noexcept {
  if (this != &o) {
    release();
    name_ = std::move(o.name_);
    fd_ = std::exchange(o.fd_, -1);
    map_ = std::exchange(o.map_, nullptr);
    map_bytes_ = std::exchange(o.map_bytes_, 0);
    slots_ = std::exchange(o.slots_, 0);
    slot_bytes_ = std::exchange(o.slot_bytes_, 0);
    data_offset_ = o.data_offset_;
    slot_stride_ = o.slot_stride_;
    next_ = o.next_;
    pending_ = std::exchange(o.pending_, -1);
  }
  return *this;
}

FrameRingWriter::~FrameRingWriter() { release(); }

void FrameRingWriter::release() noexcept {
  if (map_) {
    headerOf(map_)->writer_pid.store(0, std::memory_order_relaxed);
    ::munmap(map_, map_bytes_);
  }
  if (fd_ >= 0) ::close(fd_);  // releases the writer lock
  map_ = nullptr;
  fd_ = -1;
}

FrameRingWriter FrameRingWriter::create(const std::string& name, int slots, size_t slot_bytes) {
  checkName(name);
  if (slots < 1 || slots > kMaxSlots)
    throw std::runtime_error(prefix(name) + "slots must be in [1, " + std::to_string(kMaxSlots) + "], got " +
                             std::to_string(slots));
  if (slot_bytes < 1 || slot_bytes > kMaxSlotBytes)
    throw std::runtime_error(prefix(name) + "slot_bytes must be in [1, 2^30], got " + std::to_string(slot_bytes));
  const Layout L = layoutFor(slots, slot_bytes);

  // Creates a fresh object (O_EXCL); nullopt when someone else created the name first.
  auto createFresh = [&](uint64_t epoch, int64_t next) -> std::optional<FrameRingWriter> {
    Fd fd(::shm_open(name.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0660));
    if (fd.get() < 0) {
      if (errno == EEXIST) return std::nullopt;
      throwSys(name, "shm_open(O_CREAT)", errno);
    }
    lockOrThrow(fd.get(), name);
    auto fail = [&](const char* what, int err) {
      ::shm_unlink(name.c_str());
      throwSys(name, what, err);
    };
    if (::ftruncate(fd.get(), static_cast<off_t>(L.total)) != 0) fail("ftruncate", errno);
    // Reserve the pages now: a full /dev/shm is an error here, not a SIGBUS later.
    if (int err = ::posix_fallocate(fd.get(), 0, static_cast<off_t>(L.total)); err != 0)
      fail("posix_fallocate (is /dev/shm full?)", err);
    void* m = ::mmap(nullptr, L.total, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_POPULATE, fd.get(), 0);
    if (m == MAP_FAILED) fail("mmap", errno);
    auto* map = static_cast<uint8_t*>(m);
    std::memset(map, 0, L.total);  // touches every page (first touches are slow)
    RingHeader* h = ::new (map) RingHeader{};
    for (int s = 0; s < slots; ++s) ::new (map + sizeof(RingHeader) + s * sizeof(SlotMeta)) SlotMeta{};
    h->version = kVersion;
    h->header_bytes = sizeof(RingHeader);
    h->meta_bytes = sizeof(SlotMeta);
    h->slots = slots;
    h->slot_bytes = slot_bytes;
    h->slot_stride = L.slot_stride;
    h->data_offset = L.data_offset;
    h->total_bytes = L.total;
    h->epoch.store(epoch, std::memory_order_relaxed);
    h->next.store(next, std::memory_order_relaxed);
    h->writer_pid.store(static_cast<int32_t>(::getpid()), std::memory_order_relaxed);
    h->magic.store(kMagic, std::memory_order_release);  // published: readers may validate now

    FrameRingWriter w;
    w.name_ = name;
    w.fd_ = fd.release();
    w.map_ = map;
    w.map_bytes_ = L.total;
    w.slots_ = slots;
    w.slot_bytes_ = slot_bytes;
    w.data_offset_ = L.data_offset;
    w.slot_stride_ = L.slot_stride;
    w.next_ = next;
    return w;
  };

  for (int attempt = 0; attempt < 8; ++attempt) {
    Fd fd(::shm_open(name.c_str(), O_RDWR | O_CLOEXEC, 0));
    if (fd.get() < 0) {
      if (errno != ENOENT) throwSys(name, "shm_open", errno);
      if (auto w = createFresh(1, clockStart())) return std::move(*w);
      continue;  // lost a race with another creator: look again
    }
    lockOrThrow(fd.get(), name);
    struct stat st {};
    if (::fstat(fd.get(), &st) != 0) throwSys(name, "fstat", errno);
    const size_t size = static_cast<size_t>(st.st_size);

    bool ours = false;
    uint64_t old_epoch = 0;
    int64_t old_next = 0;
    uint8_t* old_map = nullptr;
    if (size >= sizeof(RingHeader)) {
      void* m = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_POPULATE, fd.get(), 0);
      if (m == MAP_FAILED) throwSys(name, "mmap", errno);
      old_map = static_cast<uint8_t*>(m);
      RingHeader* h = headerOf(old_map);
      ours = h->magic.load(std::memory_order_acquire) == kMagic && h->version == kVersion &&
             h->header_bytes == sizeof(RingHeader) && h->meta_bytes == sizeof(SlotMeta);
      if (ours) {
        old_epoch = h->epoch.load(std::memory_order_acquire);
        old_next = std::max<int64_t>(0, h->next.load(std::memory_order_acquire));
        const bool same = h->slots == slots && h->slot_bytes == slot_bytes && h->slot_stride == L.slot_stride &&
                          h->data_offset == L.data_offset && h->total_bytes == L.total && size >= L.total;
        if (same) {
          // Attach: continue after every generation any slot ever showed
          // (an odd one is a write that a crashed writer never committed).
          int64_t next = old_next;
          for (int s = 0; s < slots; ++s) {
            const int64_t g = metaOf(old_map, s)->generation.load(std::memory_order_acquire);
            if (g > 0) next = std::max(next, (g + 1) / 2);
          }
          h->next.store(next, std::memory_order_release);
          h->writer_pid.store(static_cast<int32_t>(::getpid()), std::memory_order_relaxed);
          FrameRingWriter w;
          w.name_ = name;
          w.fd_ = fd.release();
          w.map_ = old_map;
          w.map_bytes_ = size;
          w.slots_ = slots;
          w.slot_bytes_ = slot_bytes;
          w.data_offset_ = L.data_offset;
          w.slot_stride_ = L.slot_stride;
          w.next_ = next;
          return w;
        }
        for (int s = 0; s < h->slots && sizeof(RingHeader) + (s + 1) * sizeof(SlotMeta) <= size; ++s) {
          const int64_t g = metaOf(old_map, s)->generation.load(std::memory_order_acquire);
          if (g > 0) old_next = std::max(old_next, (g + 1) / 2);
        }
      }
    }
    // Different geometry or not a ring at all: replace the object. Readers of
    // the old one keep a valid mapping; the epoch bump tells them to reopen.
    if (::shm_unlink(name.c_str()) != 0 && errno != ENOENT) {
      int err = errno;
      if (old_map) ::munmap(old_map, size);
      throwSys(name, "shm_unlink (replacing the old ring)", err);
    }
    std::optional<FrameRingWriter> w;
    try {
      w = createFresh(old_epoch + 1, std::max(old_next, clockStart()));
    } catch (...) {
      if (old_map) {
        if (ours) headerOf(old_map)->epoch.store(old_epoch + 1, std::memory_order_release);
        ::munmap(old_map, size);
      }
      throw;
    }
    if (old_map) {
      if (ours) headerOf(old_map)->epoch.store(old_epoch + 1, std::memory_order_release);
      ::munmap(old_map, size);
    }
    if (w) return std::move(*w);
  }
  throw std::runtime_error(prefix(name) + "could not create or attach (kept racing with other creators)");
}

uint8_t* FrameRingWriter::begin(const FrameInfo& info) {
  if (!map_) throw std::logic_error("FrameRingWriter::begin on a moved-from writer");
  if (info.bytes > slot_bytes_ || info.width < 0 || info.height < 0 || info.stride < 0 ||
      static_cast<int64_t>(info.stride) * info.height > static_cast<int64_t>(info.bytes))
    throw std::invalid_argument(prefix(name_) + "frame of " + std::to_string(info.bytes) + " bytes (" +
                                std::to_string(info.width) + "x" + std::to_string(info.height) + ", stride " +
                                std::to_string(info.stride) + ") does not fit a " + std::to_string(slot_bytes_) +
                                "-byte slot or is inconsistent");
  const int64_t n = next_;  // a pending write is restarted in place (next_ moves on commit)
  const int slot = static_cast<int>(n % slots_);
  SlotMeta* m = metaOf(map_, slot);
  m->generation.store(2 * n + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);  // odd generation before any data store
  m->seq.store(info.seq, std::memory_order_relaxed);
  m->width.store(info.width, std::memory_order_relaxed);
  m->height.store(info.height, std::memory_order_relaxed);
  m->stride.store(info.stride, std::memory_order_relaxed);
  m->bytes.store(info.bytes, std::memory_order_relaxed);
  pending_ = n;
  return map_ + data_offset_ + static_cast<size_t>(slot) * slot_stride_;
}

SlotRef FrameRingWriter::commit() {
  if (pending_ < 0) throw std::logic_error("FrameRingWriter::commit without begin");
  const int64_t n = pending_;
  const int slot = static_cast<int>(n % slots_);
  const int64_t gen = 2 * n + 2;
  metaOf(map_, slot)->generation.store(gen, std::memory_order_release);  // data before even generation
  headerOf(map_)->next.store(n + 1, std::memory_order_release);
  next_ = n + 1;
  pending_ = -1;
  return SlotRef{slot, gen};
}

SlotRef FrameRingWriter::write(const FrameInfo& info, const uint8_t* pixels) {
  uint8_t* dst = begin(info);
  if (info.bytes > 0) std::memcpy(dst, pixels, info.bytes);
  return commit();
}

void FrameRingWriter::unlink() {
  if (::shm_unlink(name_.c_str()) != 0 && errno != ENOENT) throwSys(name_, "shm_unlink", errno);
  if (map_) headerOf(map_)->epoch.fetch_add(1, std::memory_order_acq_rel);
}

// ---------------------------------------------------------------- reader

FrameRingReader::FrameRingReader(FrameRingReader&& o) noexcept
    : name_(std::move(o.name_)),
      current_(std::exchange(o.current_, Mapping{})),
      retired_(std::move(o.retired_)),
      slots_(std::exchange(o.slots_, 0)),
      slot_bytes_(std::exchange(o.slot_bytes_, 0)),
      data_offset_(o.data_offset_),
      slot_stride_(o.slot_stride_),
      epoch_(o.epoch_),
      dropped_(o.dropped_),
      remaps_(o.remaps_) {
  o.retired_.clear();
}

FrameRingReader& FrameRingReader::operator=(FrameRingReader&& o) noexcept {
  if (this != &o) {
    release();
    name_ = std::move(o.name_);
    current_ = std::exchange(o.current_, Mapping{});
    retired_ = std::move(o.retired_);
    o.retired_.clear();
    slots_ = std::exchange(o.slots_, 0);
    slot_bytes_ = std::exchange(o.slot_bytes_, 0);
    data_offset_ = o.data_offset_;
    slot_stride_ = o.slot_stride_;
    epoch_ = o.epoch_;
    dropped_ = o.dropped_;
    remaps_ = o.remaps_;
  }
  return *this;
}

FrameRingReader::~FrameRingReader() { release(); }

void FrameRingReader::release() noexcept {
  if (current_.map) ::munmap(const_cast<uint8_t*>(current_.map), current_.bytes);
  for (const Mapping& m : retired_) ::munmap(const_cast<uint8_t*>(m.map), m.bytes);
  current_ = Mapping{};
  retired_.clear();
  slots_ = 0;
}

int FrameRingReader::openMapping(const std::string& name, FrameRingReader* out, std::string* msg) {
  if (name.size() < 2 || name[0] != '/' || name.find('/', 1) != std::string::npos || name.size() > 250) {
    *msg = prefix(name) + "invalid shm name";
    return 2;
  }
  Fd fd(::shm_open(name.c_str(), O_RDONLY | O_CLOEXEC, 0));
  if (fd.get() < 0) {
    int err = errno;
    *msg = prefix(name) + (err == ENOENT ? "does not exist (no writer has created it)"
                                         : std::string("shm_open failed: ") + std::strerror(err));
    return err == ENOENT ? 1 : 2;
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    *msg = prefix(name) + "fstat failed: " + std::strerror(errno);
    return 2;
  }
  const size_t size = static_cast<size_t>(st.st_size);
  if (size == 0) {
    *msg = prefix(name) + "is empty (its writer is still creating it?)";
    return 1;
  }
  if (size < sizeof(RingHeader)) {
    *msg = prefix(name) + "truncated or not a frame ring: " + std::to_string(size) + " bytes, smaller than the " +
           std::to_string(sizeof(RingHeader)) + "-byte header";
    return 2;
  }
  void* m = ::mmap(nullptr, size, PROT_READ, MAP_SHARED | MAP_POPULATE, fd.get(), 0);
  if (m == MAP_FAILED) {
    *msg = prefix(name) + "mmap failed: " + std::strerror(errno);
    return 2;
  }
  const auto* map = static_cast<const uint8_t*>(m);
  auto bad = [&](std::string why, int rc = 2) {
    ::munmap(m, size);
    *msg = prefix(name) + why;
    return rc;
  };
  const RingHeader* h = headerOf(map);
  const uint64_t magic = h->magic.load(std::memory_order_acquire);
  if (magic == 0) return bad("is not initialised (magic is zero: its writer is still creating it, or it is not a frame ring)", 1);
  if (magic != kMagic) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "is not a stickies frame ring (magic 0x%016" PRIx64 ", expected 0x%016" PRIx64 ")",
                  magic, kMagic);
    return bad(buf);
  }
  if (h->version != kVersion)
    return bad("has layout version " + std::to_string(h->version) + ", this build reads version " +
               std::to_string(kVersion));
  if (h->header_bytes != sizeof(RingHeader) || h->meta_bytes != sizeof(SlotMeta))
    return bad("has a header of a different layout (header " + std::to_string(h->header_bytes) + " bytes, slot meta " +
               std::to_string(h->meta_bytes) + " bytes)");
  const int32_t slots = h->slots;
  const uint64_t slot_bytes = h->slot_bytes;
  if (slots < 1 || slots > kMaxSlots) return bad("has a corrupt header: slots = " + std::to_string(slots));
  if (slot_bytes < 1 || slot_bytes > kMaxSlotBytes)
    return bad("has a corrupt header: slot_bytes = " + std::to_string(slot_bytes));
  const Layout L = layoutFor(slots, static_cast<size_t>(slot_bytes));
  if (h->slot_stride != L.slot_stride || h->data_offset != L.data_offset || h->total_bytes != L.total)
    return bad("has an inconsistent header (stride/offset/size do not follow from " + std::to_string(slots) +
               " slots of " + std::to_string(slot_bytes) + " bytes)");
  if (size < L.total)
    return bad("is truncated: " + std::to_string(size) + " bytes, its header needs " + std::to_string(L.total));

  out->name_ = name;
  out->current_ = Mapping{map, size};
  out->slots_ = slots;
  out->slot_bytes_ = static_cast<size_t>(slot_bytes);
  out->data_offset_ = L.data_offset;
  out->slot_stride_ = L.slot_stride;
  out->epoch_ = h->epoch.load(std::memory_order_acquire);
  return 0;
}

FrameRingReader FrameRingReader::open(const std::string& name) {
  FrameRingReader r;
  std::string msg;
  if (openMapping(name, &r, &msg) != 0) throw std::runtime_error(msg);
  return r;
}

std::optional<FrameRingReader> FrameRingReader::tryOpen(const std::string& name) {
  FrameRingReader r;
  std::string msg;
  const int rc = openMapping(name, &r, &msg);
  if (rc == 1) return std::nullopt;
  if (rc == 2) throw std::runtime_error(msg);
  return r;
}

void FrameRingReader::adopt(FrameRingReader&& fresh) {
  if (retired_.size() >= kMaxRetired) {
    ::munmap(const_cast<uint8_t*>(retired_.front().map), retired_.front().bytes);
    retired_.erase(retired_.begin());
  }
  retired_.push_back(current_);
  current_ = std::exchange(fresh.current_, Mapping{});
  slots_ = fresh.slots_;
  slot_bytes_ = fresh.slot_bytes_;
  data_offset_ = fresh.data_offset_;
  slot_stride_ = fresh.slot_stride_;
  epoch_ = fresh.epoch_;
  ++remaps_;
}

void FrameRingReader::maybeRemap() {
  if (!current_.map) return;
  if (headerOf(current_.map)->epoch.load(std::memory_order_acquire) == epoch_) return;
  // Rare path (the writer replaced or removed the ring): allocates.
  FrameRingReader fresh;
  std::string msg;
  if (openMapping(name_, &fresh, &msg) != 0) return;  // nothing usable yet: keep the old mapping, retry next call
  adopt(std::move(fresh));
}

bool FrameRingReader::refInRange(const SlotRef& ref) const {
  // Everything here comes from the untrusted message; bounds come from the
  // header validated at open. Generation 2n+2 belongs to slot n % slots.
  if (!current_.map || ref.slot < 0 || ref.slot >= slots_) return false;
  if (ref.generation < 2 || (ref.generation & 1) != 0) return false;
  return (ref.generation / 2 - 1) % slots_ == ref.slot;
}

std::optional<FrameRingReader::View> FrameRingReader::viewNoCount(const SlotRef& ref) {
  maybeRemap();
  if (!refInRange(ref)) return std::nullopt;
  const SlotMeta* m = metaOf(current_.map, ref.slot);
  const int64_t g1 = m->generation.load(std::memory_order_acquire);
  if (g1 != ref.generation) return std::nullopt;  // being written, overwritten, or never this frame
  FrameInfo info;
  info.seq = m->seq.load(std::memory_order_relaxed);
  info.width = m->width.load(std::memory_order_relaxed);
  info.height = m->height.load(std::memory_order_relaxed);
  info.stride = m->stride.load(std::memory_order_relaxed);
  info.bytes = m->bytes.load(std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_acquire);
  if (m->generation.load(std::memory_order_relaxed) != g1) return std::nullopt;  // metadata torn
  if (info.bytes > slot_bytes_ || info.width < 0 || info.height < 0 || info.stride < 0 ||
      static_cast<int64_t>(info.stride) * info.height > static_cast<int64_t>(info.bytes))
    return std::nullopt;  // a writer bug or a corrupt slot: never hand out bounds beyond the slot
  return View{current_.map + data_offset_ + static_cast<size_t>(ref.slot) * slot_stride_, info};
}

bool FrameRingReader::stillValidNoCount(const SlotRef& ref) const {
  if (!refInRange(ref)) return false;
  std::atomic_thread_fence(std::memory_order_acquire);  // the pixel reads before the generation reload
  return metaOf(current_.map, ref.slot)->generation.load(std::memory_order_relaxed) == ref.generation;
}

std::optional<FrameRingReader::View> FrameRingReader::view(const SlotRef& ref) {
  auto v = viewNoCount(ref);
  if (!v) ++dropped_;
  return v;
}

bool FrameRingReader::stillValid(const SlotRef& ref) {
  const bool ok = stillValidNoCount(ref);
  if (!ok) ++dropped_;
  return ok;
}

bool FrameRingReader::copy(const SlotRef& ref, uint8_t* dst, size_t cap, FrameInfo* info) {
  auto v = viewNoCount(ref);
  if (!v || v->info.bytes > cap) {
    ++dropped_;
    return false;
  }
  if (v->info.bytes > 0) std::memcpy(dst, v->pixels, v->info.bytes);
  if (!stillValidNoCount(ref)) {
    ++dropped_;
    return false;
  }
  if (info) *info = v->info;
  return true;
}

}  // namespace stickies::transport
