#include "clock_alignment.h"

#include <algorithm>

namespace stickies::analyze {

ClockAlignment alignClocks(RunRecords& r) {
  ClockAlignment a;
  const auto host_of = [&](const char* service) -> std::string {
    const auto it = r.service_hosts.find(service);
    return it == r.service_hosts.end() ? std::string() : it->second;
  };
  a.reference_host = host_of("capture");
  if (a.reference_host.empty()) return a;
  for (const auto& [service, host] : r.service_hosts) {
    if (host == a.reference_host || a.shift_us.count(host) ||
        std::find(a.unknown_hosts.begin(), a.unknown_hosts.end(), host) != a.unknown_hosts.end())
      continue;
    if (const auto it = r.clock_offsets.find({a.reference_host, host}); it != r.clock_offsets.end()) {
      a.shift_us[host] = -it->second.offset_us;  // host's clock minus the reference's, taken off
      a.error_bound_us[host] = it->second.error_bound_us;
    } else if (const auto back = r.clock_offsets.find({host, a.reference_host}); back != r.clock_offsets.end()) {
      a.shift_us[host] = back->second.offset_us;  // the reference's clock minus host's, added
      a.error_bound_us[host] = back->second.error_bound_us;
    } else {
      a.unknown_hosts.push_back(host);
    }
  }
  const auto shift_of = [&](const char* service) -> int64_t {
    const auto it = a.shift_us.find(host_of(service));
    return it == a.shift_us.end() ? 0 : it->second;
  };
  const int64_t surface = shift_of("surface_tracker"), fiducial = shift_of("fiducial_tracker"),
                controller = shift_of("controller"), projector = shift_of("projector");
  const auto move = [](int64_t& utime, int64_t by) {
    if (utime != 0) utime += by;  // 0 = not stamped
  };
  for (auto& [seq, f] : r.frames) {
    if (f.surface) move(f.surface->input_utime, surface), move(f.surface->publish_utime, surface);
    if (f.fiducial) move(f.fiducial->input_utime, fiducial), move(f.fiducial->publish_utime, fiducial);
    if (f.command) {
      move(f.command->input_utime, controller);
      move(f.command->publish_utime, controller);
      move(f.command->forward_utime, projector);
    }
    if (f.sim_forward) move(f.sim_forward->forward_utime, projector);
    if (f.state_forward) move(f.state_forward->forward_utime, projector);
  }
  return a;
}

}  // namespace stickies::analyze
