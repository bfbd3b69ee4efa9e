#pragma once
// Decoding an LCM message from bytes nobody checked (a datagram, a log
// event). The generated decoders themselves refuse bad string lengths and
// array counts (lcmtypes/harden_decode.cmake: lcm-gen's trusted them, and a
// single datagram could terminate a service or read past its end); this
// adds a size bound, so that no count * element size can overflow the
// decoder's int arithmetic, and turns any exception into a failed decode.
// Every decode of untrusted bytes goes through here (docs/fuzzing.md).
#include <cstddef>
#include <cstdint>
#include <exception>

namespace stickies::support {

/// Larger than any message of the loop (an inline 1280 x 1024 frame is 1.3 MB).
inline constexpr size_t kMaxMessageBytes = size_t{64} << 20;

/// msg.decode(data, 0, size), or -1 (and no exception) for bytes that are
/// not a message of this type.
template <typename Msg>
int decodeMessage(Msg& msg, const void* data, size_t size) {
  if (data == nullptr || size > kMaxMessageBytes) return -1;
  try {
    return msg.decode(data, 0, static_cast<int>(size));
  } catch (const std::exception&) {
    return -1;
  }
}

}  // namespace stickies::support
