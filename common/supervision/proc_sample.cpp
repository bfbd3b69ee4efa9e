#include "supervision/proc_sample.h"

#include <dirent.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

namespace stickies::supervision {

ProcStat readProcStat(const std::string& stat_path) {
  ProcStat r;
  std::ifstream in(stat_path);
  const std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t p = stat.rfind(')');  // the command name may hold spaces and parentheses
  if (p == std::string::npos || p + 2 >= stat.size()) return r;
  r.state = stat[p + 2];
  std::istringstream f(stat.substr(p + 2));
  std::string field;
  long long utime = 0, stime = 0;
  for (int k = 3; k <= 15 && f >> field; ++k) {  // field 3 = state, 14 = utime, 15 = stime
    if (k == 14) utime = std::atoll(field.c_str());
    if (k == 15) stime = std::atoll(field.c_str());
  }
  r.cpu_ticks = utime + stime;
  return r;
}

ProcStat readProcStat(pid_t pid) { return readProcStat("/proc/" + std::to_string(pid) + "/stat"); }

namespace {

bool runnable(char state) { return state == 'R' || state == 'W' || state == 'P'; }

/// True when a thread other than the main one runs or waits for a CPU.
bool anyOtherThreadRunnable(const std::string& dir, pid_t pid) {
  DIR* d = opendir((dir + "/task").c_str());
  if (d == nullptr) return false;
  bool found = false;
  while (const dirent* e = readdir(d)) {
    if (e->d_name[0] == '.' || std::atoll(e->d_name) == pid) continue;
    // A thread may exit between the listing and the read: its state is 0.
    if (runnable(readProcStat(dir + "/task/" + e->d_name + "/stat").state)) {
      found = true;
      break;
    }
  }
  closedir(d);
  return found;
}

}  // namespace

ProcSample sampleProcess(pid_t pid, const std::string& proc_root) {
  using State = ProcSample::State;
  const std::string dir = proc_root + "/" + std::to_string(pid);
  ProcSample s;
  switch (readProcStat(dir + "/stat").state) {
    case 'T': case 't': s.state = State::kStopped; break;
    case 'S': case 'D': case 'I':
      s.state = anyOtherThreadRunnable(dir, pid) ? State::kRunning : State::kSleeping;
      break;
    case 0: case 'Z': case 'X': return s;  // gone
    default: s.state = State::kRunning; break;  // R, W, P: running or waiting for a CPU
  }
  // schedstat: ns on a CPU, ns waiting for one, time slices (the main thread).
  std::ifstream ss(dir + "/schedstat");
  long long on_cpu = -1;
  if (ss >> on_cpu) s.cpu_ns = on_cpu;
  return s;
}

}  // namespace stickies::supervision
