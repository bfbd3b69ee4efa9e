#include "usb_link.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <stdexcept>

namespace stickies::projector {
namespace {

constexpr int kInBufferBytes = 512;  // one high-speed bulk packet
constexpr auto kCloseGrace = std::chrono::seconds(2);

std::string hex4(uint16_t v) {
  char b[8];
  std::snprintf(b, sizeof b, "%04x", v);
  return b;
}

std::string usbError(int r) { return libusb_error_name(r); }

// Rate-limited counters in logs: the first few, then every 1000th.
bool worthLogging(uint64_t n) { return n <= 5 || n % 1000 == 0; }

// A string descriptor as ASCII ('?' for anything else), read with our own
// timeout (libusb_get_string_descriptor_ascii waits up to 1 s).
std::optional<std::string> readString(libusb_device_handle* h, uint8_t index, int timeout_ms) {
  unsigned char buf[255];
  int r = libusb_control_transfer(h, LIBUSB_ENDPOINT_IN, LIBUSB_REQUEST_GET_DESCRIPTOR, LIBUSB_DT_STRING << 8, 0, buf,
                                  sizeof buf, static_cast<unsigned>(timeout_ms));  // language ids
  if (r < 4 || buf[1] != LIBUSB_DT_STRING) return std::nullopt;
  const uint16_t lang = static_cast<uint16_t>(buf[2] | buf[3] << 8);
  r = libusb_control_transfer(h, LIBUSB_ENDPOINT_IN, LIBUSB_REQUEST_GET_DESCRIPTOR,
                              static_cast<uint16_t>(LIBUSB_DT_STRING << 8 | index), lang, buf, sizeof buf,
                              static_cast<unsigned>(timeout_ms));
  if (r < 2 || buf[1] != LIBUSB_DT_STRING || buf[0] > r) return std::nullopt;
  std::string s;
  for (int i = 2; i + 1 < buf[0]; i += 2) s.push_back(buf[i + 1] == 0 && buf[i] < 0x80 ? char(buf[i]) : '?');
  return s;
}

// The interface `iface` (alternate setting 0) has bulk endpoints `out` and `in`.
std::string checkEndpoints(libusb_device* dev, int iface, uint8_t out, uint8_t in) {
  libusb_config_descriptor* cfg = nullptr;
  if (const int r = libusb_get_active_config_descriptor(dev, &cfg); r != 0)
    return "no active configuration (" + usbError(r) + ")";
  bool have_out = false, have_in = false, have_iface = false;
  for (int i = 0; i < cfg->bNumInterfaces; ++i) {
    const libusb_interface& itf = cfg->interface[i];
    if (itf.num_altsetting < 1 || itf.altsetting[0].bInterfaceNumber != iface) continue;
    have_iface = true;
    const libusb_interface_descriptor& alt = itf.altsetting[0];
    for (int e = 0; e < alt.bNumEndpoints; ++e) {
      const libusb_endpoint_descriptor& ep = alt.endpoint[e];
      const bool bulk = (ep.bmAttributes & 0x03) == LIBUSB_TRANSFER_TYPE_BULK;
      have_out |= bulk && ep.bEndpointAddress == out;
      have_in |= bulk && ep.bEndpointAddress == in;
    }
  }
  libusb_free_config_descriptor(cfg);
  if (!have_iface) return "no interface " + std::to_string(iface);
  if (!have_out || !have_in) return "interface " + std::to_string(iface) + " lacks bulk endpoints 0x" +
                                    hex4(out).substr(2) + " / 0x" + hex4(in).substr(2);
  return {};
}

}  // namespace

UsbBoardLink::UsbBoardLink(const UsbConfig& cfg)
    : cfg_(cfg), backoff_(std::chrono::milliseconds(cfg.reconnect_initial_ms)) {
  if (const int r = libusb_init(&ctx_); r != 0) throw std::runtime_error("libusb_init failed: " + usbError(r));
  out_.resize(static_cast<size_t>(cfg_.transfers_in_flight));
  for (OutSlot& s : out_) {
    s.link = this;
    s.transfer = libusb_alloc_transfer(0);
  }
  in_.link = this;
  in_.transfer = libusb_alloc_transfer(0);
  in_.buffer.assign(kInBufferBytes, 0);
  reports_.reserve(kReportsKept);
  queue_.resize(static_cast<size_t>(cfg_.queue_depth));
  if (libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG)) {
    const int r = libusb_hotplug_register_callback(
        ctx_, static_cast<libusb_hotplug_event>(LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED | LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT),
        static_cast<libusb_hotplug_flag>(0), cfg_.vid, cfg_.pid, LIBUSB_HOTPLUG_MATCH_ANY, &UsbBoardLink::onHotplug,
        this, &hotplug_);
    if (r != 0) {
      hotplug_ = 0;
      spdlog::info("usb: no hotplug events ({}): polling for the board", usbError(r));
    }
  }
  next_attempt_ = Clock::now();
}

