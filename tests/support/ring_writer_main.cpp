// stickies-ring-writer: a separate process that writes frames into a frame
// ring, for the multi-process tests of common/transport/frame_ring.
//
//   stickies-ring-writer NAME SLOTS SLOT_BYTES COUNT SEQ_BASE [--crash-mid-write]
//
// Writes COUNT frames (seq = SEQ_BASE + k, every byte i = pattern(seq, i), see
// ringPattern in tests/common/transport/test_frame_ring.cpp) and prints one line per frame:
//   ref <slot> <generation> <seq>
// then "next <index>". With --crash-mid-write it then begins one more frame,
// fills half of it and exits with status 3 without committing (a writer that
// dies mid-frame). Errors: message on stderr, status 1.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <unistd.h>

#include "transport/frame_ring.h"

namespace {
uint8_t ringPattern(int64_t seq, size_t i) { return static_cast<uint8_t>(seq * 131 + static_cast<int64_t>(i * 7 + (i >> 9))); }
}  // namespace

int main(int argc, char** argv) {
  using namespace stickies::transport;
  if (argc < 6) {
    std::fprintf(stderr, "usage: %s NAME SLOTS SLOT_BYTES COUNT SEQ_BASE [--crash-mid-write]\n", argv[0]);
    return 1;
  }
  try {
    const std::string name = argv[1];
    const int slots = std::atoi(argv[2]);
    const size_t slot_bytes = std::strtoull(argv[3], nullptr, 10);
    const long count = std::atol(argv[4]);
    const int64_t seq_base = std::atoll(argv[5]);
    const bool crash = argc > 6 && std::strcmp(argv[6], "--crash-mid-write") == 0;

    FrameRingWriter w = FrameRingWriter::create(name, slots, slot_bytes);
    std::vector<uint8_t> frame(slot_bytes);
    for (long k = 0; k < count; ++k) {
      FrameInfo info;
      info.seq = seq_base + k;
      info.width = static_cast<int32_t>(slot_bytes);
      info.height = 1;
      info.stride = static_cast<int32_t>(slot_bytes);
      info.bytes = static_cast<uint32_t>(slot_bytes);
      for (size_t i = 0; i < slot_bytes; ++i) frame[i] = ringPattern(info.seq, i);
      const SlotRef r = w.write(info, frame.data());
      std::printf("ref %d %lld %lld\n", r.slot, static_cast<long long>(r.generation), static_cast<long long>(info.seq));
    }
    std::printf("next %lld\n", static_cast<long long>(w.nextIndex()));
    std::fflush(stdout);
    if (crash) {
      FrameInfo info;
      info.seq = seq_base + count;
      info.bytes = static_cast<uint32_t>(slot_bytes);
      uint8_t* p = w.begin(info);
      for (size_t i = 0; i < slot_bytes / 2; ++i) p[i] = ringPattern(info.seq, i);
      _exit(3);  // no commit, no destructor: the slot stays odd
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stickies-ring-writer: %s\n", e.what());
    return 1;
  }
  return 0;
}
