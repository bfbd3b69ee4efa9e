#pragma once
// projector.usb: which board to open and how patiently (docs/projector-protocol.md,
// "Host configuration"). Every key is optional; a bad value or an unknown
// key throws ConfigError naming the file and the key.
#include <cstdint>
#include <string>

#include "util/config.h"

namespace stickies::projector {

struct UsbConfig {
  // pid.codes (VID 0x1209) test PID 0x0001: free for private testing, never
  // to ship. A real board gets its own PID and this default changes with it.
  uint16_t vid = 0x1209;
  uint16_t pid = 0x0001;
  std::string serial;             ///< iSerialNumber to insist on; "" = the first board found
  int interface = 0;              ///< bInterfaceNumber of the vendor interface
  uint8_t endpoint_out = 0x01;    ///< bulk OUT: commands
  uint8_t endpoint_in = 0x81;     ///< bulk IN: status
  int command_timeout_ms = 100;   ///< an OUT transfer not taken by then is counted as timed out
  int status_timeout_ms = 1000;   ///< no status for this long: counted, logged, read again
  int control_timeout_ms = 200;   ///< string descriptor reads while opening
  int reconnect_initial_ms = 100; ///< first retry after the board went missing
  int reconnect_max_ms = 2000;    ///< the retry period doubles up to this
  int transfers_in_flight = 4;    ///< OUT transfers submitted at once
  int queue_depth = 32;           ///< commands waiting for a free transfer; the oldest is dropped beyond
};

/// Reads `usb_section` (the projector.usb map; empty = defaults).
UsbConfig parseUsbConfig(const Config& usb_section);

}  // namespace stickies::projector
