#include "util/loop_mode.h"

namespace stickies {

LoopMode parseLoopMode(const Config& root) {
  // No rig section and a real camera: nothing simulated paces the loop.
  if (!root.has("rig") && root.sectionOr("capture").get<std::string>("backend", "sim") != "sim")
    return LoopMode::kRealtime;
  const Config rig = root.sectionOr("rig");
  const std::string clock = rig.get<std::string>("clock", "lockstep");
  if (clock == "lockstep") return LoopMode::kLockstep;
  if (clock == "realtime") return LoopMode::kRealtime;
  throw ConfigError(rig.where("clock") + ": expected lockstep or realtime, got '" + clock + "'");
}

const char* toString(LoopMode m) { return m == LoopMode::kLockstep ? "lockstep" : "realtime"; }

}  // namespace stickies
