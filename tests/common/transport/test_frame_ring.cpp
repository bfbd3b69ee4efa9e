// The shared-memory frame ring (common/transport/frame_ring): seqlock torn-read
// detection, wrap-around, slow and late readers, writer restarts (in another
// process), geometry changes, malformed refs, foreign objects, and a
// writer/reader stress run. Every test uses its own shm name (pid + counter)
// and removes it.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstring>
#include <functional>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "error_of.h"
#include "transport/frame_ring.h"

using stickies::transport::FrameInfo;
using stickies::transport::FrameRingReader;
using stickies::transport::FrameRingWriter;
using stickies::transport::SlotRef;

namespace {

// Same function as tests/support/ring_writer_main.cpp: consecutive seqs differ
// in every byte (131 is odd), so any mix of two frames is detectable.
uint8_t ringPattern(int64_t seq, size_t i) { return static_cast<uint8_t>(seq * 131 + static_cast<int64_t>(i * 7 + (i >> 9))); }

// A unique shm name, unlinked on destruction.
class ShmName {
 public:
  explicit ShmName(const char* tag) {
    static int counter = 0;
    name_ = "/stickies_test_ring_" + std::to_string(::getpid()) + "_" + tag + "_" + std::to_string(counter++);
    ::shm_unlink(name_.c_str());
  }
  ~ShmName() { ::shm_unlink(name_.c_str()); }
  const std::string& str() const { return name_; }

 private:
  std::string name_;
};

FrameInfo infoFor(int64_t seq, uint32_t bytes) {
  FrameInfo f;
  f.seq = seq;
  f.width = static_cast<int32_t>(bytes);
  f.height = 1;
  f.stride = static_cast<int32_t>(bytes);
  f.bytes = bytes;
  return f;
}

SlotRef writeFrame(FrameRingWriter& w, int64_t seq, size_t bytes = 0) {
  if (bytes == 0) bytes = w.slotBytes();
  uint8_t* p = w.begin(infoFor(seq, static_cast<uint32_t>(bytes)));
  for (size_t i = 0; i < bytes; ++i) p[i] = ringPattern(seq, i);
  return w.commit();
}

bool frameIs(const uint8_t* p, size_t bytes, int64_t seq) {
  for (size_t i = 0; i < bytes; ++i)
    if (p[i] != ringPattern(seq, i)) return false;
  return true;
}

template <typename F>
std::string errorOf(F&& f) {
  return stickies::test::errorOf<std::runtime_error>(std::forward<F>(f));
}

// Creates a foreign shm object of `bytes` bytes filled by `fill`.
void makeForeign(const std::string& name, size_t bytes, const std::function<void(uint8_t*)>& fill) {
  int fd = ::shm_open(name.c_str(), O_RDWR | O_CREAT | O_TRUNC, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, static_cast<off_t>(bytes)), 0);
  if (bytes > 0) {
    void* m = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    ASSERT_NE(m, MAP_FAILED);
    fill(static_cast<uint8_t*>(m));
    ::munmap(m, bytes);
  }
  ::close(fd);
}

// Edits the raw bytes of an existing shm object.
void patchShm(const std::string& name, const std::function<void(uint8_t*, size_t)>& edit) {
  int fd = ::shm_open(name.c_str(), O_RDWR, 0);
  ASSERT_GE(fd, 0);
  struct stat st {};
  ASSERT_EQ(::fstat(fd, &st), 0);
  void* m = ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ASSERT_NE(m, MAP_FAILED);
  edit(static_cast<uint8_t*>(m), static_cast<size_t>(st.st_size));
  ::munmap(m, static_cast<size_t>(st.st_size));
  ::close(fd);
}

