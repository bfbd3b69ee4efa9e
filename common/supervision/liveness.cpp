#include "supervision/liveness.h"

#include <cstdio>

namespace stickies::supervision {

void Liveness::start(double now) {
  started_ = now;
  heard_ = false;
  upstream_moved_ = false;
  cpu_ticks_ = -1;
  cpu_stopped_ = false;
  cpu_changed_ = cpu_sampled_ = now;
  progress_ = 0;
}

bool Liveness::onHeartbeat(double now, int64_t progress) {
  bool moved = false;
  if (!heard_ || progress != progress_) {
    progress_changed_ = now;
    upstream_moved_ = false;
    moved = heard_;
  }
  heard_ = true;
  last_hb_ = now;
  progress_ = progress;
  return moved;
}

void Liveness::onUpstreamMoved(double now) {
  if (upstream_moved_) return;
  upstream_moved_ = true;
  upstream_moved_at_ = now;
}

void Liveness::onCpuSample(double now, long long cpu_ticks, bool stopped) {
  cpu_sampled_ = now;
  cpu_stopped_ = stopped;
  if (cpu_ticks != cpu_ticks_) {
    cpu_ticks_ = cpu_ticks;
    cpu_changed_ = now;
  }
}

std::string Liveness::hung(double now, bool upstream_running, const std::string& upstream) const {
  if (lt_s_ <= 0 || now - started_ < grace_s_) return "";
  const double quiet = heard_ ? now - last_hb_ : now - started_ - grace_s_;
  const bool idle_cpu = cpu_stopped_ || now - cpu_changed_ >= lt_s_;
  if (quiet >= 3 * lt_s_ || (quiet >= lt_s_ && idle_cpu)) {
    char b[96];
    std::snprintf(b, sizeof b, heard_ ? "hung: no heartbeat for %.2f s" : "hung: no heartbeat %.2f s after its grace",
                  quiet);
    return b;
  }
  if (heard_ && upstream_moved_ && upstream_running) {
    const double waited = now - upstream_moved_at_;
    if (waited >= 2 * lt_s_) {
      char b[160];
      std::snprintf(b, sizeof b, "hung: progress flat for %.2f s while %s progressed (for %.2f s)",
                    now - progress_changed_, upstream.c_str(), waited);
      return b;
    }
  }
  return "";
}

}  // namespace stickies::supervision
