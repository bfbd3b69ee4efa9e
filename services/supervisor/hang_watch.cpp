#include "hang_watch.h"

#include <chrono>

namespace stickies::supervisor {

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