// Runs the helper writer process; returns its refs (seq in the FrameInfo) and exit status.
struct ChildRun {
  std::vector<std::pair<SlotRef, int64_t>> refs;
  long long next = -1;
  int status = -1;
};
ChildRun runChildWriter(const std::string& name, int slots, size_t slot_bytes, int count, int64_t seq_base,
                        bool crash = false) {
  std::string cmd = std::string(STICKIES_RING_WRITER) + " " + name + " " + std::to_string(slots) + " " +
                    std::to_string(slot_bytes) + " " + std::to_string(count) + " " + std::to_string(seq_base) +
                    (crash ? " --crash-mid-write" : "");
  ChildRun run;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return run;
  char line[256];
  while (std::fgets(line, sizeof line, p)) {
    int slot = 0;
    long long gen = 0, seq = 0;
    if (std::sscanf(line, "ref %d %lld %lld", &slot, &gen, &seq) == 3)
      run.refs.push_back({SlotRef{slot, gen}, seq});
    else
      std::sscanf(line, "next %lld", &run.next);
  }
  const int st = ::pclose(p);
  run.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return run;
}

}  // namespace

TEST(FrameRing, WriteViewCopyRoundTrip) {
  ShmName name("roundtrip");
  auto w = FrameRingWriter::create(name.str(), 4, 1000);
  EXPECT_EQ(w.slots(), 4);
  EXPECT_EQ(w.slotBytes(), 1000u);
  EXPECT_EQ(w.name(), name.str());
  auto r = FrameRingReader::open(name.str());
  EXPECT_EQ(r.slots(), 4);
  EXPECT_EQ(r.slotBytes(), 1000u);

  FrameInfo info{42, 30, 20, 40, 800};
  std::vector<uint8_t> src(800);
  for (size_t i = 0; i < src.size(); ++i) src[i] = ringPattern(42, i);
  const SlotRef ref = w.write(info, src.data());
  EXPECT_GE(ref.slot, 0);
  EXPECT_LT(ref.slot, 4);
  EXPECT_EQ(ref.generation % 2, 0);

  auto v = r.view(ref);
  ASSERT_TRUE(v);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(v->pixels) % 64, 0u);
  EXPECT_EQ(v->info.seq, 42);
  EXPECT_EQ(v->info.width, 30);
  EXPECT_EQ(v->info.height, 20);
  EXPECT_EQ(v->info.stride, 40);
  EXPECT_EQ(v->info.bytes, 800u);
  EXPECT_TRUE(frameIs(v->pixels, 800, 42));
  EXPECT_TRUE(r.stillValid(ref));

  std::vector<uint8_t> dst(1000, 0);
  FrameInfo got;
  EXPECT_TRUE(r.copy(ref, dst.data(), dst.size(), &got));
  EXPECT_EQ(got.seq, 42);
  EXPECT_TRUE(frameIs(dst.data(), 800, 42));
  EXPECT_FALSE(r.copy(ref, dst.data(), 799, &got));  // does not fit the caller's buffer
  EXPECT_EQ(r.dropped(), 1u);

  // Every slot's payload is 64-byte aligned.
  for (int k = 0; k < 4; ++k) {
    const SlotRef rk = writeFrame(w, 100 + k);
    auto vk = r.view(rk);
    ASSERT_TRUE(vk);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(vk->pixels) % 64, 0u) << "slot " << rk.slot;
  }
}

