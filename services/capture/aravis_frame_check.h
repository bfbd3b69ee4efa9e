#pragma once
// Whether a buffer the camera delivered can be used as a frame of the loop:
// Mono8, the configured size, and enough bytes for every row at its stride.
// Pure (no Aravis types) so that tests/fuzz feeds it any size, padding and
// format; aravis_camera.cpp calls it for every complete buffer.
#include <cstddef>
#include <cstdint>

namespace stickies::capture {

struct BufferFacts {
  uint32_t pixel_format = 0;  ///< ArvPixelFormat of the buffer
  int width = 0, height = 0;  ///< image size in the buffer
  int pad_x = 0, pad_y = 0;   ///< bytes after each row / after the image
  bool has_data = false;      ///< the image data pointer is not null
  size_t size = 0;            ///< bytes of image data
};

struct BufferCheck {
  bool ok = false;
  int stride = 0;  ///< bytes from one row to the next, when ok
};

/// ok when the format is `want_format`, the size is want_width x
/// want_height (both > 0), the padding is not negative and
/// stride * (height - 1) + width <= size, all without overflow.
BufferCheck checkMono8Buffer(const BufferFacts& b, uint32_t want_format, int want_width, int want_height);

}  // namespace stickies::capture
