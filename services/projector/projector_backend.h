#pragma once
// A projector as the projector service drives it. apply() hands over one
// validated command (mode, fiducial corners, content homography, init
// rectangle); the device shows it from its next binary frame on. Backends:
// sim (forwards to stickies-rig-sim); USB DMD board and window with the
// devices issue.
#include <memory>
#include <string>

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
  virtual std::string describe() const = 0;
};

std::unique_ptr<ProjectorBackend> makeProjectorBackend(const Config& projector_section, svc::LcmEndpoint& lcm,
                                                       const Channels& channels);

}  // namespace stickies::projector