TEST(FrameRing, TornWritesAreDetected) {
  ShmName name("torn");
  auto w = FrameRingWriter::create(name.str(), 2, 4096);
  auto r = FrameRingReader::open(name.str());
  const SlotRef r0 = writeFrame(w, 0);
  const SlotRef r1 = writeFrame(w, 1);
  ASSERT_TRUE(r.view(r0));
  ASSERT_TRUE(r.view(r1));

  // Begun, not committed: the slot being written (r0's) is rejected, the other is fine.
  uint8_t* p = w.begin(infoFor(2, 4096));
  std::memset(p, 0xAB, 2048);
  EXPECT_FALSE(r.view(r0));
  EXPECT_EQ(r.dropped(), 1u);
  EXPECT_TRUE(r.view(r1));
  const SlotRef r2 = w.commit();
  EXPECT_EQ(r2.slot, r0.slot);
  EXPECT_GT(r2.generation, r1.generation);
  EXPECT_FALSE(r.view(r0));  // overwritten now
  EXPECT_EQ(r.dropped(), 2u);

  // Overwritten between view() and stillValid(): torn, dropped.
  auto v = r.view(r2);
  ASSERT_TRUE(v);
  writeFrame(w, 3);
  writeFrame(w, 4);  // laps r2's slot
  EXPECT_FALSE(frameIs(v->pixels, 4096, 2));
  EXPECT_FALSE(r.stillValid(r2));
  EXPECT_EQ(r.dropped(), 3u);

  // A write merely begun while the reader holds the view also invalidates it.
  const SlotRef r5 = writeFrame(w, 5);
  const SlotRef r6 = writeFrame(w, 6);
  auto v6 = r.view(r6);
  ASSERT_TRUE(v6);
  w.begin(infoFor(7, 4096));  // slot of r5
  EXPECT_FALSE(r.view(r5));
  w.begin(infoFor(7, 4096));  // begin again: restarts the same pending write
  const SlotRef r7 = w.commit();
  EXPECT_EQ(r7.slot, r5.slot);
  w.begin(infoFor(8, 4096));  // slot of r6, which the reader is reading
  EXPECT_FALSE(r.stillValid(r6));
  w.commit();
  EXPECT_EQ(r.dropped(), 5u);
}

TEST(FrameRing, WrapAroundInvalidatesOnlyTheOldest) {
  ShmName name("wrap");
  const int slots = 4;
  auto w = FrameRingWriter::create(name.str(), slots, 256);
  auto r = FrameRingReader::open(name.str());
  std::vector<SlotRef> refs;
  for (int k = 0; k < slots + 3; ++k) refs.push_back(writeFrame(w, k));
  for (size_t k = 1; k < refs.size(); ++k) {
    EXPECT_GT(refs[k].generation, refs[k - 1].generation);
    EXPECT_EQ(refs[k].generation % 2, 0);
    EXPECT_EQ(refs[k].slot, (refs[k - 1].slot + 1) % slots);
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_FALSE(r.view(refs[k])) << k;
    EXPECT_EQ(refs[k].slot, refs[k + slots].slot);
    EXPECT_LT(refs[k].generation, refs[k + slots].generation);  // same slot, strictly newer
  }
  EXPECT_EQ(r.dropped(), 3u);
  for (int k = 3; k < slots + 3; ++k) {
    auto v = r.view(refs[k]);
    ASSERT_TRUE(v) << k;
    EXPECT_EQ(v->info.seq, k);
    EXPECT_TRUE(frameIs(v->pixels, 256, k));
    EXPECT_TRUE(r.stillValid(refs[k]));
  }
  EXPECT_EQ(r.dropped(), 3u);
}

TEST(FrameRing, SlowReaderIsLappedAndCountsDrops) {
  ShmName name("slow");
  const int slots = 3;
  auto w = FrameRingWriter::create(name.str(), slots, 512);
  auto r = FrameRingReader::open(name.str());

  // A reader that wakes up after 50 notifications: only the last `slots` survive.
  std::vector<SlotRef> refs;
  for (int k = 0; k < 50; ++k) refs.push_back(writeFrame(w, k));
  int accepted = 0;
  std::vector<uint8_t> buf(512);
  for (int k = 0; k < 50; ++k) {
    FrameInfo info;
    if (r.copy(refs[k], buf.data(), buf.size(), &info)) {
      ++accepted;
      EXPECT_GE(k, 50 - slots);
      EXPECT_EQ(info.seq, k);
      EXPECT_TRUE(frameIs(buf.data(), 512, k));
    }
  }
  EXPECT_EQ(accepted, slots);
  EXPECT_EQ(r.dropped(), static_cast<uint64_t>(50 - slots));

  // Seeded interleaving: k writes between view() and stillValid(); the frame
  // survives exactly when k < slots.
  std::mt19937 rng(12345);
  uint64_t expected_drops = r.dropped();
  int64_t seq = 1000;
  for (int it = 0; it < 300; ++it) {
    const SlotRef ref = writeFrame(w, seq++);
    auto v = r.view(ref);
    ASSERT_TRUE(v);
    const int k = static_cast<int>(rng() % (2 * slots));
    for (int j = 0; j < k; ++j) writeFrame(w, seq++);
    const bool intact = frameIs(v->pixels, 512, v->info.seq);
    const bool valid = r.stillValid(ref);
    EXPECT_EQ(valid, k < slots) << "it " << it << " k " << k;
    if (valid) {
      EXPECT_TRUE(intact);
    } else {
      ++expected_drops;
    }
  }
  EXPECT_EQ(r.dropped(), expected_drops);
}

