#pragma once
// A DMD controller board played by umockdev for libusb: a UMockdevTestbed
// holds a USB device (sysfs attributes + descriptors) whose /dev node is
// served by an ioctl handler that speaks usbdevfs (SUBMITURB, REAPURB,
// DISCARDURB, CLAIMINTERFACE, CLEAR_HALT, ...) and the board's side of
// docs/projector-protocol.md: commands are decoded and recorded byte for
// byte, each command takes effect at the next slot start (BoardSequencer),
// and every command once in effect, every rejected command and every
// status_period is answered with a version-3 status on the bulk IN endpoint.
//
// The process must run under umockdev-wrapper (LD_PRELOAD of
// libumockdev-preload); the constructor throws otherwise. The handler runs
// on a GLib main loop thread of its own; every public method is
// thread-safe.
//
// Faults to survive: unplug() (pending URBs end with -ESHUTDOWN, then every
// ioctl fails with ENODEV, the device leaves the testbed), plug() again (a
// new device number, as a real re-enumeration), stalls, short, oversized
// and garbage status replies, a silent status endpoint.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "device/projector_protocol.h"

namespace stickies::dmd_board {

class UmockdevBoard {
 public:
  struct Options {
    uint16_t vid = 0x1209, pid = 0x0001;
    std::string serial = "STK-TEST-0001";
    double binary_fps = 2400.0;   ///< the binary frame counter's rate
    int binary_per_slot = 6;      ///< a command takes effect at the next slot start (device/board_sequencer.h)
    int status_period_ms = 10;    ///< status without a command at least this often
    /// The binary frame counter and what is on the mirrors come from show()
    /// (the twin: the virtual rig is the DMD's sequencer and mirrors), not
    /// from the clock and the board's own sequencer; no status is sent
    /// before the first show().
    bool mirrors_from_show = false;
    /// Keep every command and status for received() / statusSent() (tests);
    /// off for a long-running emulator.
    bool keep_record = true;
  };
  /// What is on the mirrors at a binary frame (mirrors_from_show).
  struct Mirrors {
    uint64_t binary_frame = 0;
    device::BoardMode mode = device::BoardMode::kBlank;  ///< never HOLD
    int64_t frame_seq = device::kStartupSeq;  ///< the command in effect
    uint64_t since = 0;                       ///< its first binary frame, <= binary_frame
    uint64_t sequence_start = 0;              ///< <= binary_frame
  };
  struct Received {
    std::vector<uint8_t> bytes;   ///< exactly what the host sent
    device::WireError error = device::WireError::kOk;
    device::BoardCommand command; ///< decoded when error == kOk
    int64_t recv_ns = 0;          ///< steady clock
  };
  /// A status reply the host should refuse (sent instead of the next status).
  enum class BadReply { kShort, kGarbage, kBadCrc, kOversized, kBadField };

  explicit UmockdevBoard(Options options);
  UmockdevBoard() : UmockdevBoard(Options{}) {}
  ~UmockdevBoard();
  UmockdevBoard(const UmockdevBoard&) = delete;
  UmockdevBoard& operator=(const UmockdevBoard&) = delete;

  void plug();    ///< adds the device (next device number); the board powers on BLANK
  void unplug();  ///< pulls it: in-flight URBs fail, the device leaves the testbed
  bool plugged() const;

  void stallNextCommand();  ///< the next OUT URB ends -EPIPE; OUT stays halted until CLEAR_HALT
  void stallNextStatus();   ///< the next IN URB ends -EPIPE; IN stays halted until CLEAR_HALT
  void sendBadReply(BadReply kind);  ///< queued; each replaces one status
  void setSilent(bool silent);       ///< hold IN URBs unanswered
  void setStuck(bool stuck);         ///< hold OUT URBs untaken (a wedged board); false takes them
  /// mirrors_from_show: the state shown now; one status goes out with each
  /// show(), in order (queued while the host has no IN transfer pending).
  void show(const Mirrors& m);
  /// The valid commands received since the last call, in order.
  std::vector<device::BoardCommand> takeCommands();
  /// The testbed's root (UMOCKDEV_DIR for a host in another process).
  std::string testbedDir() const;

  std::vector<Received> received() const;
  size_t receivedCount() const;
  std::vector<device::BoardStatus> statusSent() const;  ///< valid ones, in order
  size_t badRepliesSent() const;
  int clearHalts(uint8_t endpoint) const;  ///< CLEAR_HALT ioctls seen for the endpoint
  int claims() const;                      ///< CLAIMINTERFACE ioctls seen
  int64_t lastStatusNs() const;            ///< steady clock time the last status left, 0 none
  uint64_t ioctls() const;                 ///< usbdevfs ioctls served (each one a socket round trip)
  uint64_t emptyReaps() const;             ///< of those, REAPURBNDELAY answered EAGAIN
  std::string devnode() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// Steady clock in ns (the board's and the tests' timestamps).
int64_t nowNs();

}  // namespace stickies::dmd_board
