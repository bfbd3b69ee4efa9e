#include "support/frame_source.h"

#include <poll.h>

#include <cerrno>

#include "transport/local_bus.h"
#include "util/loop_mode.h"

namespace stickies::support {

std::string frameTransport(const Config& root) {
  const Config t = root.sectionOr("transport");
  const std::string mode = t.get<std::string>("mode", "shm");
  if (mode != "shm" && mode != "inline")
    throw ConfigError(t.where("mode") + ": expected shm or inline, got '" + mode + "'");
  return mode;
}

bool newestFrameOnly(const Config& root) {
  const bool realtime = parseLoopMode(root) != LoopMode::kLockstep;
  return framesOnBulk(root) && root.sectionOr("transport").get<bool>("newest_frame_only", realtime);
}

int64_t newestFrameKeepUs(const Config& root) {
  const Config t = root.sectionOr("transport");
  const double ms = t.get<double>("newest_frame_keep_ms", 20.0);
  if (!(ms >= 0.0 && ms <= 1000.0)) throw ConfigError(t.where("newest_frame_keep_ms") + ": must be in [0, 1000]");
  return static_cast<int64_t>(ms * 1000.0);
}

int handleBoth(LcmEndpoint& frames, LcmEndpoint& control, int timeout_ms) {
  int n = frames.drain();
  n += control.drain();
  if (n > 0) return n;
  pollfd fds[2 * LcmEndpoint::kMaxPollFds];
  int k = frames.pollFds(fds);
  k += control.pollFds(fds + k);
  const int r = ::poll(fds, static_cast<nfds_t>(k), timeout_ms < 0 ? -1 : timeout_ms);
  if (r <= 0) return 0;
  return frames.drain() + control.drain();
}

}  // namespace stickies::support
