// projector.backend -> the backend that drives the device.
#include "projector_backend.h"

namespace stickies::projector {

std::unique_ptr<ProjectorBackend> makeProjectorBackend(const Config& p, svc::LcmEndpoint& lcm, const Channels& ch) {
  const std::string backend = p.get<std::string>("backend", "sim");
  if (backend == "sim") return makeSimProjector(p, lcm, ch);
  if (backend == "usb") return makeUsbProjector(p);
  if (backend == "window") return makeWindowProjector(p, lcm, ch);
  throw ConfigError(p.where("backend") + ": unknown projector backend '" + backend + "' (expected: sim, usb, window)");
}

}  // namespace stickies::projector
