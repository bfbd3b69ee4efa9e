#include "hang_watch.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

namespace stickies::supervisor {

ProcStat readProcStat(pid_t pid) {
  ProcStat r;
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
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

supervision::ProcSample sampleProcess(pid_t pid) {
  using State = supervision::ProcSample::State;
  supervision::ProcSample s;
  switch (readProcStat(pid).state) {
    case 'T': case 't': s.state = State::kStopped; break;
    case 'S': case 'D': case 'I': s.state = State::kSleeping; break;
    case 0: case 'Z': case 'X': return s;  // gone
    default: s.state = State::kRunning; break;  // R, W, P: running or waiting for a CPU
  }
  // schedstat: ns on a CPU, ns waiting for one, time slices (the main thread).
  std::ifstream ss("/proc/" + std::to_string(pid) + "/schedstat");
  long long on_cpu = -1;
  if (ss >> on_cpu) s.cpu_ns = on_cpu;
  return s;
}

HangWatch::HangWatch(const HangWatchSettings& settings, const std::vector<std::string>& services,
                     support::LcmEndpoint& lcm, const Channels& ch)
    : watch_(settings.watch) {
  const struct {
    const char* name;
    const std::string& in;
    const std::string& out;
  } stages[] = {{"capture", ch.sim_camera, ch.frame},
                {"surface_tracker", ch.frame, ch.surface},
                {"fiducial_tracker", ch.surface, ch.fiducial},
                {"controller", ch.fiducial, ch.projector_cmd},
                {"projector", ch.projector_cmd, ch.projector_state}};
  for (const auto& s : stages) {
    if (std::string(s.name) == "capture" && !settings.capture_reads_sim_camera) continue;
    if ((&s.in == &ch.frame || &s.out == &ch.frame) && !settings.frames_on_control) continue;
    bool present = false;
    for (const std::string& n : services) present = present || n == s.name;
    if (!present) continue;
    const size_t i = watch_.addStage(s.name);
    stage_[s.name] = i;
    roles_[s.in].push_back({i, true});
    roles_[s.out].push_back({i, false});
  }
  for (auto& kv : roles_) {
    const std::vector<Role>* roles = &kv.second;  // map nodes do not move
    lcm.subscribeBytes(kv.first, [this, roles](const uint8_t*, size_t, int64_t) {
      const double t = now();
      for (const Role& r : *roles) r.input ? watch_.onInput(r.stage, t) : watch_.onOutput(r.stage, t);
    });
  }
}

double HangWatch::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void HangWatch::reset(const std::string& service) {
  const auto it = stage_.find(service);
  if (it != stage_.end()) watch_.reset(it->second);
}

std::string HangWatch::check(const std::string& service, pid_t pid) {
  const auto it = stage_.find(service);
  if (it == stage_.end()) return "";
  const double t = now();
  if (!watch_.needsSample(it->second, t)) return "";
  return watch_.onSample(it->second, t, sampleProcess(pid));
}

}  // namespace stickies::supervisor
