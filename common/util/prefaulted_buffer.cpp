#include "util/prefaulted_buffer.h"

#include <sys/mman.h>

#include <cstdlib>
#include <cstring>
#include <new>

namespace stickies {

namespace {
constexpr size_t kHugePage = size_t{2} << 20;
}

void PrefaultedBuffer::Free::operator()(uint8_t* p) const { std::free(p); }

PrefaultedBuffer::PrefaultedBuffer(size_t bytes) : size_(bytes) {
  if (bytes == 0) return;
  const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;  // aligned_alloc: a multiple of the alignment
  auto* p = static_cast<uint8_t*>(std::aligned_alloc(kHugePage, rounded));
  if (!p) throw std::bad_alloc();
  data_.reset(p);
  (void)madvise(p, rounded, MADV_HUGEPAGE);  // a hint: without it, 4 KB pages
  std::memset(p, 0, bytes);
}

}  // namespace stickies