UsbBoardLink::~UsbBoardLink() {
  if (handle_) {
    close_reason_ = "closed (shutting down)";
    beginClose();
    const auto until = Clock::now() + std::chrono::milliseconds(500);
    while (anyBusy() && Clock::now() < until) {
      timeval tv{0, 10000};
      libusb_handle_events_timeout_completed(ctx_, &tv, nullptr);
    }
    finishClose();
  }
  const Stats& s = stats_;
  spdlog::info("usb: {} connects, {} losses; commands {} sent, {} taken, {} resent, {} refused offline, {} invalid, "
               "{} dropped, {} timeouts, {} stalls, {} errors; status {} ok, {} invalid ({} short), {} timeouts, "
               "{} stalls, {} errors",
               s.connects, s.disconnects, s.commands_sent, s.commands_completed, s.commands_resent,
               s.commands_offline, s.commands_invalid, s.commands_dropped, s.command_timeouts, s.command_stalls,
               s.command_errors, s.status_ok, s.status_invalid, s.status_short, s.status_timeouts, s.status_stalls,
               s.status_errors);
  if (hotplug_) libusb_hotplug_deregister_callback(ctx_, hotplug_);
  // A transfer still busy here was abandoned by finishClose(); libusb owns it.
  for (OutSlot& s : out_)
    if (!s.busy) libusb_free_transfer(s.transfer);
  if (!in_.busy) libusb_free_transfer(in_.transfer);
  libusb_exit(ctx_);
}

std::string UsbBoardLink::describe() const {
  std::string d = hex4(cfg_.vid) + ":" + hex4(cfg_.pid);
  if (!cfg_.serial.empty()) d += " serial " + cfg_.serial;
  d += state_ == State::kConnected ? ", connected" : ", not connected";
  return d;
}

void UsbBoardLink::logState(const std::string& what, const std::string& detail, bool warn) {
  if (what == log_what_ && detail == log_detail_) return;
  log_what_ = what;
  log_detail_ = detail;
  const std::string line = "usb: board " + hex4(cfg_.vid) + ":" + hex4(cfg_.pid) +
                           (cfg_.serial.empty() ? "" : " serial " + cfg_.serial) + " " + what +
                           (detail.empty() ? "" : ": " + detail);
  if (warn)
    spdlog::warn("{}", line);
  else
    spdlog::info("{}", line);
}

// --- sending ---------------------------------------------------------------

UsbBoardLink::SendResult UsbBoardLink::send(device::BoardCommand cmd) {
  if (cmd.mode != device::BoardMode::kHold && device::validate(cmd) == device::WireError::kOk) last_mode_ = cmd;
  if (state_ != State::kConnected) {
    ++stats_.commands_offline;
    return SendResult::kOffline;
  }
  cmd.link_seq = ++link_seq_;
  device::CommandFrame frame;
  if (const device::WireError e = device::encode(cmd, frame); e != device::WireError::kOk) {
    --link_seq_;  // nothing went out: no gap for the board to see
    if (worthLogging(++stats_.commands_invalid))
      spdlog::warn("usb: command of frame {} not sent: {} ({} so far)", cmd.frame_seq, device::toString(e),
                   stats_.commands_invalid);
    return SendResult::kInvalid;
  }
  if (queue_count_ == 0 && !clear_halt_out_ && submitOut(frame)) return SendResult::kSubmitted;
  if (state_ != State::kConnected) return SendResult::kOffline;  // the submit found the board gone
  if (queue_count_ == queue_.size()) {  // drop the oldest: the newest command is the one that matters
    queue_head_ = (queue_head_ + 1) % queue_.size();
    --queue_count_;
    if (worthLogging(++stats_.commands_dropped))
      spdlog::warn("usb: board not keeping up, oldest waiting command dropped ({} so far)", stats_.commands_dropped);
  }
  queue_[(queue_head_ + queue_count_) % queue_.size()] = frame;
  ++queue_count_;
  return SendResult::kQueued;
}

