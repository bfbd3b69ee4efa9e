#include "support/fault_injection.h"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <thread>

namespace stickies::support::faults {

std::atomic<int> g_mode{kOff};

namespace {
double g_drop = 0.2, g_delay_fraction = 0.2, g_delay_ms = 20;
uint64_t g_state = 1;
uint64_t g_dropped = 0, g_delayed = 0;

extern "C" void onFaultSignal(int sig) {
  const int n = sig - SIGRTMIN;
  g_mode.store(n == 1 ? kDrop : n == 2 ? kDelay : n == 3 ? kGone : kOff, std::memory_order_relaxed);
}

double uniform() {  // xorshift64*: no allocation, deterministic per seed and pid
  g_state ^= g_state >> 12;
  g_state ^= g_state << 25;
  g_state ^= g_state >> 27;
  return static_cast<double>((g_state * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}
}  // namespace

void configure(const Config& root) {
  const Config f = root.sectionOr("faults");
  if (!f.get<bool>("enabled", false)) return;
  g_drop = f.get<double>("drop_fraction", g_drop);
  g_delay_fraction = f.get<double>("delay_fraction", g_delay_fraction);
  g_delay_ms = f.get<double>("delay_ms", g_delay_ms);
  if (!(g_drop >= 0 && g_drop <= 1)) throw ConfigError(f.where("drop_fraction") + ": must be in [0, 1]");
  if (!(g_delay_fraction >= 0 && g_delay_fraction <= 1))
    throw ConfigError(f.where("delay_fraction") + ": must be in [0, 1]");
  if (!(g_delay_ms >= 0 && g_delay_ms <= 10000)) throw ConfigError(f.where("delay_ms") + ": must be in [0, 10000]");
  g_state = static_cast<uint64_t>(f.get<int64_t>("seed", 1)) * 0x9E3779B97F4A7C15ULL ^
            static_cast<uint64_t>(getpid());
  if (g_state == 0) g_state = 1;
  for (int n = 1; n <= 4; ++n) {
    struct sigaction sa {};
    sa.sa_handler = onFaultSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGRTMIN + n, &sa, nullptr);
  }
}

bool intercept() {
  switch (g_mode.load(std::memory_order_relaxed)) {
    case kGone: ++g_dropped; return true;
    case kDrop:
      if (uniform() < g_drop) {
        ++g_dropped;
        return true;
      }
      return false;
    case kDelay:
      if (uniform() < g_delay_fraction) {
        ++g_delayed;
        std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int64_t>(g_delay_ms * 1000.0)));
      }
      return false;
    default: return false;
  }
}

uint64_t dropped() { return g_dropped; }
uint64_t delayed() { return g_delayed; }

}  // namespace stickies::support::faults
