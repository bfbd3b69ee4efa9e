#pragma once
// A DMD controller board played by umockdev for libusb: a UMockdevTestbed
// holds a USB device (sysfs attributes + descriptors) whose /dev node is
// served by an ioctl handler that speaks usbdevfs (SUBMITURB, REAPURB,
// DISCARDURB, CLAIMINTERFACE, CLEAR_HALT, ...) and the board's side of
// docs/projector-protocol.md: commands are decoded and recorded byte for
// byte, every applied command and every status_period is answered with a
// status on the bulk IN endpoint.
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

namespace stickies::test {

class FakeBoard {
 public:
  struct Options {
    uint16_t vid = 0x1209, pid = 0x0001;
    std::string serial = "STK-TEST-0001";
    double binary_fps = 2400.0;   ///< the binary frame counter's rate
    int status_period_ms = 10;    ///< status without a command at least this often
  };
  struct Received {
    std::vector<uint8_t> bytes;   ///< exactly what the host sent
    device::WireError error = device::WireError::kOk;
    device::BoardCommand command; ///< decoded when error == kOk
    int64_t recv_ns = 0;          ///< steady clock
  };
  /// A status reply the host should refuse (sent instead of the next status).
  enum class BadReply { kShort, kGarbage, kBadCrc, kOversized, kBadField };

  explicit FakeBoard(Options options);
  FakeBoard() : FakeBoard(Options{}) {}
  ~FakeBoard();
  FakeBoard(const FakeBoard&) = delete;
  FakeBoard& operator=(const FakeBoard&) = delete;

  void plug();    ///< adds the device (next device number); the board powers on BLANK
  void unplug();  ///< pulls it: in-flight URBs fail, the device leaves the testbed
  bool plugged() const;

  void stallNextCommand();  ///< the next OUT URB ends -EPIPE; OUT stays halted until CLEAR_HALT
  void stallNextStatus();   ///< the next IN URB ends -EPIPE; IN stays halted until CLEAR_HALT
  void sendBadReply(BadReply kind);  ///< queued; each replaces one status
  void setSilent(bool silent);       ///< hold IN URBs unanswered
  void setStuck(bool stuck);         ///< hold OUT URBs untaken (a wedged board); false takes them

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

}  // namespace stickies::test
