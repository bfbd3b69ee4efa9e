#pragma once
// A projector as the projector service drives it. apply() hands over one
// validated command (mode, fiducial corners, content homography, init
// rectangle); the device shows it from its next binary frame on. Backends
// (projector.backend): sim (forwards to stickies-rig-sim), usb (a DMD
// controller board over libusb), window (an ordinary display, for demos).
#include <memory>
#include <string>

#include "device/shown_history.h"

#include "stickies/projector_cmd_t.hpp"
#include "support/lcm_node.h"
#include "util/channels.h"
#include "util/config.h"

namespace stickies::projector {

class ProjectorBackend {
 public:
  virtual ~ProjectorBackend() = default;
  /// False when the device did not take it (logged by the backend).
  virtual bool apply(const projector_cmd_t& cmd) = 0;
  /// Device binary frame counter, -1 when unknown.
  virtual int64_t binaryFrame() const { return -1; }
  /// The oldest device report not taken yet (what it shows, since which
  /// binary frame); false when there is none, or the backend's device does
  /// not report what it shows (the window backend).
  virtual bool takeReport(device::DeviceReport&) { return false; }
  /// Called on every turn of the service loop (at least every 20 ms): device
  /// events, status reads, window redraws. Never blocks for long.
  virtual void poll() {}
  /// The longest the service may wait between poll()s, ms: a device whose
  /// reports arrive outside LCM (the usb board's status) needs them soon,
  /// since a capture mapping exposures waits for them.
  virtual int pollIntervalMs() const { return 20; }
  virtual std::string describe() const = 0;
};

/// The backend named by projector.backend; ConfigError for an unknown one.
std::unique_ptr<ProjectorBackend> makeProjectorBackend(const Config& projector_section, support::LcmEndpoint& lcm,
                                                       const Channels& channels);

// One factory per backend (backend_factory.cpp picks by name).
std::unique_ptr<ProjectorBackend> makeSimProjector(const Config& projector_section, support::LcmEndpoint& lcm,
                                                   const Channels& channels);
std::unique_ptr<ProjectorBackend> makeUsbProjector(const Config& projector_section);
/// lcm / channels: for projector.window.drive_sim (the window also drives rig_sim).
std::unique_ptr<ProjectorBackend> makeWindowProjector(const Config& projector_section, support::LcmEndpoint& lcm,
                                                      const Channels& channels);

/// True in stickies-projector when the config asks for the window backend,
/// which only stickies-projector-window has (services/projector/CMakeLists.txt).
bool needsWindowBinary(const Config& projector_section);
/// Replaces this process by stickies-projector-window from the same folder,
/// with the same argv (and pid). Returns only by throwing std::runtime_error.
[[noreturn]] void execWindowProjector(char** argv);

}  // namespace stickies::projector
