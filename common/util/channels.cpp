#include "util/channels.h"

#include <map>

namespace stickies {

const std::vector<std::pair<const char*, std::string Channels::*>>& Channels::table() {
  static const std::vector<std::pair<const char*, std::string Channels::*>> t = {
      {"frame", &Channels::frame},
      {"surface", &Channels::surface},
      {"fiducial", &Channels::fiducial},
      {"templates", &Channels::templates},
      {"projector_cmd", &Channels::projector_cmd},
      {"sim_projector", &Channels::sim_projector},
      {"sim_projector_status", &Channels::sim_projector_status},
      {"projector_state", &Channels::projector_state},
      {"truth", &Channels::truth},
      {"heartbeat", &Channels::heartbeat},
      {"tracking_status", &Channels::tracking_status},
      {"mode", &Channels::mode},
      {"run", &Channels::run},
      {"observer", &Channels::observer},
      {"frame_record", &Channels::frame_record},
      {"sim_camera", &Channels::sim_camera},
      {"supervisor", &Channels::supervisor},
      {"mode_request", &Channels::mode_request},
      {"supervisor_request", &Channels::supervisor_request},
      {"clock_sync", &Channels::clock_sync},
      {"clock_offset", &Channels::clock_offset},
  };
  return t;
}

Channels parseChannels(const Config& root) {
  Channels ch;
  const Config lcm = root.sectionOr("lcm");
  const Config sec = lcm.sectionOr("channels");
  std::string known;
  for (const auto& [key, member] : Channels::table()) known += (known.empty() ? "" : ", ") + std::string(key);
  for (const std::string& key : sec.keys()) {
    bool found = false;
    for (const auto& [name, member] : Channels::table()) {
      if (key != name) continue;
      const std::string v = sec.get<std::string>(key);
      if (v.empty()) throw ConfigError(sec.where(key) + ": empty channel name");
      ch.*member = v;
      found = true;
    }
    if (!found) throw ConfigError(sec.where(key) + ": unknown channel (known: " + known + ")");
  }
  std::map<std::string, const char*> seen;
  for (const auto& [key, member] : Channels::table()) {
    const auto [it, inserted] = seen.emplace(ch.*member, key);
    if (!inserted)
      throw ConfigError(sec.where(key) + ": '" + ch.*member + "' is also lcm.channels." + it->second);
  }
  return ch;
}

}  // namespace stickies
