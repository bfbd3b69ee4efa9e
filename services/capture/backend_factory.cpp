// capture.backend -> the camera the frames come from.
#include "camera_backend.h"

namespace stickies::capture {

std::unique_ptr<CameraBackend> makeCameraBackend(const Config& c, support::LcmEndpoint& lcm, const Channels& ch) {
  const std::string backend = c.get<std::string>("backend", "sim");
  if (backend == "sim") return makeSimCamera(c, lcm, ch);
  if (backend == "aravis") return makeAravisCamera(c, lcm, ch);
  throw ConfigError(c.where("backend") + ": unknown camera backend '" + backend + "' (expected: sim, aravis)");
}

}  // namespace stickies::capture
