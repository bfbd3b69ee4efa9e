#pragma once
// A service started as a warm spare (`--standby`, by the supervisor's
// supervisor.standby) has exec'd, loaded its shared libraries and its
// config, and built what its constructors build (scratch, OpenCV's thread
// pool, its LCM endpoints without a subscription); at its first use of LCM
// (LcmEndpoint::holdUntilPromoted) it waits here, blocked in sigwaitinfo: no
// CPU, no message is sent to it, and it cannot publish. The supervisor
// promotes it with SIGUSR1 when the active process of the service has gone
// (docs/supervision.md, "Warm standby"); the service's body then runs as in
// a fresh start, under the same name, and gets the resume state when its
// first heartbeat is heard.
//
// Precondition: SIGUSR1, SIGTERM and SIGINT are blocked from before exec
// (the supervisor's ChildProcess does that for spares). So a promotion sent
// while the spare is still loading stays pending instead of killing it with
// the default action, and the threads the spare starts before it waits
// (OpenCV's, spdlog's) never take a stop meant for the waiting thread; the
// wait returns at once on a signal already pending.
#include <string>

namespace stickies::support {

/// Blocks until SIGUSR1 (true: promoted) or SIGTERM / SIGINT (false: the
/// spare was stopped before promotion, the caller exits 0). Afterwards
/// SIGTERM / SIGINT are unblocked in the calling thread and go to their
/// handlers again, and SIGUSR1 is ignored.
bool awaitPromotion(const std::string& name);

}  // namespace stickies::support
