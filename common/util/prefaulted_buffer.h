#pragma once
// A zeroed block of memory whose pages are all written when it is made, so
// that no later write faults: for the buffers a real-time process fills at
// 400 Hz, made once at a moment when a few ms do not matter. The block is
// aligned to 2 MB and asks for transparent huge pages (madvise; ignored where
// the kernel does not offer them), so that it faults a few 2 MB pages rather
// than one 4 KB page at a time: on the VM these services were measured on,
// 9.8 MB of fresh 4 KB pages took 28 ms to write, with huge pages 4-5 ms
// (docs/multihost.md, "Start-up").
#include <cstddef>
#include <cstdint>
#include <memory>

namespace stickies {

class PrefaultedBuffer {
 public:
  /// `bytes` zeroed bytes (0: no memory); std::bad_alloc when there is none.
  explicit PrefaultedBuffer(size_t bytes);

  uint8_t* data() { return data_.get(); }
  const uint8_t* data() const { return data_.get(); }
  size_t size() const { return size_; }

 private:
  struct Free {
    void operator()(uint8_t* p) const;
  };
  std::unique_ptr<uint8_t, Free> data_;
  size_t size_ = 0;
};

}  // namespace stickies
