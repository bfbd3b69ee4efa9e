#include "util/alloc_counter.h"

#include <atomic>
#include <cerrno>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define STICKIES_ALLOC_COUNTER_OFF 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define STICKIES_ALLOC_COUNTER_OFF 1
#endif
#endif
#if !defined(__GLIBC__)
#define STICKIES_ALLOC_COUNTER_OFF 1
#endif

#ifndef STICKIES_ALLOC_COUNTER_OFF
namespace {
// Zero-initialised before any constructor runs (constant initialisation), so
// allocations made by other static constructors are counted too.
std::atomic<int64_t> g_allocations{0};
inline void count() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace

extern "C" {
void* __libc_malloc(size_t n);
void* __libc_calloc(size_t count, size_t n);
void* __libc_realloc(void* p, size_t n);
void* __libc_memalign(size_t alignment, size_t n);
void* __libc_valloc(size_t n);
void* __libc_pvalloc(size_t n);
void __libc_free(void* p);

void* malloc(size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(size_t count_, size_t n) {
  count();
  return __libc_calloc(count_, n);
}
void* realloc(void* p, size_t n) {
  // realloc(p, 0) frees; realloc(nullptr, n) allocates. A realloc that
  // grows in place still counts: it is a call into the allocator.
  if (n != 0) count();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
void* memalign(size_t alignment, size_t n) {
  count();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(size_t alignment, size_t n) {
  count();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, size_t alignment, size_t n) {
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  count();
  void* p = __libc_memalign(alignment, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
void* valloc(size_t n) {
  count();
  return __libc_valloc(n);
}
void* pvalloc(size_t n) {
  count();
  return __libc_pvalloc(n);
}
}  // extern "C"
#endif

namespace stickies {

#ifndef STICKIES_ALLOC_COUNTER_OFF
int64_t heapAllocations() { return g_allocations.load(std::memory_order_relaxed); }
bool heapAllocationsCounted() { return true; }
#else
int64_t heapAllocations() { return -1; }
bool heapAllocationsCounted() { return false; }
#endif

}  // namespace stickies
