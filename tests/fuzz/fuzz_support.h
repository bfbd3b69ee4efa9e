#pragma once
// What every fuzz target shares (docs/fuzzing.md). A target is one file
// that defines
//   extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
//   std::vector<std::string> stickies::fuzz::seeds();   // its seed corpus
// and is linked either with libFuzzer (scripts/fuzz: clang, ASan, UBSan)
// or with standalone_driver.cpp (the default g++ build: seeds, then seeded
// mutations, as the ctest label "fuzz").
//
// A target fails by crashing, by letting an exception escape, or by
// FUZZ_CHECK: an invariant of the code under test that must hold for every
// input (for example "a command the projector accepts has finite corners").
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#define FUZZ_CHECK(cond)                                                                          \
  do {                                                                                            \
    if (!(cond)) {                                                                                \
      std::fprintf(stderr, "fuzz invariant broken at %s:%d: %s\n", __FILE__, __LINE__, #cond);  \
      std::abort();                                                                               \
    }                                                                                             \
  } while (0)

namespace stickies::fuzz {

/// The seed corpus of the target (defined by each target).
std::vector<std::string> seeds();

/// Warnings about bad input are the expected outcome: keep them off the
/// terminal (millions of inputs). Cheap after the first call.
inline void quietLogs() {
  static const bool once = [] {
    spdlog::set_level(spdlog::level::off);
    return true;
  }();
  (void)once;
}

/// The bytes encode() writes. (Usually getEncodedSize() of them; fewer for
/// a string with a NUL inside, which lcm-gen sizes by size() but writes up
/// to the NUL.)
template <typename Msg>
std::string encoded(const Msg& m) {
  std::string s(static_cast<size_t>(m.getEncodedSize()), '\0');
  const int n = m.encode(s.data(), 0, static_cast<int>(s.size()));
  s.resize(n < 0 ? 0 : static_cast<size_t>(n));
  return s;
}

/// `first`, then `rest` (not operator+: GCC 12 warns -Wrestrict on it, PR 105329).
inline std::string prefixed(char first, const std::string& rest) {
  std::string s(1 + rest.size(), first);
  if (!rest.empty()) std::memcpy(s.data() + 1, rest.data(), rest.size());
  return s;
}

/// LCM bytes for a fuzz input: inputs whose first byte is odd get the
/// message's fingerprint in front of the rest, so that the mutations reach
/// the fields instead of failing the fingerprint check every time; even
/// ones are decoded as they are (a wrong fingerprint must be refused).
/// The seeds of a message target are written in the odd form.
template <typename Msg>
std::string lcmBytes(const uint8_t* data, size_t size) {
  if (size == 0) return {};
  if ((data[0] & 1) == 0) return std::string(reinterpret_cast<const char*>(data + 1), size - 1);
  const auto hash = static_cast<uint64_t>(Msg::getHash());
  std::string s(8 + (size - 1), '\0');
  for (int i = 0; i < 8; ++i) s[static_cast<size_t>(i)] = static_cast<char>((hash >> (56 - 8 * i)) & 0xff);
  if (size > 1) std::memcpy(s.data() + 8, data + 1, size - 1);
  return s;
}

/// The seed form of a message (see lcmBytes): 0x01, then the message
/// without its 8-byte fingerprint.
template <typename Msg>
std::string lcmSeed(const Msg& m) {
  return prefixed('\x01', encoded(m).substr(8));
}

}  // namespace stickies::fuzz
