#pragma once
// The host end of the DMD board's USB link (docs/projector-protocol.md):
// finds the board by VID:PID (+ serial), claims its interface, sends
// commands as asynchronous bulk OUT transfers and keeps one bulk IN
// transfer reading status, so a command never waits behind a status read.
// Survives the board going away: the link closes, keeps refusing commands
// (counted) and looks for the board again, on libusb hotplug events when
// libusb has them and with a capped doubling backoff in any case.
//
// Threading: one thread. Every libusb callback runs inside poll() (libusb
// events are handled there with a zero timeout), never on its own thread.
// poll() never waits for the device; an open attempt (every backoff period
// while the board is missing) does a few ioctls and at most two string
// descriptor reads bounded by control_timeout_ms.
#include <libusb.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "device/projector_protocol.h"
#include "usb_config.h"

namespace stickies::projector {

class UsbBoardLink {
 public:
  /// Counters since construction (everything the link survived is here).
  struct Stats {
    uint64_t open_attempts = 0, connects = 0, disconnects = 0;
    uint64_t commands_sent = 0;       ///< submitted to libusb
    uint64_t commands_completed = 0;  ///< the board took all kCommandSize bytes
    uint64_t commands_resent = 0;     ///< the last mode re-sent after a (re)connect
    uint64_t commands_offline = 0;    ///< refused: no board
    uint64_t commands_invalid = 0;    ///< refused: failed device::validate
    uint64_t commands_dropped = 0;    ///< queue full: the oldest waiting command dropped
    uint64_t command_timeouts = 0, command_errors = 0, command_stalls = 0;
    uint64_t status_ok = 0;
    uint64_t status_invalid = 0;  ///< failed decodeStatus (short and garbage included)
    uint64_t status_short = 0;    ///< of those, fewer than kStatusSize bytes
    uint64_t status_timeouts = 0, status_errors = 0, status_stalls = 0;
  };

  enum class SendResult { kSubmitted, kQueued, kOffline, kInvalid };

  /// Throws std::runtime_error when libusb cannot be initialised.
  explicit UsbBoardLink(const UsbConfig& cfg);
  ~UsbBoardLink();
  UsbBoardLink(const UsbBoardLink&) = delete;
  UsbBoardLink& operator=(const UsbBoardLink&) = delete;

  /// Sends `cmd` (its link_seq is assigned here) or queues it behind the
  /// transfers in flight. Never blocks.
  SendResult send(device::BoardCommand cmd);
  /// libusb events, deferred recovery (clear halt, close), reconnects.
  void poll();

  bool connected() const { return state_ == State::kConnected; }
  /// The last valid status of this connection; empty while disconnected.
  const std::optional<device::BoardStatus>& status() const { return status_; }
  /// The oldest valid status not taken yet, with the host time it was read
  /// (kept: the last kReportsKept); false when none is waiting.
  bool takeStatus(device::BoardStatus& out, std::chrono::system_clock::time_point& received);
  const Stats& stats() const { return stats_; }
  bool hotplugAvailable() const { return hotplug_ != 0; }
  /// "1209:0001 serial X, connected" and the like.
  std::string describe() const;

 private:
  enum class State { kSearching, kConnected, kClosing };
  struct OutSlot {
    UsbBoardLink* link = nullptr;
    libusb_transfer* transfer = nullptr;
    device::CommandFrame frame{};
    bool busy = false;
  };
  struct InSlot {
    UsbBoardLink* link = nullptr;
    libusb_transfer* transfer = nullptr;
    std::vector<uint8_t> buffer;  // larger than a status: an oversized reply is seen, not an overflow
    bool busy = false;
  };
  using Clock = std::chrono::steady_clock;

  static void LIBUSB_CALL onOutDone(libusb_transfer* t);
  static void LIBUSB_CALL onInDone(libusb_transfer* t);
  static int LIBUSB_CALL onHotplug(libusb_context*, libusb_device* dev, libusb_hotplug_event event, void* self);
  void outDone(OutSlot& slot);
  void inDone(InSlot& slot);
  void handleStatus(const uint8_t* data, int length);

  bool tryOpen();                       // kSearching -> kConnected on success
  std::string openOne(libusb_device* dev, const libusb_device_descriptor& d);  // "" on success
  void onConnected();
  void requestClose(const std::string& why);  // from callbacks: acted on in poll()
  void beginClose();
  void finishClose();
  bool submitOut(const device::CommandFrame& frame);
  void pump();                          // queued commands -> free OUT transfers
  void submitIn();
  void clearHalts();
  bool anyBusy() const;
  bool outBusy() const;
  /// Logs when (what, detail) differs from the last call: once per state change.
  void logState(const std::string& what, const std::string& detail, bool warn);

  UsbConfig cfg_;
  libusb_context* ctx_ = nullptr;
  libusb_hotplug_callback_handle hotplug_ = 0;
  libusb_device_handle* handle_ = nullptr;
  libusb_device* device_ = nullptr;  // referenced while open, compared with hotplug departures
  State state_ = State::kSearching;
  std::vector<OutSlot> out_;
  InSlot in_;
  std::vector<device::CommandFrame> queue_;  // ring of waiting commands
  size_t queue_head_ = 0, queue_count_ = 0;
  uint32_t link_seq_ = 0;
  std::optional<device::BoardCommand> last_mode_;  // the last non-HOLD command, re-sent on connect
  std::optional<device::BoardStatus> status_;
  struct Received {
    device::BoardStatus status;
    std::chrono::system_clock::time_point received;
  };
  static constexpr size_t kReportsKept = 64;
  std::vector<Received> reports_;  // reserved once: no allocation per status
  uint32_t last_faults_ = 0;
  bool close_requested_ = false, clear_halt_out_ = false, clear_halt_in_ = false, hotplug_arrived_ = false;
  bool status_silent_ = false;
  std::string close_reason_, open_detail_;
  Clock::time_point next_attempt_{}, closing_since_{};
  std::chrono::milliseconds backoff_;
  std::string log_what_, log_detail_;
  Stats stats_;
};

}  // namespace stickies::projector
