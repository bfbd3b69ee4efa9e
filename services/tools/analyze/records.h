#pragma once
// What the analysis keeps of each message: one record type per message
// kind, joined per camera frame seq into a FrameRecord whose members are
// empty until that message arrives. Only the first message of a kind for a
// seq is kept (a later one is a repeat); the exception is the TRACK flags of
// projector_cmd_t, which are ORed over every command answering the frame.
// Times are the publishers' utimes (us); corners are px, TL TR BR BL.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace stickies::analyze {

class FrameImages;

/// truth_t: what the rig rendered (ground truth, simulator only).
struct TruthRecord {
  int64_t sim_time_us = -1, exposure_utime = 0;
  int8_t pattern = -1;
  int64_t cmd_seq = -1;  ///< the projector command shown at this exposure
  bool surface_valid = false, fiducial_valid = false;
  double surface[4][2]{}, fiducial[4][2]{};  ///< camera px
  double alignment_rms_px = -1;              ///< < 0: not measurable
};

/// frame_t on the control channel: the capture of the frame.
struct CaptureRecord {
  int64_t exposure_utime = 0, publish_utime = 0, sim_time_us = -1;
  int8_t pattern = -1;
};

/// surface_t: the surface tracker's answer.
struct SurfaceRecord {
  int8_t status = -1;
  int64_t input_utime = 0, publish_utime = 0;
  double corners[4][2]{};
  bool tracked() const;
  /// TRACKED or INIT_OK: the corners are a surface.
  bool hasCorners() const;
};

/// fiducial_t: the fiducial tracker's answer.
struct FiducialRecord {
  int8_t status = -1, tracking_state = -1;
  bool converged = false;
  int64_t input_utime = 0, publish_utime = 0;
  double corners[4][2]{}, surface_corners[4][2]{};
  bool tracked() const;
};

/// projector_cmd_t on the controller's channel.
struct CommandRecord {
  int64_t exposure_utime = 0, input_utime = 0, publish_utime = 0, forward_utime = 0;
};

/// The projector's forward of a command: its sim_projector copy or its
/// projector_state_t (cmd_* fields).
struct ForwardRecord {
  int64_t exposure_utime = 0, forward_utime = 0;
};

/// Every message that descends from one camera frame.
struct FrameRecord {
  std::optional<TruthRecord> truth;
  std::optional<CaptureRecord> capture;
  std::optional<SurfaceRecord> surface;
  std::optional<FiducialRecord> fiducial;
  std::optional<CommandRecord> command;  ///< the first command answering this frame
  /// Over every command answering this frame: a TRACK with its content shown
  /// / with its content hidden (the fiducial only: no content, a gap).
  bool track_shown = false, track_hidden = false;
  std::optional<ForwardRecord> sim_forward;    ///< sim_projector copy
  std::optional<ForwardRecord> state_forward;  ///< projector_state_t

  /// The pattern the frame was exposed under: truth's, else the capture's; -1 unknown.
  int8_t pattern() const;
};

/// truth_t.shown_*: one command's display interval (the alignment as a
/// person sees it, over every binary frame it was shown).
struct ShownRecord {
  int32_t binary_frames = 0;
  double rms = -1, max = -1;  ///< px; < 0: not measured
};

/// One heartbeat, for the per-service resource table.
struct BeatRecord {
  int64_t utime = 0, progress = 0, last_seq = -1, heap_allocs = -1, cpu_us = 0;
  int32_t pid = 0, rss_kb = -1;
  int8_t state = 0;
};

/// templates_t of an initialisation (not a resume).
struct TemplatesRecord {
  int64_t id = 0, seq = 0;
};

/// Messages received on one channel, and how many of them were malformed.
/// A supervisor's last estimate of another host's clock (clock_offset_t).
struct ClockOffsetRecord {
  int64_t offset_us = 0;       ///< the peer's clock minus the estimating host's
  int64_t error_bound_us = 0;
  int32_t samples = 0;
};

struct ChannelCount {
  int64_t count = 0, malformed = 0;
};

/// Everything the analysis collects over a run.
struct RunRecords {
  std::map<std::string, ChannelCount> received;  ///< by channel name
  std::map<int64_t, FrameRecord> frames;      ///< by camera frame seq
  std::map<int64_t, ShownRecord> shown;       ///< by command seq
  std::vector<TemplatesRecord> templates;     ///< in arrival order
  int64_t resumes = 0;     ///< templates republished with resume = true
  int64_t reacquired = 0;  ///< initialisations that re-acquired the last surface
  std::map<std::string, std::vector<BeatRecord>> beats;  ///< by service name, in arrival order
  std::map<std::string, std::string> service_hosts;  ///< service -> host, from the supervisors' status
  std::map<std::pair<std::string, std::string>, ClockOffsetRecord> clock_offsets;  ///< (host, peer) -> the last estimate
  FrameImages* images = nullptr;  ///< observer and recorded camera pixels (not owned)
};

}  // namespace stickies::analyze