TEST(FrameRing, LateReaderWorks) {
  ShmName name("late");
  const int slots = 5;
  auto w = FrameRingWriter::create(name.str(), slots, 300);
  std::vector<SlotRef> refs;
  for (int k = 0; k < 1000; ++k) refs.push_back(writeFrame(w, k));
  auto r = FrameRingReader::open(name.str());
  for (int k = 1000 - slots; k < 1000; ++k) {
    auto v = r.view(refs[k]);
    ASSERT_TRUE(v) << k;
    EXPECT_EQ(v->info.seq, k);
    EXPECT_TRUE(frameIs(v->pixels, 300, k));
    EXPECT_TRUE(r.stillValid(refs[k]));
  }
  EXPECT_FALSE(r.view(refs[1000 - slots - 1]));
  EXPECT_EQ(r.dropped(), 1u);
  const SlotRef next = writeFrame(w, 1000);
  EXPECT_TRUE(r.view(next));
}

TEST(FrameRing, WriterRestartInAnotherProcessContinuesGenerations) {
  ShmName name("restart");
  const int slots = 4;
  const size_t bytes = 2048;

  // First life: a child process writes 10 frames and exits.
  ChildRun a = runChildWriter(name.str(), slots, bytes, 10, 0);
  ASSERT_EQ(a.status, 0);
  ASSERT_EQ(a.refs.size(), 10u);
  auto r = FrameRingReader::open(name.str());  // opened between the two lives
  for (int k = 10 - slots; k < 10; ++k) {
    auto v = r.view(a.refs[k].first);
    ASSERT_TRUE(v) << k;
    EXPECT_EQ(v->info.seq, a.refs[k].second);
    EXPECT_TRUE(frameIs(v->pixels, bytes, a.refs[k].second));
    EXPECT_TRUE(r.stillValid(a.refs[k].first));
  }

  // Second life: another child attaches (same geometry) and continues.
  ChildRun b = runChildWriter(name.str(), slots, bytes, 6, 100);
  ASSERT_EQ(b.status, 0);
  ASSERT_EQ(b.refs.size(), 6u);
  EXPECT_EQ(b.refs[0].first.slot, (a.refs.back().first.slot + 1) % slots);
  EXPECT_EQ(b.refs[0].first.generation, a.refs.back().first.generation + 2);  // counters continued
  for (const auto& [ref, seq] : a.refs) EXPECT_FALSE(r.view(ref)) << "old ref gen " << ref.generation;
  for (int k = 6 - slots; k < 6; ++k) {
    auto v = r.view(b.refs[k].first);
    ASSERT_TRUE(v) << k;
    EXPECT_EQ(v->info.seq, b.refs[k].second);
    EXPECT_TRUE(frameIs(v->pixels, bytes, b.refs[k].second));
  }
  EXPECT_EQ(r.remaps(), 0);  // same geometry: same object, same mapping

  // Third life dies mid-frame: the begun slot is rejected...
  ChildRun c = runChildWriter(name.str(), slots, bytes, 2, 200, /*crash=*/true);
  ASSERT_EQ(c.status, 3);
  ASSERT_EQ(c.refs.size(), 2u);
  const int crashed_slot = (c.refs.back().first.slot + 1) % slots;
  for (const auto& [ref, seq] : b.refs) {
    if (ref.slot == crashed_slot) {
      EXPECT_FALSE(r.view(ref));
    }
  }
  EXPECT_TRUE(r.view(c.refs.back().first));

  // ...and an in-process writer attaches after it, skipping the crashed index.
  auto w = FrameRingWriter::create(name.str(), slots, bytes);
  EXPECT_EQ(w.nextIndex(), c.next + 1);
  const SlotRef d = writeFrame(w, 300);
  EXPECT_EQ(d.generation, c.refs.back().first.generation + 4);
  auto v = r.view(d);
  ASSERT_TRUE(v);
  EXPECT_TRUE(frameIs(v->pixels, bytes, 300));
  EXPECT_TRUE(r.view(c.refs.back().first));  // untouched by the restart

  // While a writer is alive a second one is refused, here or in another process.
  EXPECT_NE(errorOf([&] { FrameRingWriter::create(name.str(), slots, bytes); }).find("another writer"),
            std::string::npos);
  ChildRun e = runChildWriter(name.str(), slots, bytes, 1, 400);
  EXPECT_EQ(e.status, 1);
  EXPECT_TRUE(e.refs.empty());
}

