// Placeholder until the backend lands (issue 6): selecting it is a clear
// config error, not a silent fallback.
#include "projector_backend.h"

namespace stickies::projector {

std::unique_ptr<ProjectorBackend> makeWindowProjector(const Config& p) {
  throw ConfigError(p.where("backend") + ": the window backend is not built yet");
}

}  // namespace stickies::projector