bool UsbBoardLink::submitOut(const device::CommandFrame& frame) {
  for (OutSlot& s : out_) {
    if (s.busy) continue;
    s.frame = frame;
    libusb_fill_bulk_transfer(s.transfer, handle_, cfg_.endpoint_out, s.frame.data(),
                              static_cast<int>(s.frame.size()), &UsbBoardLink::onOutDone, &s,
                              static_cast<unsigned>(cfg_.command_timeout_ms));
    const int r = libusb_submit_transfer(s.transfer);
    if (r == 0) {
      s.busy = true;
      ++stats_.commands_sent;
      return true;
    }
    ++stats_.command_errors;
    if (r == LIBUSB_ERROR_NO_DEVICE) requestClose("gone (submit: no device)");
    else if (worthLogging(stats_.command_errors)) spdlog::warn("usb: command submit failed: {}", usbError(r));
    return false;
  }
  return false;
}

void UsbBoardLink::pump() {
  while (queue_count_ > 0 && state_ == State::kConnected && !close_requested_ && !clear_halt_out_) {
    if (!submitOut(queue_[queue_head_])) return;
    queue_head_ = (queue_head_ + 1) % queue_.size();
    --queue_count_;
  }
}

void LIBUSB_CALL UsbBoardLink::onOutDone(libusb_transfer* t) {
  auto* slot = static_cast<OutSlot*>(t->user_data);
  slot->link->outDone(*slot);
}

void UsbBoardLink::outDone(OutSlot& slot) {
  slot.busy = false;
  const libusb_transfer& t = *slot.transfer;
  switch (t.status) {
    case LIBUSB_TRANSFER_COMPLETED:
      if (t.actual_length == static_cast<int>(device::kCommandSize)) ++stats_.commands_completed;
      else ++stats_.command_errors;
      break;
    case LIBUSB_TRANSFER_TIMED_OUT:
      if (worthLogging(++stats_.command_timeouts))
        spdlog::warn("usb: command not taken within {} ms ({} so far)", cfg_.command_timeout_ms,
                     stats_.command_timeouts);
      break;
    case LIBUSB_TRANSFER_STALL:
      ++stats_.command_stalls;
      clear_halt_out_ = true;
      break;
    case LIBUSB_TRANSFER_NO_DEVICE: requestClose("gone (command: no device)"); break;
    case LIBUSB_TRANSFER_CANCELLED: break;
    default: ++stats_.command_errors; break;
  }
  if (state_ == State::kConnected) pump();
}

// --- status ----------------------------------------------------------------

void UsbBoardLink::submitIn() {
  if (in_.busy || state_ != State::kConnected || close_requested_ || clear_halt_in_) return;
  libusb_fill_bulk_transfer(in_.transfer, handle_, cfg_.endpoint_in, in_.buffer.data(),
                            static_cast<int>(in_.buffer.size()), &UsbBoardLink::onInDone, &in_,
                            static_cast<unsigned>(cfg_.status_timeout_ms));
  const int r = libusb_submit_transfer(in_.transfer);
  if (r == 0) {
    in_.busy = true;
    return;
  }
  ++stats_.status_errors;
  if (r == LIBUSB_ERROR_NO_DEVICE) requestClose("gone (status submit: no device)");
  else if (worthLogging(stats_.status_errors)) spdlog::warn("usb: status submit failed: {}", usbError(r));
}

void LIBUSB_CALL UsbBoardLink::onInDone(libusb_transfer* t) {
  auto* slot = static_cast<InSlot*>(t->user_data);
  slot->link->inDone(*slot);
}

void UsbBoardLink::inDone(InSlot& slot) {
  slot.busy = false;
  const libusb_transfer& t = *slot.transfer;
  switch (t.status) {
    case LIBUSB_TRANSFER_COMPLETED: handleStatus(slot.buffer.data(), t.actual_length); break;
    case LIBUSB_TRANSFER_TIMED_OUT:
      ++stats_.status_timeouts;
      if (!status_silent_) {
        status_silent_ = true;
        spdlog::warn("usb: no status from the board for {} ms", cfg_.status_timeout_ms);
      }
      break;
    case LIBUSB_TRANSFER_STALL:
      ++stats_.status_stalls;
      clear_halt_in_ = true;
      break;
    case LIBUSB_TRANSFER_NO_DEVICE: requestClose("gone (status: no device)"); break;
    case LIBUSB_TRANSFER_CANCELLED: break;
    default: ++stats_.status_errors; break;
  }
  submitIn();
}

