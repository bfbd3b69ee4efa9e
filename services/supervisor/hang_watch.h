#pragma once
// The supervisor's frame-rate hang detection: wires ProgressWatch
// (common/supervision/progress_watch.h) to the pipeline's channels and to
// /proc. Each pipeline stage is known by its service name and the channel
// pair it answers:
//   capture          STICKIES_SIM_CAMERA -> STICKIES_FRAME   (sim backend only)
//   surface_tracker  STICKIES_FRAME      -> STICKIES_SURFACE
//   fiducial_tracker STICKIES_SURFACE    -> STICKIES_FIDUCIAL
//   controller       STICKIES_FIDUCIAL   -> STICKIES_PROJECTOR_CMD
//   projector        STICKIES_PROJECTOR_CMD -> STICKIES_PROJECTOR_STATE
// (channel names as configured). A service of another name is not watched;
// the heartbeat rules still are. Messages are counted, not decoded: udpm
// delivers every message of the group to this process anyway.
#include <sys/types.h>

#include <map>
#include <string>
#include <vector>

#include "supervision/proc_sample.h"
#include "supervision/progress_watch.h"
#include "support/lcm_node.h"
#include "util/channels.h"

namespace stickies::supervisor {

struct HangWatchSettings {
  supervision::ProgressWatchConfig watch;
  /// capture answers STICKIES_SIM_CAMERA only with capture.backend: sim; an
  /// Aravis camera's frames arrive outside LCM, so capture is not watched.
  bool capture_reads_sim_camera = true;
  /// False when frames travel on the bulk URL (transport.mode inline): then
  /// neither capture's answers nor the surface tracker's inputs are heard,
  /// and those two stages are left to the heartbeat rules.
  bool frames_on_control = true;
};

using supervision::ProcStat;
using supervision::readProcStat;
using supervision::sampleProcess;

class HangWatch {
 public:
  /// Watches those of `services` that are pipeline stages.
  HangWatch(const HangWatchSettings& settings, const std::vector<std::string>& services,
            support::LcmEndpoint& lcm, const Channels& ch);
  /// A (re)started process owes nothing yet.
  void reset(const std::string& service);
  /// "" or why `service` (process `pid`) is hung; samples /proc only when
  /// the stage is suspect.
  std::string check(const std::string& service, pid_t pid);
  size_t watched() const { return watch_.stages(); }

 private:
  double now() const;
  supervision::ProgressWatch watch_;
  std::map<std::string, size_t> stage_;
  struct Role {
    size_t stage;
    bool input;
  };
  std::map<std::string, std::vector<Role>> roles_;  ///< channel -> what it is to which stage
};

}  // namespace stickies::supervisor