TEST(FrameRing, GeometryChangeBumpsEpochAndReaderRemaps) {
  ShmName name("geometry");
  std::optional<FrameRingWriter> w = FrameRingWriter::create(name.str(), 4, 1000);
  auto r = FrameRingReader::open(name.str());
  const SlotRef a = writeFrame(*w, 1);
  auto va = r.view(a);
  ASSERT_TRUE(va);
  w.reset();

  w = FrameRingWriter::create(name.str(), 3, 5000);  // different geometry: a new object
  EXPECT_EQ(r.slots(), 4);
  const SlotRef b = writeFrame(*w, 2);
  EXPECT_GT(b.generation, a.generation);  // generations continue across the re-initialisation
  auto vb = r.view(b);                    // remaps first
  ASSERT_TRUE(vb);
  EXPECT_EQ(r.remaps(), 1);
  EXPECT_EQ(r.slots(), 3);
  EXPECT_EQ(r.slotBytes(), 5000u);
  EXPECT_EQ(vb->info.bytes, 5000u);
  EXPECT_TRUE(frameIs(vb->pixels, 5000, 2));
  EXPECT_TRUE(r.stillValid(b));
  EXPECT_FALSE(r.view(a));
  EXPECT_TRUE(frameIs(va->pixels, 1000, 1));  // the earlier view's pixels are still mapped

  // The name removed by its owner and created again from scratch: the reader
  // follows, and no old ref validates against the new ring.
  w->unlink();
  w.reset();
  EXPECT_TRUE(r.view(b));  // nothing to reopen yet: keeps the old mapping, whose frame is intact
  EXPECT_EQ(r.remaps(), 1);
  w = FrameRingWriter::create(name.str(), 3, 5000);
  const SlotRef c = writeFrame(*w, 3);
  EXPECT_GT(c.generation, b.generation);
  EXPECT_TRUE(r.view(c));
  EXPECT_EQ(r.remaps(), 2);
  EXPECT_FALSE(r.view(b));
}

