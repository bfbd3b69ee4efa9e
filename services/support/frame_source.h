#pragma once
// Where STICKIES_FRAME travels. transport.mode shm (one host): on the
// control URL, pixels in the ring. inline (trackers on another host): on the
// bulk URL with the pixels, so that the control subscribers (controller,
// projector, supervisors, on both hosts) never receive them.
#include "support/lcm_node.h"
#include "util/config.h"

namespace stickies::support {

/// The local bus of the bulk URL's endpoints (capture and the trackers):
/// off. Frames are large, and a message that comes by both paths is
/// recognised by hashing all of its bytes (transport::DuplicateFilter): for a
/// whole 640 x 480 frame that is ~0.4 ms of CPU per copy in every receiver,
/// the most expensive thing the trackers did while initialising in real
/// time. A frame too large for a full bus socket also came by LCM alone,
/// behind later ones: out of order. LCM alone delivers the frames in order.
inline constexpr const char* kFramesLocalBus = "off";

/// transport.mode: "shm" (default) or "inline"; ConfigError naming the key otherwise.
std::string frameTransport(const Config& root);
/// True when STICKIES_FRAME is on the bulk URL (transport.mode: inline).
inline bool framesOnBulk(const Config& root) { return frameTransport(root) == "inline"; }
/// transport.newest_frame_only (inline only; default: true in real time,
/// false in lock-step, where every frame is answered in order): a tracker
/// takes only the newest frames of each drain of the bulk URL (those within
/// newestFrameKeepUs of the newest) and answers the older ones as dropped
/// (support/latest_frame.h).
bool newestFrameOnly(const Config& root);
/// transport.newest_frame_keep_ms (default 20, >= 0; ConfigError naming the
/// key otherwise), in us: with newest_frame_only, the frames exposed this
/// long before the newest are still handled, in order (support/latest_frame.h).
int64_t newestFrameKeepUs(const Config& root);

/// Waits up to `timeout_ms` for a message on either endpoint and dispatches
/// everything waiting, `frames` first (a frame can then precede the answers
/// to it that came on `control`); returns the number of dispatch rounds, 0
/// on timeout.
int handleBoth(LcmEndpoint& frames, LcmEndpoint& control, int timeout_ms);

}  // namespace stickies::support
