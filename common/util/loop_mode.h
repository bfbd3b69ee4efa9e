#pragma once
// Lock-step or real time: decided once per config, the same way in every
// process (rig_sim, the trackers, the controller, the projector).
//
//   rig.clock set        lockstep | realtime (anything else: ConfigError
//                        naming the file and the key)
//   no rig section and capture.backend is not sim (a real camera)
//                        realtime: nothing simulated paces the loop
//                        (configs/hardware/*.yaml)
//   otherwise            lockstep: the simulator's default
//
// The last rule matters on hardware: a projector that took such a config
// for lock-step turned its watchdog off, and a dead peer then left the last
// picture up for good.
#include <cstdint>

#include "util/config.h"

namespace stickies {

enum class LoopMode : uint8_t { kLockstep, kRealtime };

LoopMode parseLoopMode(const Config& root);
const char* toString(LoopMode m);

}  // namespace stickies
