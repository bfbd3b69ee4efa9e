#pragma once
// One decoder per channel of the loop, chosen through a table keyed by the
// channel names of the run (Channels). A decoder turns the bytes of one
// message into records (records.h); it returns false when the message is
// malformed: it does not decode to exactly its size (wrong fingerprint,
// truncated, trailing bytes) or a number the report reads is not finite.
// A malformed message leaves the records untouched.
//
// run_t is not in the table: it is recognised by its fingerprint on any
// channel (it says what the other channels are called), and anything else
// on the run channel is malformed.
#include <cstdint>
#include <string>

#include "records.h"
#include "util/channels.h"

namespace stickies::analyze {

/// What a decoder may need besides the bytes.
struct DecodeContext {
  const std::string& channel;
  int64_t malformed_so_far = 0;  ///< on this channel, to keep warnings few
};

using Decoder = bool (*)(const uint8_t* data, int size, const DecodeContext& ctx, RunRecords& out);

/// The decoder of `channel` under the names `ch`: the first table entry
/// whose channel has that name; nullptr for a channel that is only counted.
Decoder decoderFor(const Channels& ch, const std::string& channel);

/// The fingerprint (first 8 bytes, big-endian) of an LCM message; 0 when shorter.
int64_t fingerprint(const uint8_t* data, int size);

}  // namespace stickies::analyze
