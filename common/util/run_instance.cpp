#include "util/run_instance.h"

#include <stdexcept>

namespace stickies {

const std::vector<InstanceKey>& instanceKeys() {
  static const std::vector<InstanceKey> keys = {
      {"lcm.url", "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304", InstanceKey::Kind::LcmUrl, false},
      {"lcm.bulk_url", "udpm://239.255.76.67:7668?ttl=0&recv_buf_size=16777216", InstanceKey::Kind::LcmUrl, false},
      {"transport.ring", "/stickies_frames", InstanceKey::Kind::ShmName, false},
      {"rig.camera_ring", "/stickies_sim_camera", InstanceKey::Kind::ShmName, true},
  };
  return keys;
}

std::string instanceUrl(const std::string& base, int instance) {
  if (instance == 0) return base;
  try {
    return shiftedPortUrl(base, 2L * instance);
  } catch (const std::out_of_range& e) {
    throw std::invalid_argument("run.instance " + std::to_string(instance) + ": " + e.what());
  }
}

std::string shiftedPortUrl(const std::string& base, long delta) {
  // The port follows the last ':' of "scheme://host:port" (before any '?').
  const size_t scheme = base.find("://");
  const size_t host = scheme == std::string::npos ? 0 : scheme + 3;
  const size_t query = base.find('?', host);
  const size_t colon = base.rfind(':', query == std::string::npos ? std::string::npos : query);
  if (colon == std::string::npos || colon < host)
    throw std::invalid_argument("LCM URL '" + base + "' has no :PORT to derive a port from");
  const size_t end = query == std::string::npos ? base.size() : query;
  const std::string digits = base.substr(colon + 1, end - colon - 1);
  if (digits.empty() || digits.size() > 5 || digits.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument("LCM URL '" + base + "': port '" + digits + "' is not a number");
  const long port = std::stol(digits) + delta;
  if (port < 1 || port > 65535)
    throw std::out_of_range("LCM URL '" + base + "' moved by " + std::to_string(delta) + ": port " +
                            std::to_string(port) + " is outside 1..65535");
  return base.substr(0, colon + 1) + std::to_string(port) + base.substr(end);
}

std::string instanceShmName(const std::string& base, int instance) {
  return instance == 0 ? base : base + "_i" + std::to_string(instance);
}

std::string instanceValue(const InstanceKey& key, const std::string& base, int instance) {
  return key.kind == InstanceKey::Kind::LcmUrl ? instanceUrl(base, instance) : instanceShmName(base, instance);
}

}  // namespace stickies
