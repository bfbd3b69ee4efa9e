#pragma once
// Which SCHED_FIFO priority a service asks for (the realtime: section).
//   realtime.priority   1-99: SCHED_FIFO for the service and every thread
//                       it makes later; 0 = normal scheduling
//   realtime.services   only these services (empty: all)
//   realtime.lockstep   also in lock-step (default false: there timing does
//                       not matter, and a loop running flat out at FIFO would
//                       starve the loggers and the supervisor, which are not)
// Pure: the caller applies it (support/service_main.cpp) and warns when the
// system refuses (no root / RLIMIT_RTPRIO).
#include <string>

#include "util/config.h"

namespace stickies {

/// The priority `service` should run at under `root`; 0 = leave it alone.
/// Throws ConfigError (naming the key) for a priority outside 0..99.
int fifoPriority(const Config& root, const std::string& service);

}  // namespace stickies
