#pragma once
// A camera as the capture service sees it: it delivers exposures, each with
// the metadata the loop needs (seq, exposure time, what the projector showed)
// and its pixels, valid only during the callback. Backends: sim (frames
// rendered by stickies-rig-sim) and aravis (GigE Vision / USB3 Vision).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "stickies/frame_t.hpp"
#include "support/lcm_node.h"
#include "util/channels.h"
#include "util/config.h"

namespace stickies::capture {

struct CapturedFrame {
  const frame_t* meta = nullptr;  ///< seq, times, pattern, projector corners (pixel fields unused)
  const uint8_t* pixels = nullptr;
  int width = 0, height = 0, stride = 0;
};

class CameraBackend {
 public:
  using Sink = std::function<void(const CapturedFrame&)>;
  virtual ~CameraBackend() = default;
  /// Delivers frames to `sink` from inside spin().
  virtual void start(Sink sink) = 0;
  /// Waits up to `timeout_ms` for frames and delivers them.
  virtual void spin(int timeout_ms) = 0;
  /// After the sink has copied the pixels: were they intact? (false: drop)
  virtual bool stillValid() = 0;
  virtual std::string describe() const = 0;
  virtual uint64_t dropped() const = 0;
};

/// The backend named by capture.backend; ConfigError for an unknown one.
std::unique_ptr<CameraBackend> makeCameraBackend(const Config& capture_section, support::LcmEndpoint& lcm,
                                                 const Channels& channels);

// One factory per backend (backend_factory.cpp picks by name).
std::unique_ptr<CameraBackend> makeSimCamera(const Config& capture_section, support::LcmEndpoint& lcm,
                                             const Channels& channels);
std::unique_ptr<CameraBackend> makeAravisCamera(const Config& capture_section, support::LcmEndpoint& lcm,
                                                const Channels& channels);

}  // namespace stickies::capture
