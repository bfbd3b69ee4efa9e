// Camera buffers of the wrong size or format (services/capture/
// aravis_frame_check.h, called by the Aravis backend for every complete
// buffer): any pixel format, size, padding and byte count. Invariant: an
// accepted buffer is Mono8 of the configured size, and every row the
// capture service copies (stride * y + width bytes) lies inside the buffer.
#include "aravis_frame_check.h"
#include "fuzz_support.h"

namespace {
constexpr uint32_t kMono8 = 0x01080001;  // ARV_PIXEL_FORMAT_MONO_8
constexpr uint32_t kFormats[] = {kMono8, 0x01100003 /* Mono12 */, 0x02180014 /* RGB8 */, 0x01080008 /* BayerRG8 */};
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stickies::capture;
  if (size < 2) return 0;
  auto word = [&](size_t i) {
    uint32_t v = 0;
    for (size_t k = 0; k < 4; ++k) v = (v << 8) | (i * 4 + k < size ? data[i * 4 + k] : 0);
    return v;
  };
  auto pick = [&](uint32_t w) -> int {
    switch (w & 7) {  // mostly near the configured size, sometimes extreme
      case 0: return 640;
      case 1: return 480;
      case 2: return 0;
      case 3: return -1;
      case 4: return static_cast<int>(w);  // any int
      case 5: return INT32_MAX;
      default: return static_cast<int>((w >> 3) % 2048) - 16;
    }
  };
  BufferFacts b;
  b.pixel_format = (word(0) & 0x80000000u) ? word(0) : kFormats[word(0) % 4];
  b.width = pick(word(1));
  b.height = pick(word(2));
  b.pad_x = (word(3) & 1) ? pick(word(3) >> 1) : 0;
  b.pad_y = (word(4) & 1) ? pick(word(4) >> 1) : 0;
  b.has_data = (word(5) & 3) != 0;
  const uint32_t sz = word(6);
  b.size = (sz & 1) ? size_t{sz >> 1} * 64 : size_t{sz} << (sz % 40);
  const int want_w = (word(7) & 1) ? 640 : pick(word(7) >> 1), want_h = (word(8) & 1) ? 480 : pick(word(8) >> 1);
  const BufferCheck r = checkMono8Buffer(b, kMono8, want_w, want_h);
  if (!r.ok) return 0;
  FUZZ_CHECK(b.pixel_format == kMono8 && b.has_data);
  FUZZ_CHECK(b.width == want_w && b.height == want_h && b.width > 0 && b.height > 0);
  FUZZ_CHECK(r.stride >= b.width);
  // The last row the service copies ends inside the buffer (in 128 bits: no wrap).
  const unsigned __int128 end = static_cast<unsigned __int128>(r.stride) * static_cast<unsigned>(b.height - 1) +
                                static_cast<unsigned>(b.width);
  FUZZ_CHECK(end <= b.size);
  return 0;
}

std::vector<std::string> stickies::fuzz::seeds() {
  // word 0 format (index 0 = Mono8), 1 width (640), 2 height (480), 3/4 no padding,
  // 5 data, 6 size (640*480/64 *2 + 1), 7/8 configured 640x480.
  auto w = [](uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                       static_cast<char>(v)};
  };
  const std::string ok = w(0) + w(0) + w(1) + w(0) + w(0) + w(1) + w((640 * 480 / 64) * 2 + 1) + w(1) + w(1);
  const std::string padded = w(0) + w(0) + w(1) + w((8 << 3 | 6) << 1 | 1) + w(0) + w(1) + w(0xffff) + w(1) + w(1);
  const std::string rgb = w(2) + ok.substr(4);
  return {ok, padded, rgb};
}
