#pragma once
// capture.aravis: how the Aravis backend opens, configures and streams a
// GigE Vision / USB3 Vision camera, and where each frame's F/~F flag comes
// from. Every key is optional; docs/camera.md documents them. A bad value or
// an unknown key is a ConfigError naming the file and the key.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "util/config.h"

namespace stickies::capture {

enum class TriggerMode { kHardware, kSoftware, kFreeRun };
enum class PatternSource { kProjectorState, kLineStatus, kSim };

struct AravisConfig {
  /// "" = the first camera found (discovery on every interface); else a
  /// device id, serial number, user id, MAC or IP address. Tests use an IP
  /// address: opening by address sends nothing but to that address.
  std::string device;
  int width = 640, height = 480;      ///< px, after binning
  int offset_x = 0, offset_y = 0;     ///< px
  int binning = 1;                    ///< 1 = off; same factor in x and y
  double exposure_us = 400.0;         ///< ExposureTime (the paper: 400 us)
  double gain = 16.0;                 ///< Gain, in the camera's units (the paper: 16)
  TriggerMode trigger = TriggerMode::kHardware;
  std::string trigger_source = "Line1";   ///< hardware: TriggerSource
  double software_trigger_hz = 0.0;   ///< software: the backend fires TriggerSoftware at this rate; 0 = someone else does
  double frame_rate_hz = 0.0;         ///< free_run: AcquisitionFrameRate, 0 = leave as it is
  /// GenICam feature overrides, applied in order after the settings above:
  /// name -> value (bool, integer, float, enumeration/string, or "!execute"
  /// for a command).
  std::vector<std::pair<std::string, std::string>> features;
  int buffers = 32;                   ///< stream buffers, preallocated
  /// Aravis' stream thread: "normal", "high" (nice -10) or "realtime"
  /// (SCHED_FIFO 10, through rtkit when not root); a failure is logged, not fatal.
  std::string stream_priority = "normal";
  // GigE Vision stream
  int packet_size = 0;                ///< bytes; 0 = negotiate (arv_camera_gv_auto_packet_size)
  bool socket_buffer_fixed = true;    ///< fixed size (else Aravis sizes it per frame)
  int socket_buffer_bytes = 4 << 20;
  bool packet_resend = true;
  int packet_timeout_us = 20000;      ///< before a missing packet is asked again
  int frame_retention_us = 100000;    ///< an incomplete frame is given up after this
  /// The packet socket (AF_PACKET) fast path: "auto" disables it when run as
  /// root (measured here: as root it loses frames on loopback), "on", "off".
  std::string packet_socket = "auto";
  // Failure handling
  int frame_timeout_ms = 1000;        ///< no frame this long while streaming: log, probe the device
  double reconnect_initial_s = 0.2;   ///< backoff after a failed open, doubled per failure
  double reconnect_max_s = 5.0;
  // What the projector showed
  PatternSource pattern_source = PatternSource::kProjectorState;
  int binary_per_camera = 6;          ///< projector_state: binary frames per camera frame (fiducial every Nth)
  double binary_fps = 2400.0;         ///< projector_state: the DMD's binary frame rate, Hz
  /// projector_state: an exposure's fiducial slot from the frame counter
  /// (frame id - 1 + slot_offset: the camera counts the board's triggers),
  /// its time stamp, or both (they must agree; common/device/exposure_map.h).
  enum class SlotFrom : uint8_t { kCounter, kTime, kBoth };
  SlotFrom slot_from = SlotFrom::kTime;
  int64_t slot_offset = 0;            ///< projector_state: slot of frame id 1
  double max_slot_disagreement = 0.5; ///< projector_state, slot_from both: slots
  int report_wait_ms = 20;            ///< projector_state: wait this long for the device to report an exposure's slot
  /// projector_state: publish an exposure the device has not reported yet
  /// from the projector's forward log when that is certain by the lock-step
  /// device's rules (common/device/shown_prediction.h); off = always wait.
  bool predict = false;
  int predict_effect_slots = 2;       ///< a loop command of frame s is shown from slot s + this (ceil of rig.latency_frames)
  int predict_horizon_slots = 4;      ///< predict at most this many slots past the last report
  int predict_fallback_slots = 400;   ///< after a contradicted prediction: wait for reports this many slots
  std::string line_chunk = "ChunkLineStatusAll";  ///< line_status: chunk feature carrying the lines
  int line_bit = 2;                   ///< line_status: bit of the F/~F line (set = F)
  int sim_match_wait_ms = 20;         ///< sim: wait this long for rig_sim's metadata of a frame
};

AravisConfig parseAravisConfig(const Config& capture_section);
/// ConfigError (naming capture.aravis.projector_state.predict.rule) when the
/// lock-step prediction rule is asked for in a real-time loop: a device on
/// the wall clock applies a command when it arrives, which that rule cannot
/// know, so frames would go out labelled with states never shown.
void requireLockstepForPrediction(const Config& root);

const char* toString(TriggerMode m);
const char* toString(PatternSource s);

}  // namespace stickies::capture