TEST(FrameRing, MalformedRefsAreRejected) {
  ShmName name("malformed");
  const int slots = 4;
  auto w = FrameRingWriter::create(name.str(), slots, 128);
  auto r = FrameRingReader::open(name.str());
  SlotRef good;
  for (int k = 0; k < 6; ++k) good = writeFrame(w, k);
  ASSERT_TRUE(r.view(good));

  const std::vector<SlotRef> bad = {
      {-1, good.generation},
      {slots, good.generation},
      {INT32_MAX, good.generation},
      {INT32_MIN, good.generation},
      {good.slot, good.generation - 1},  // odd (the "being written" value)
      {good.slot, good.generation + 1},
      {good.slot, 0},
      {good.slot, -good.generation},
      {good.slot, INT64_MIN},
      {good.slot, INT64_MAX},
      {good.slot, INT64_MAX - 1},
      {good.slot, good.generation + 2 * slots},      // a future frame of this slot
      {(good.slot + 1) % slots, good.generation},    // the right generation in the wrong slot
      {SlotRef{}},                                    // the "no frame" default
  };
  std::vector<uint8_t> buf(128);
  uint64_t drops = r.dropped();
  for (const SlotRef& b : bad) {
    EXPECT_FALSE(r.view(b)) << b.slot << " " << b.generation;
    EXPECT_FALSE(r.stillValid(b)) << b.slot << " " << b.generation;
    EXPECT_FALSE(r.copy(b, buf.data(), buf.size(), nullptr)) << b.slot << " " << b.generation;
    drops += 3;
    EXPECT_EQ(r.dropped(), drops);
  }
  EXPECT_TRUE(r.view(good));
  EXPECT_TRUE(r.stillValid(good));

  // The odd value a slot shows while being written never validates.
  const int64_t pending = 2 * w.nextIndex() + 1;
  const int pending_slot = static_cast<int>(w.nextIndex() % slots);
  w.begin(infoFor(6, 128));
  EXPECT_FALSE(r.view(SlotRef{pending_slot, pending}));
  EXPECT_FALSE(r.stillValid(SlotRef{pending_slot, pending}));
  w.commit();

  // Slot metadata that point beyond the slot (a corrupt object) are never handed out.
  // SlotMeta of slot s at 128 + 64 s: generation @0, seq @8, width @16, height @20,
  // stride @24, bytes @28.
  const SlotRef last = writeFrame(w, 7);
  ASSERT_TRUE(r.view(last));
  patchShm(name.str(), [&](uint8_t* p, size_t) {
    const uint32_t huge = 1u << 31;
    std::memcpy(p + 128 + 64 * last.slot + 28, &huge, 4);
  });
  EXPECT_FALSE(r.view(last));
  EXPECT_FALSE(r.copy(last, buf.data(), buf.size(), nullptr));

  // Nor does generation 0 of a slot never written.
  ShmName fresh_name("malformed_fresh");
  auto w2 = FrameRingWriter::create(fresh_name.str(), slots, 128);
  auto r2 = FrameRingReader::open(fresh_name.str());
  const SlotRef first = writeFrame(w2, 0);
  const int unwritten = (first.slot + 1) % slots;
  EXPECT_FALSE(r2.view(SlotRef{unwritten, 0}));
  EXPECT_FALSE(r2.stillValid(SlotRef{unwritten, 0}));
  EXPECT_FALSE(r2.copy(SlotRef{unwritten, 0}, buf.data(), buf.size(), nullptr));
  EXPECT_EQ(r2.dropped(), 3u);
}

