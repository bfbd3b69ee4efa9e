#pragma once
// Where a frame's time goes on the aravis path, stage by stage, from six
// host-clock stamps (us since the epoch) per delivered frame:
//
//   device       the camera's time stamp of the frame, only when the device
//                clock is the host's (the sim bridge's camera stamps the
//                rig's exposure in host time; a PTP-synchronised camera);
//                else 0 and the camera stage is unknown
//   first        Aravis received the frame's first packet (its leader)
//   done         Aravis received the last packet and queued the buffer
//   popped       the backend's spin() took the buffer from the stream
//   mapped       what the projector showed is known (or given up on)
//   published    the sink (the capture service: copy into the ring, publish
//                STICKIES_FRAME) returned
//
// Stages: camera (device -> first: what the camera takes before it sends;
// for the sim bridge the rig's announcement, the bridge and its trigger),
// transfer (first -> done: the wire; 300 KB take ~2.5 ms at 1 Gb/s),
// wake (done -> popped), map (popped -> mapped: waiting for the report of
// what the projector showed), publish (mapped -> published). "ours" =
// done -> published: what the host adds after the last packet, the part a
// faster camera or link cannot remove.
//
// Kept for the last kCapacity frames (preallocated: no allocation on the
// frame path); summarised at exit and by the bench.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace stickies::capture {

struct FrameStamps {
  int64_t device_utime = 0;  ///< 0 = the camera sent no time stamp
  int64_t first_utime = 0;
  int64_t done_utime = 0;    ///< 0 = unknown (taken as popped)
  int64_t popped_utime = 0;
  int64_t mapped_utime = 0;
  int64_t published_utime = 0;
};

/// CLOCK_REALTIME, us, as Aravis stamps packets (g_get_real_time): without
/// the test clock offset support::nowUtime() may add.
int64_t stampUtime();

enum class LatencyStage : uint8_t { kCamera, kTransfer, kWake, kMap, kPublish, kOurs, kCount };
const char* toString(LatencyStage s);

/// Stage durations of one frame, us; NaN where a stamp is missing.
std::array<double, static_cast<size_t>(LatencyStage::kCount)> stageDurations(const FrameStamps& s);

class LatencyStages {
 public:
  static constexpr size_t kCapacity = 1 << 16;
  LatencyStages();
  void record(const FrameStamps& s);
  size_t frames() const { return n_; }
  /// The q-percentile (0..1) of a stage over the frames kept, us (NaN: none).
  double percentileUs(LatencyStage stage, double q) const;
  /// One line: "camera p50/p99 a/b us, transfer ..., ours ...".
  std::string summary() const;

 private:
  std::array<std::vector<float>, static_cast<size_t>(LatencyStage::kCount)> us_;
  size_t n_ = 0;  ///< frames recorded (the ring holds the last kCapacity)
};

}  // namespace stickies::capture