void UsbBoardLink::handleStatus(const uint8_t* data, int length) {
  device::BoardStatus s;
  const device::WireError e = device::decodeStatus(std::span<const uint8_t>(data, static_cast<size_t>(length)), s);
  if (e != device::WireError::kOk) {
    ++stats_.status_invalid;
    if (e == device::WireError::kSize && length < static_cast<int>(device::kStatusSize)) ++stats_.status_short;
    if (worthLogging(stats_.status_invalid)) {
      if (e == device::WireError::kVersion)
        spdlog::error("usb: the board speaks protocol version {}, this host version {} (docs/projector-protocol.md; "
                      "version 3's status says what the board shows since which binary frame); its status is "
                      "ignored and it refuses our commands: update the board's firmware or the host",
                      device::claimedVersion(std::span<const uint8_t>(data, static_cast<size_t>(length)),
                                             device::kStatusMagic),
                      device::kProtocolVersion);
      else
        spdlog::warn("usb: status of {} bytes ignored: {} ({} so far)", length, device::toString(e),
                     stats_.status_invalid);
    }
    return;
  }
  ++stats_.status_ok;
  if (status_silent_) {
    status_silent_ = false;
    spdlog::info("usb: status from the board again");
  }
  if (s.faults != last_faults_) {
    if (s.faults) spdlog::warn("usb: board faults 0x{:02x} (docs/projector-protocol.md, fault bits)", s.faults);
    else spdlog::info("usb: board faults cleared");
    last_faults_ = s.faults;
  }
  status_ = s;
  if (reports_.size() == kReportsKept) reports_.erase(reports_.begin());  // nobody took them: the oldest goes
  reports_.push_back({s, std::chrono::system_clock::now()});
}

bool UsbBoardLink::takeStatus(device::BoardStatus& out, std::chrono::system_clock::time_point& received) {
  if (reports_.empty()) return false;
  out = reports_.front().status;
  received = reports_.front().received;
  reports_.erase(reports_.begin());
  return true;
}

// --- connection ------------------------------------------------------------

void UsbBoardLink::poll() {
  timeval zero{0, 0};
  libusb_handle_events_timeout_completed(ctx_, &zero, nullptr);
  const Clock::time_point now = Clock::now();
  if (close_requested_ && state_ == State::kConnected) beginClose();
  if (state_ == State::kClosing && (!anyBusy() || now - closing_since_ > kCloseGrace)) finishClose();
  if (state_ == State::kConnected) {
    clearHalts();
    submitIn();
    pump();
  }
  if (state_ == State::kSearching && (now >= next_attempt_ || hotplug_arrived_)) {
    hotplug_arrived_ = false;
    if (tryOpen()) {
      onConnected();
    } else {
      next_attempt_ = now + backoff_;
      backoff_ = std::min(backoff_ * 2, std::chrono::milliseconds(cfg_.reconnect_max_ms));
    }
  }
}

bool UsbBoardLink::tryOpen() {
  ++stats_.open_attempts;
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx_, &list);
  if (n < 0) {
    logState("not found", "device list: " + usbError(static_cast<int>(n)), true);
    return false;
  }
  std::string why = "not on the bus";
  for (ssize_t i = 0; i < n && !handle_; ++i) {
    libusb_device_descriptor d;
    if (libusb_get_device_descriptor(list[i], &d) != 0 || d.idVendor != cfg_.vid || d.idProduct != cfg_.pid) continue;
    why = openOne(list[i], d);
  }
  libusb_free_device_list(list, 1);
  if (handle_) return true;
  logState("not available, retrying up to every " + std::to_string(cfg_.reconnect_max_ms) + " ms", why, true);
  return false;
}

std::string UsbBoardLink::openOne(libusb_device* dev, const libusb_device_descriptor& d) {
  libusb_device_handle* h = nullptr;
  if (const int r = libusb_open(dev, &h); r != 0)
    return "open failed: " + usbError(r) +
           (r == LIBUSB_ERROR_ACCESS ? " (install configs/udev/71-stickies-dmd.rules)" : "");
  if (!cfg_.serial.empty()) {
    const auto serial = d.iSerialNumber ? readString(h, d.iSerialNumber, cfg_.control_timeout_ms) : std::nullopt;
    if (!serial || *serial != cfg_.serial) {
      libusb_close(h);
      return serial ? "found serial " + *serial + ", not " + cfg_.serial : "serial number unreadable";
    }
  }
  if (std::string bad = checkEndpoints(dev, cfg_.interface, cfg_.endpoint_out, cfg_.endpoint_in); !bad.empty()) {
    libusb_close(h);
    return bad;
  }
  libusb_set_auto_detach_kernel_driver(h, 1);  // LIBUSB_ERROR_NOT_SUPPORTED is fine: no driver to detach
  if (const int r = libusb_claim_interface(h, cfg_.interface); r != 0) {
    libusb_close(h);
    return "claim interface " + std::to_string(cfg_.interface) + " failed: " + usbError(r) +
           (r == LIBUSB_ERROR_BUSY ? " (another program has it)" : "");
  }
  handle_ = h;
  device_ = libusb_ref_device(dev);
  open_detail_ = "bus " + std::to_string(libusb_get_bus_number(dev)) + " device " +
                 std::to_string(libusb_get_device_address(dev));
  return {};
}

