#pragma once
// The loop's LCM channel names, from the config (DESIGN sec. 2:
// "channel names and the LCM URL come from the config, never hard-coded").
// Pure: no LCM here, so every service and tool can share it.
//
//   lcm:
//     channels: { frame: STICKIES_FRAME, truth: MY_TRUTH, ... }
//
// A key under lcm.channels that is not one of the names below is a
// ConfigError naming the file and the key; so is an empty name or two
// logical channels sharing one name.
#include <string>
#include <utility>
#include <vector>

#include "util/config.h"

namespace stickies {

struct Channels {
  std::string frame = "STICKIES_FRAME";
  std::string surface = "STICKIES_SURFACE";
  std::string fiducial = "STICKIES_FIDUCIAL";
  std::string templates = "STICKIES_TEMPLATES";
  std::string projector_cmd = "STICKIES_PROJECTOR_CMD";
  std::string sim_projector = "STICKIES_SIM_PROJECTOR";
  std::string sim_projector_status = "STICKIES_SIM_PROJECTOR_STATUS";  ///< the simulated device's status (rig_sim -> projector)
  std::string projector_state = "STICKIES_PROJECTOR_STATE";
  std::string truth = "STICKIES_TRUTH";
  std::string heartbeat = "STICKIES_HEARTBEAT";
  std::string tracking_status = "STICKIES_TRACKING_STATUS";
  std::string mode = "STICKIES_MODE";
  std::string run = "STICKIES_RUN";
  std::string observer = "STICKIES_OBSERVER";
  std::string frame_record = "STICKIES_FRAME_RECORD";
  std::string sim_camera = "STICKIES_SIM_CAMERA";
  std::string supervisor = "STICKIES_SUPERVISOR";
  /// Re-initialisation requests of users (`stickies-supervisor --reinit`)
  /// to the supervisor that owns the re-init state machine; only that one
  /// publishes on `mode`.
  std::string mode_request = "STICKIES_MODE_REQUEST";
  /// A person's start / stop / restart of one service (`stickies-supervisor --stop NAME`).
  std::string supervisor_request = "STICKIES_SUPERVISOR_REQUEST";
  /// Clock exchanges between the supervisors of two hosts (clock_sync_t) and their estimates (clock_offset_t).
  std::string clock_sync = "STICKIES_CLOCK_SYNC";
  std::string clock_offset = "STICKIES_CLOCK_OFFSET";

  /// (config key, member) for every channel, in the order above.
  static const std::vector<std::pair<const char*, std::string Channels::*>>& table();
};

/// Channels from root["lcm"]["channels"] (missing keys keep their defaults).
Channels parseChannels(const Config& root);

}  // namespace stickies
