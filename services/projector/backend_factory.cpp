// projector.backend -> the backend that drives the device.
#include "projector_backend.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace stickies::projector {

std::unique_ptr<ProjectorBackend> makeProjectorBackend(const Config& p, support::LcmEndpoint& lcm, const Channels& ch) {
  const std::string backend = p.get<std::string>("backend", "sim");
  if (backend == "sim") return makeSimProjector(p, lcm, ch);
  if (backend == "usb") return makeUsbProjector(p);
#if STICKIES_PROJECTOR_WINDOW
  if (backend == "window") return makeWindowProjector(p, lcm, ch);
#else
  if (backend == "window")  // main() execs stickies-projector-window before any backend is made
    throw std::logic_error("projector.backend: window reached the factory of stickies-projector");
#endif
  throw ConfigError(p.where("backend") + ": unknown projector backend '" + backend + "' (expected: sim, usb, window)");
}

bool needsWindowBinary(const Config& projector_section) {
#if STICKIES_PROJECTOR_WINDOW
  (void)projector_section;
  return false;
#else
  return projector_section.get<std::string>("backend", "sim") == "window";
#endif
}

void execWindowProjector(char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("projector.backend: window: cannot find this binary's folder: " + ec.message());
  const std::string path = (self.parent_path() / "stickies-projector-window").string();
  if (::access(path.c_str(), X_OK) != 0)
    throw std::runtime_error("projector.backend: window needs " + path + " (built beside stickies-projector): " +
                             std::strerror(errno));
  ::execv(path.c_str(), argv);
  throw std::runtime_error("projector.backend: window: exec " + path + ": " + std::strerror(errno));
}

}  // namespace stickies::projector