void UsbBoardLink::onConnected() {
  state_ = State::kConnected;
  ++stats_.connects;
  link_seq_ = 0;
  status_.reset();
  last_faults_ = 0;
  status_silent_ = false;
  close_requested_ = clear_halt_out_ = clear_halt_in_ = false;
  backoff_ = std::chrono::milliseconds(cfg_.reconnect_initial_ms);
  logState("connected", open_detail_, false);
  submitIn();
  // A board that was replugged shows BLANK: give it the mode it was in.
  if (last_mode_ && send(*last_mode_) != SendResult::kInvalid) ++stats_.commands_resent;
}

void UsbBoardLink::requestClose(const std::string& why) {
  if (close_requested_ || state_ != State::kConnected) return;
  close_requested_ = true;
  close_reason_ = why;
}

void UsbBoardLink::beginClose() {
  state_ = State::kClosing;
  closing_since_ = Clock::now();
  for (OutSlot& s : out_)
    if (s.busy) libusb_cancel_transfer(s.transfer);
  if (in_.busy) libusb_cancel_transfer(in_.transfer);
  queue_count_ = 0;
  ++stats_.disconnects;
  const bool shutdown = close_reason_ == "closed (shutting down)";
  logState(shutdown ? "closed" : "lost", shutdown ? "" : close_reason_, !shutdown);
}

void UsbBoardLink::finishClose() {
  if (anyBusy()) {
    // libusb never finished them (the grace period passed): abandon them to
    // libusb_close rather than wait for ever; their slots are replaced.
    spdlog::warn("usb: transfers still pending after {} s, closing anyway",
                 std::chrono::duration_cast<std::chrono::seconds>(kCloseGrace).count());
    for (OutSlot& s : out_)
      if (s.busy) {
        s.transfer = libusb_alloc_transfer(0);
        s.busy = false;
      }
    if (in_.busy) {
      in_.transfer = libusb_alloc_transfer(0);
      in_.busy = false;
    }
  }
  if (handle_) {
    libusb_release_interface(handle_, cfg_.interface);  // fails once the board is gone; nothing to do then
    libusb_close(handle_);
    handle_ = nullptr;
  }
  if (device_) libusb_unref_device(device_);
  device_ = nullptr;
  status_.reset();
  close_requested_ = false;
  close_reason_.clear();
  state_ = State::kSearching;
  backoff_ = std::chrono::milliseconds(cfg_.reconnect_initial_ms);
  next_attempt_ = Clock::now() + backoff_;
}

void UsbBoardLink::clearHalts() {
  // A halted endpoint needs CLEAR_FEATURE(ENDPOINT_HALT) once its queue has drained.
  if (clear_halt_out_ && !outBusy()) {
    const int r = libusb_clear_halt(handle_, cfg_.endpoint_out);
    if (r == LIBUSB_ERROR_NO_DEVICE) return requestClose("gone (clear halt)");
    spdlog::warn("usb: command endpoint stalled, halt cleared ({}; {} stalls so far)",
                 r == 0 ? "ok" : usbError(r), stats_.command_stalls);
    clear_halt_out_ = false;
  }
  if (clear_halt_in_ && !in_.busy) {
    const int r = libusb_clear_halt(handle_, cfg_.endpoint_in);
    if (r == LIBUSB_ERROR_NO_DEVICE) return requestClose("gone (clear halt)");
    spdlog::warn("usb: status endpoint stalled, halt cleared ({}; {} stalls so far)",
                 r == 0 ? "ok" : usbError(r), stats_.status_stalls);
    clear_halt_in_ = false;
  }
}

bool UsbBoardLink::outBusy() const {
  for (const OutSlot& s : out_)
    if (s.busy) return true;
  return false;
}

bool UsbBoardLink::anyBusy() const { return in_.busy || outBusy(); }

int LIBUSB_CALL UsbBoardLink::onHotplug(libusb_context*, libusb_device* dev, libusb_hotplug_event event, void* self) {
  auto* link = static_cast<UsbBoardLink*>(self);
  if (event == LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED) {
    link->hotplug_arrived_ = true;
  } else if (event == LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT && dev == link->device_) {
    link->requestClose("unplugged");
  }
  return 0;  // stay registered
}

}  // namespace stickies::projector
