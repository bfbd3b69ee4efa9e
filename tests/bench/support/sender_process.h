#pragma once
// The two-process scaffolding of the transport benchmarks (bench_transport,
// bench_fanout): the benchmark binary runs itself again as the sender
// (`self --child ARGS...`, fork + exec, so that the sender has LCM state of
// its own), and the receiver loops until it has what it waits for, or the
// sender has exited and nothing came for 1 s. Exits 2 when the process
// cannot be started (a benchmark has no use for a partial run).
#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace stickies::bench {

/// CLOCK_MONOTONIC, ns: the timestamps the senders put in their messages.
int64_t monoNs();

class SenderProcess {
 public:
  /// Starts `self --child args...`. `child_closes` (>= 0): a descriptor the
  /// child closes first (the receiver's end of a socketpair).
  SenderProcess(const char* self, const std::vector<std::string>& args, int child_closes = -1);
  ~SenderProcess();
  SenderProcess(const SenderProcess&) = delete;
  SenderProcess& operator=(const SenderProcess&) = delete;

  /// True once the sender has exited (reaped here); `ok()` then says whether it exited 0.
  bool exited();
  bool ok() const { return ok_; }
  /// Waits for the sender to exit.
  void wait();

 private:
  pid_t pid_ = -1;
  bool exited_ = false, ok_ = false;
};

/// Calls `receive(100)` (wait up to 100 ms, return the messages handled)
/// until `done()`, or until the sender has exited and 1 s passed without a
/// message. The sender may still run (wait() for it).
void receiveUntil(SenderProcess& sender, const std::function<int(int timeout_ms)>& receive,
                  const std::function<bool()>& done);

}  // namespace stickies::bench