TEST(FrameRing, ForeignOrTruncatedObjectsAreClearErrors) {
  ShmName name("foreign");
  const std::string& n = name.str();

  // Missing.
  std::string e = errorOf([&] { FrameRingReader::open(n); });
  EXPECT_NE(e.find(n), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  EXPECT_FALSE(FrameRingReader::tryOpen(n));

  // Empty (a writer between shm_open and ftruncate): not ready yet.
  makeForeign(n, 0, [](uint8_t*) {});
  EXPECT_FALSE(FrameRingReader::tryOpen(n));
  EXPECT_NE(errorOf([&] { FrameRingReader::open(n); }).find("empty"), std::string::npos);

  // Small garbage.
  std::mt19937 rng(7);
  makeForeign(n, 16, [&](uint8_t* p) {
    for (int i = 0; i < 16; ++i) p[i] = static_cast<uint8_t>(rng());
  });
  e = errorOf([&] { FrameRingReader::open(n); });
  EXPECT_NE(e.find(n), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  EXPECT_THROW(FrameRingReader::tryOpen(n), std::runtime_error);

  // Big garbage.
  makeForeign(n, 1 << 16, [&](uint8_t* p) {
    for (int i = 0; i < (1 << 16); ++i) p[i] = static_cast<uint8_t>(rng() | 1);
  });
  e = errorOf([&] { FrameRingReader::open(n); });
  EXPECT_NE(e.find("not a stickies frame ring"), std::string::npos) << e;

  // A real ring, then damaged in each header field.
  auto expectOpenError = [&](const std::function<void(uint8_t*, size_t)>& edit, const char* what) {
    ::shm_unlink(n.c_str());
    { auto w = FrameRingWriter::create(n, 4, 1000); }
    patchShm(n, edit);
    const std::string msg = errorOf([&] { FrameRingReader::open(n); });
    EXPECT_NE(msg.find(n), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << "expected '" << what << "' in: " << msg;
  };
  auto put32 = [](uint8_t* p, size_t off, uint32_t v) { std::memcpy(p + off, &v, 4); };
  auto put64 = [](uint8_t* p, size_t off, uint64_t v) { std::memcpy(p + off, &v, 8); };
  // Header layout: magic @0, version @8, header_bytes @12, meta_bytes @16, slots @20,
  // slot_bytes @24, slot_stride @32, data_offset @40, total_bytes @48.
  expectOpenError([&](uint8_t* p, size_t) { put32(p, 8, 99); }, "version 99");
  expectOpenError([&](uint8_t* p, size_t) { put32(p, 12, 64); }, "different layout");
  expectOpenError([&](uint8_t* p, size_t) { put32(p, 20, 0); }, "slots = 0");
  expectOpenError([&](uint8_t* p, size_t) { put32(p, 20, 0x7fffffff); }, "slots = ");
  expectOpenError([&](uint8_t* p, size_t) { put64(p, 24, 0); }, "slot_bytes = 0");
  expectOpenError([&](uint8_t* p, size_t) { put64(p, 24, uint64_t{1} << 62); }, "slot_bytes = ");
  expectOpenError([&](uint8_t* p, size_t) { put32(p, 20, 400); }, "inconsistent");   // more slots than the sizes say
  expectOpenError([&](uint8_t* p, size_t) { put64(p, 40, 64); }, "inconsistent");    // payload over the header
  expectOpenError([&](uint8_t* p, size_t) { put64(p, 0, 0x1234); }, "not a stickies frame ring");

  // Truncated after creation (header intact, payload cut off).
  ::shm_unlink(n.c_str());
  { auto w = FrameRingWriter::create(n, 4, 100000); }
  {
    int fd = ::shm_open(n.c_str(), O_RDWR, 0);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::ftruncate(fd, 4096), 0);
    ::close(fd);
  }
  e = errorOf([&] { FrameRingReader::open(n); });
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;

  // A writer replaces whatever is there; then the ring opens.
  makeForeign(n, 100, [&](uint8_t* p) { std::memset(p, 0x5A, 100); });
  auto w = FrameRingWriter::create(n, 2, 64);
  auto r = FrameRingReader::open(n);
  EXPECT_TRUE(r.view(writeFrame(w, 9)));
}

TEST(FrameRing, ApiMisuseThrows) {
  ShmName name("misuse");
  EXPECT_THROW(FrameRingWriter::create("no_slash", 2, 64), std::runtime_error);
  EXPECT_THROW(FrameRingWriter::create("/a/b", 2, 64), std::runtime_error);
  EXPECT_THROW(FrameRingWriter::create(name.str(), 0, 64), std::runtime_error);
  EXPECT_THROW(FrameRingWriter::create(name.str(), 2, 0), std::runtime_error);
  EXPECT_THROW(FrameRingReader::open("bad/name"), std::runtime_error);

  auto w = FrameRingWriter::create(name.str(), 2, 64);
  EXPECT_THROW(w.commit(), std::logic_error);
  EXPECT_THROW(w.begin(infoFor(0, 65)), std::invalid_argument);
  FrameInfo inconsistent{0, 10, 10, 10, 64};  // stride * height = 100 > 64 bytes
  EXPECT_THROW(w.begin(inconsistent), std::invalid_argument);
  FrameInfo negative{0, -1, 1, 1, 1};
  EXPECT_THROW(w.begin(negative), std::invalid_argument);

  // Moves keep the ring working; the moved-from writer refuses to write.
  FrameRingWriter w2 = std::move(w);
  EXPECT_THROW(w.begin(infoFor(0, 8)), std::logic_error);  // NOLINT(bugprone-use-after-move)
  const SlotRef ref = writeFrame(w2, 5);
  auto r = FrameRingReader::open(name.str());
  FrameRingReader r2 = std::move(r);
  auto v = r2.view(ref);
  ASSERT_TRUE(v);
  EXPECT_TRUE(frameIs(v->pixels, 64, 5));
}

TEST(FrameRing, ConcurrentWriterAndReaderNeverAcceptATornFrame) {
  ShmName name("stress");
  const int slots = 3;
  const size_t bytes = 64 * 1024;
  auto w = FrameRingWriter::create(name.str(), slots, bytes);
  auto r = FrameRingReader::open(name.str());
  const int64_t first_index = w.nextIndex();

  std::atomic<int64_t> latest{0};  // the "notification": last committed generation
  std::atomic<bool> stop{false};
  std::atomic<int64_t> written{0};
  std::thread writer([&] {
    int64_t seq = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      const SlotRef ref = writeFrame(w, seq++);
      latest.store(ref.generation, std::memory_order_release);
    }
    written.store(seq);
  });

  int64_t accepted = 0, torn_caught = 0, view_rejected = 0, bad_accepted = 0, wrong_meta = 0, attempts = 0;
  std::vector<uint8_t> buf(bytes);
  std::mt19937 rng(2024);
  std::thread reader([&] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    while (std::chrono::steady_clock::now() < until) {
      int64_t gen = latest.load(std::memory_order_acquire);
      if (gen == 0) continue;
      // Sometimes read an older notification, as a slow consumer would.
      gen -= 2 * static_cast<int64_t>(rng() % 3);
      if (gen < 2 * first_index + 2) continue;
      const SlotRef ref{static_cast<int32_t>((gen / 2 - 1) % slots), gen};
      const int64_t expected_seq = gen / 2 - 1 - first_index;
      ++attempts;
      if (attempts % 2 == 0) {
        FrameInfo info;
        if (!r.copy(ref, buf.data(), buf.size(), &info)) continue;
        ++accepted;
        if (info.seq != expected_seq) ++wrong_meta;
        if (!frameIs(buf.data(), bytes, info.seq)) ++bad_accepted;
      } else {
        auto v = r.view(ref);
        if (!v) {
          ++view_rejected;
          continue;
        }
        const bool intact = frameIs(v->pixels, bytes, v->info.seq);
        if (!r.stillValid(ref)) {
          if (!intact) ++torn_caught;
          continue;
        }
        ++accepted;
        if (v->info.seq != expected_seq) ++wrong_meta;
        if (!intact) ++bad_accepted;
      }
    }
  });
  reader.join();
  stop = true;
  writer.join();

  std::printf("[ stress   ] written %lld, read attempts %lld, accepted %lld, dropped %llu "
              "(view rejected %lld, torn while read and caught %lld)\n",
              static_cast<long long>(written.load()), static_cast<long long>(attempts),
              static_cast<long long>(accepted), static_cast<unsigned long long>(r.dropped()),
              static_cast<long long>(view_rejected), static_cast<long long>(torn_caught));
  RecordProperty("written", std::to_string(written.load()));
  RecordProperty("accepted", std::to_string(accepted));
  RecordProperty("dropped", std::to_string(r.dropped()));
  RecordProperty("torn_caught", std::to_string(torn_caught));
  EXPECT_EQ(bad_accepted, 0) << "frames accepted with inconsistent pixels";
  EXPECT_EQ(wrong_meta, 0) << "frames accepted whose seq does not match their generation";
  EXPECT_GT(accepted, 0);
  EXPECT_GT(written.load(), 0);
  EXPECT_EQ(static_cast<int64_t>(r.dropped()), attempts - accepted);
}
