#include "usb_projector.h"

#include "usb_command.h"

namespace stickies::projector {

bool UsbProjector::apply(const projector_cmd_t& cmd) {
  const UsbBoardLink::SendResult r = link_.send(toBoardCommand(cmd, 0));
  return r == UsbBoardLink::SendResult::kSubmitted || r == UsbBoardLink::SendResult::kQueued;
}

int64_t UsbProjector::binaryFrame() const {
  const auto& s = link_.status();
  return s ? static_cast<int64_t>(s->binary_frame) : -1;
}

bool UsbProjector::takeReport(device::DeviceReport& out) {
  device::BoardStatus s;
  std::chrono::system_clock::time_point at;
  if (!link_.takeStatus(s, at)) return false;
  out = device::reportOfStatus(
      s, std::chrono::duration_cast<std::chrono::microseconds>(at.time_since_epoch()).count());
  // The board counts its statuses: a skip is a status never taken (lost on
  // the link, the ring overflowing, a reconnect), its time unreported.
  out.after_gap = last_status_seq_ && s.status_seq != *last_status_seq_ + 1;
  last_status_seq_ = s.status_seq;
  return true;
}

std::unique_ptr<UsbProjector> makeUsbProjectorFor(const Config& p) {
  return std::make_unique<UsbProjector>(parseUsbConfig(p.sectionOr("usb")));
}

std::unique_ptr<ProjectorBackend> makeUsbProjector(const Config& p) { return makeUsbProjectorFor(p); }

}  // namespace stickies::projector
