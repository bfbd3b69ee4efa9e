#pragma once
// Counts the process's heap allocations, so that "no allocation per frame"
// is a number every service reports (heartbeat_t.heap_allocs) rather than a
// hope.
//
// How: alloc_counter.cpp defines malloc, calloc, realloc, free, memalign,
// posix_memalign, aligned_alloc, valloc and pvalloc, each bumping one relaxed
// atomic and forwarding to glibc's own allocator (__libc_malloc, ...). A
// definition in the executable interposes for every shared library too
// (OpenCV, LCM, libstdc++'s operator new), so every allocation made through
// the allocator's public entry points is counted. Not counted: glibc's
// internal allocations that bypass the public symbols, and mmap.
//
// The object is linked into a program only when something calls
// heapAllocations() (it lives in a static library). Sanitizer builds keep
// their own allocator: there the counter is off and heapAllocations()
// returns -1.
#include <cstdint>

namespace stickies {

/// Heap allocations (malloc, calloc, realloc that allocates, the aligned
/// ones) since the process started; -1 when counting is off.
int64_t heapAllocations();

/// True when this build counts allocations.
bool heapAllocationsCounted();

}  // namespace stickies
