#pragma once
// What /proc says about a supervised process, for the hang rules
// (progress_watch.h, liveness.h).
//
// The state that matters is the whole process's, not its main thread's: a
// service's main thread sleeps in poll while LCM's receive thread reads the
// socket, so on a busy machine the main thread can be asleep with no CPU
// used while the receive thread waits for a CPU with the input in hand.
// Reading the main thread alone called such a starved service hung. So:
//   stopped  the main thread is stopped (SIGSTOP stops every thread);
//   running  any thread runs or waits for a CPU (R);
//   sleeping otherwise;
// and the CPU time is the main thread's, which handles every message: a
// main thread stuck on a lock uses none while its receive thread still
// reads, and that stays a hang.
#include <sys/types.h>

#include <string>

#include "supervision/progress_watch.h"

namespace stickies::supervision {

/// One /proc/.../stat line: the state letter (0 when the file is gone or
/// unreadable) and utime + stime in clock ticks (-1 when unknown).
struct ProcStat {
  char state = 0;
  long long cpu_ticks = -1;
};
/// Parses a stat file (`/proc/PID/stat` or `/proc/PID/task/TID/stat`).
ProcStat readProcStat(const std::string& stat_path);
/// `/proc/PID/stat`: the main thread's state, the whole process's CPU ticks.
ProcStat readProcStat(pid_t pid);

/// The process's state by the rule above and its main thread's time on a
/// CPU in ns (/proc/PID/schedstat). `proc_root` is "/proc" but for tests.
ProcSample sampleProcess(pid_t pid, const std::string& proc_root = "/proc");

}  // namespace stickies::supervision
