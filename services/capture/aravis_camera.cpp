// Placeholder until the backend lands (issue 6): selecting it is a clear
// config error, not a silent fallback.
#include "camera_backend.h"

namespace stickies::capture {

std::unique_ptr<CameraBackend> makeAravisCamera(const Config& c, svc::LcmEndpoint&, const Channels&) {
  throw ConfigError(c.where("backend") + ": the aravis backend is not built yet");
}

}  // namespace stickies::capture
