// PrefaultedBuffer (common/util/prefaulted_buffer.h): zeroed, as large as
// asked, aligned for huge pages, and empty when asked for nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "util/prefaulted_buffer.h"

namespace stickies {
namespace {

TEST(PrefaultedBuffer, IsZeroedAndAlignedForHugePages) {
  const size_t bytes = 3 * 640 * 480 + 17;  // not a multiple of anything
  PrefaultedBuffer b(bytes);
  ASSERT_NE(b.data(), nullptr);
  EXPECT_EQ(b.size(), bytes);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(b.data()) % (size_t{2} << 20), 0u);
  EXPECT_TRUE(std::all_of(b.data(), b.data() + bytes, [](uint8_t v) { return v == 0; }));
  b.data()[bytes - 1] = 7;  // all of it is writable
  EXPECT_EQ(b.data()[bytes - 1], 7);
}

TEST(PrefaultedBuffer, NothingAskedIsNoMemory) {
  PrefaultedBuffer b(0);
  EXPECT_EQ(b.data(), nullptr);
  EXPECT_EQ(b.size(), 0u);
}

}  // namespace
}  // namespace stickies
