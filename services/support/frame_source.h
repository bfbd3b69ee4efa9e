#pragma once
// Where STICKIES_FRAME travels. transport.mode shm (one host): on the
// control URL, pixels in the ring. inline (trackers on another host): on the
// bulk URL with the pixels, so that the control subscribers (controller,
// projector, supervisors, on both hosts) never receive them.
#include "support/lcm_node.h"
#include "util/config.h"

namespace stickies::support {

/// transport.mode: "shm" (default) or "inline"; ConfigError naming the key otherwise.
std::string frameTransport(const Config& root);
/// True when STICKIES_FRAME is on the bulk URL (transport.mode: inline).
inline bool framesOnBulk(const Config& root) { return frameTransport(root) == "inline"; }

/// Waits up to `timeout_ms` for a message on either endpoint and dispatches
/// everything waiting, `frames` first (a frame can then precede the answers
/// to it that came on `control`); returns the number of dispatch rounds, 0
/// on timeout.
int handleBoth(LcmEndpoint& frames, LcmEndpoint& control, int timeout_ms);

}  // namespace stickies::support
