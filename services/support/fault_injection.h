#pragma once
// Fault injection for the soak (scripts/soak, docs/reliability.md): a
// service can drop or delay the messages it receives, or stop receiving
// altogether (a camera that disappears), while a signal says so. Off unless
// the config has faults.enabled: true; when off, every received message
// pays one relaxed atomic load (LcmEndpoint's dispatch) and nothing else.
//
//   faults:
//     enabled: false       # install the signal handlers below
//     drop_fraction: 0.2   # SIGRTMIN+1: drop this fraction of received messages
//     delay_fraction: 0.2  # SIGRTMIN+2: delay this fraction ...
//     delay_ms: 20         #   ... by sleeping this long in the handler (a slow consumer)
//     seed: 1              # the random draws (xor the pid)
//   SIGRTMIN+3: drop everything received (the source is gone); SIGRTMIN+4: back to normal.
//
// Signals, not config, switch the faults on and off: scripts/soak chooses
// the moments and the victims from its seeded schedule while the loop runs.
#include <atomic>
#include <cstdint>
#include <string>

#include "util/config.h"

namespace stickies::support::faults {

enum Mode : int { kOff = 0, kDrop = 1, kDelay = 2, kGone = 3 };

extern std::atomic<int> g_mode;

/// Reads faults.* (ConfigError naming the key on a bad value) and, when
/// enabled, installs the SIGRTMIN+1..4 handlers.
void configure(const Config& root);

/// Any fault active now (cheap: called for every received message).
inline bool active() { return g_mode.load(std::memory_order_relaxed) != kOff; }

/// For one received message while active(): true = drop it; may sleep (delay).
bool intercept();

/// Messages dropped / delayed so far in this process.
uint64_t dropped();
uint64_t delayed();

}  // namespace stickies::support::faults
