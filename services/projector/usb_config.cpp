#include "usb_config.h"

#include <set>

namespace stickies::projector {
namespace {

int64_t intIn(const Config& c, const std::string& key, int64_t fallback, int64_t lo, int64_t hi, const char* what) {
  const int64_t v = c.get<int64_t>(key, fallback);
  if (v < lo || v > hi)
    throw ConfigError(c.where(key) + ": " + what + " (got " + std::to_string(v) + ")");
  return v;
}

}  // namespace

UsbConfig parseUsbConfig(const Config& c) {
  c.rejectUnknown({"vid", "pid", "serial", "interface", "endpoint_out", "endpoint_in", "command_timeout_ms",
                   "status_timeout_ms", "control_timeout_ms", "reconnect_initial_ms", "reconnect_max_ms",
                   "transfers_in_flight", "queue_depth"});
  UsbConfig u;
  u.vid = static_cast<uint16_t>(intIn(c, "vid", u.vid, 0, 0xFFFF, "must be a 16-bit vendor id, e.g. 0x1209"));
  u.pid = static_cast<uint16_t>(intIn(c, "pid", u.pid, 0, 0xFFFF, "must be a 16-bit product id"));
  u.serial = c.get<std::string>("serial", u.serial);
  if (u.serial.size() > 126) throw ConfigError(c.where("serial") + ": longer than a USB string descriptor");
  u.interface = static_cast<int>(intIn(c, "interface", u.interface, 0, 255, "must be in [0, 255]"));
  u.endpoint_out = static_cast<uint8_t>(
      intIn(c, "endpoint_out", u.endpoint_out, 0x01, 0x0F, "must be an OUT endpoint address in [0x01, 0x0f]"));
  u.endpoint_in = static_cast<uint8_t>(
      intIn(c, "endpoint_in", u.endpoint_in, 0x81, 0x8F, "must be an IN endpoint address in [0x81, 0x8f]"));
  u.command_timeout_ms =
      static_cast<int>(intIn(c, "command_timeout_ms", u.command_timeout_ms, 1, 60000, "must be in [1, 60000] ms"));
  u.status_timeout_ms =
      static_cast<int>(intIn(c, "status_timeout_ms", u.status_timeout_ms, 1, 60000, "must be in [1, 60000] ms"));
  u.control_timeout_ms =
      static_cast<int>(intIn(c, "control_timeout_ms", u.control_timeout_ms, 1, 5000, "must be in [1, 5000] ms"));
  u.reconnect_initial_ms = static_cast<int>(
      intIn(c, "reconnect_initial_ms", u.reconnect_initial_ms, 1, 60000, "must be in [1, 60000] ms"));
  u.reconnect_max_ms = static_cast<int>(intIn(c, "reconnect_max_ms", u.reconnect_max_ms, u.reconnect_initial_ms,
                                              600000, "must be in [reconnect_initial_ms, 600000] ms"));
  u.transfers_in_flight =
      static_cast<int>(intIn(c, "transfers_in_flight", u.transfers_in_flight, 1, 64, "must be in [1, 64]"));
  u.queue_depth = static_cast<int>(intIn(c, "queue_depth", u.queue_depth, 1, 4096, "must be in [1, 4096]"));
  return u;
}

}  // namespace stickies::projector
