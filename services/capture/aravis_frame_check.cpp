#include "aravis_frame_check.h"

namespace stickies::capture {

BufferCheck checkMono8Buffer(const BufferFacts& b, uint32_t want_format, int want_width, int want_height) {
  BufferCheck r;
  if (b.pixel_format != want_format || !b.has_data) return r;
  if (want_width <= 0 || want_height <= 0 || b.width != want_width || b.height != want_height) return r;
  if (b.pad_x < 0 || b.pad_y < 0) return r;
  // In 64 bits: width + pad_x can exceed int, and the product size_t.
  const int64_t stride = static_cast<int64_t>(b.width) + b.pad_x;
  if (stride > INT32_MAX) return r;
  const unsigned __int128 need =
      static_cast<unsigned __int128>(stride) * static_cast<uint64_t>(b.height - 1) + static_cast<uint64_t>(b.width);
  if (need > b.size) return r;
  r.ok = true;
  r.stride = static_cast<int>(stride);
  return r;
}

}  // namespace stickies::capture
