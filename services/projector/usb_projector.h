#pragma once
// The usb backend (projector.backend: usb): each accepted command goes to
// the DMD board as one bulk OUT frame (docs/projector-protocol.md); the
// board's status gives binaryFrame() and, from protocol version 3, the
// device reports of what it shows (shown_history.h). Configured by projector.usb
// (usb_config.h). While the board is missing apply() returns false and
// the service keeps running; the link reconnects by itself.
#include <memory>
#include <optional>

#include "projector_backend.h"
#include "usb_link.h"

namespace stickies::projector {

class UsbProjector final : public ProjectorBackend {
 public:
  explicit UsbProjector(const UsbConfig& cfg) : link_(cfg) {}
  bool apply(const projector_cmd_t& cmd) override;
  /// The board's counter from its last valid status, -1 while none. As of
  /// the last poll() that read a status: up to one service loop turn old.
  int64_t binaryFrame() const override;
  /// Each valid status read, as what the board shows since which binary frame.
  bool takeReport(device::DeviceReport& out) override;
  void poll() override { link_.poll(); }
  int pollIntervalMs() const override { return 1; }
  std::string describe() const override { return "usb (" + link_.describe() + ")"; }
  const UsbBoardLink& link() const { return link_; }

 private:
  UsbBoardLink link_;
  std::optional<uint32_t> last_status_seq_;  ///< of the last status taken
};

/// makeUsbProjector's concrete type, for tests that read the link's counters.
std::unique_ptr<UsbProjector> makeUsbProjectorFor(const Config& projector_section);

}  // namespace stickies::projector
