#pragma once
// Heartbeat liveness of one supervised child (docs/loop.md, "Supervision").
// No rule applies during `startup_grace_s` after a start, nor when
// `liveness_timeout_s` (lt) is 0. After that the child is hung when
//  (a) no heartbeat came for 3 x lt (a busy loop outside its event loop),
//      or for lt while it is stopped (SIGSTOP) or used no CPU for lt; a
//      single heartbeat can be lost (UDP, a socket buffer full of frames),
//      so silence alone for lt is not enough; or
//  (b) heartbeats come but its progress counter has stayed flat for 2 x lt
//      since its upstream (the previous service, RUNNING) moved after the
//      child's own last move: its input moves, it does not (2 x: heartbeats
//      report progress only once per period).
// Before its first heartbeat the silence counts from the end of the grace.
// Time is seconds on any monotonic clock, given by the caller.
#include <cstdint>
#include <string>

namespace stickies::supervision {

class Liveness {
 public:
  /// How often the caller should sample the child's CPU time (/proc).
  static constexpr double kCpuSamplePeriodS = 0.05;

  Liveness(double startup_grace_s, double liveness_timeout_s) : grace_s_(startup_grace_s), lt_s_(liveness_timeout_s) {}

  /// A (re)start at `now`: nothing heard yet.
  void start(double now);
  /// A heartbeat of the current process. True when its progress moved
  /// after it had already been heard: the caller tells the next child
  /// (onUpstreamMoved) that its input moved.
  bool onHeartbeat(double now, int64_t progress);
  /// The previous child's progress moved (rule b); the first time since
  /// this child's own last move counts.
  void onUpstreamMoved(double now);
  bool cpuSampleDue(double now) const { return now - cpu_sampled_ >= kCpuSamplePeriodS; }
  /// CPU time in clock ticks (-1 unknown) and whether it is stopped ('T').
  void onCpuSample(double now, long long cpu_ticks, bool stopped);

  /// "" when alive, else why it is hung. `upstream_running`: the previous
  /// child is RUNNING (rule b applies only then), named `upstream`.
  std::string hung(double now, bool upstream_running, const std::string& upstream) const;

  bool heard() const { return heard_; }
  int64_t progress() const { return progress_; }
  double startedAt() const { return started_; }

 private:
  double grace_s_, lt_s_;
  double started_ = 0;
  bool heard_ = false;
  double last_hb_ = 0, progress_changed_ = 0;
  int64_t progress_ = 0;
  long long cpu_ticks_ = -1;
  bool cpu_stopped_ = false;
  double cpu_changed_ = 0, cpu_sampled_ = 0;
  bool upstream_moved_ = false;
  double upstream_moved_at_ = 0;
};

}  // namespace stickies::supervision
