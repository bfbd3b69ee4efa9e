#pragma once
// What the virtual projector shows at each camera exposure, given the
// commands it has received and when each takes effect.
//
// Time is counted in camera frames: frame t is exposed at t / camera_fps.
// A command carries the seq of the camera frame it descends from and takes
// effect at frame `effective` (fractional): lock-step uses seq + latency
// (the simulated arrival), real time the arrival on the wall clock plus the
// device latency. The projector's own commands (seq < 0) never take effect
// before a loop command that arrived earlier (a device applies what it is
// sent in order): their effective frame is raised to the last pending one's.
// The state during exposure t is the
// latest command with effective <= t (HOLD keeps the state but still counts
// as arrived).
//
// Lock-step gate: frame t may be rendered once every command that is due
// before its exposure has arrived, i.e. every seq s with s + latency <= t.
// The pipeline answers every frame with one command (HOLD when it has nothing
// new), so the gate only waits when a peer is slow or dead; markTimedOut()
// lets the rig go on without it (the rig counts those).
#include <cstdint>
#include <vector>

#include "device/command_origin.h"
#include "geometry/homography.h"
#include "geometry/quad.h"
#include "tracking/frame_pattern.h"

namespace stickies::rig {

enum class ProjectorMode : uint8_t { kBlank, kInit, kTrack };

struct ProjectorCommand {
  int64_t seq = device::kStartupSeq;  ///< camera frame it descends from, or its origin (device/command_origin.h)
  bool hold = false;         ///< no change, only "this frame was answered"
  ProjectorMode mode = ProjectorMode::kBlank;
  Quad fiducial{};           ///< kTrack: fiducial corners, projector px
  Mat3 content_h = Mat3::Identity();  ///< kTrack: content unit square -> projector px
  bool content_hidden = false;        ///< kTrack: the fiducial only, no content
  Quad init_rect{};          ///< kInit: where the init frames go, projector px
};

struct ShownState {
  ProjectorMode mode = ProjectorMode::kBlank;
  Quad fiducial{};
  Mat3 content_h = Mat3::Identity();
  bool content_hidden = false;   ///< kTrack: the fiducial only, the content slots dark
  Quad init_rect{};
  int64_t cmd_seq = device::kStartupSeq;  ///< seq of the command in effect (kStartupSeq: none yet, or the start-up state)
  int64_t mode_since = 0;        ///< first exposure shown in this mode (init frames cycle from here)
  int64_t cmd_since = 0;         ///< first exposure shown with the command cmd_seq
};

class ProjectorTimeline {
 public:
  /// `latency_frames` > 0: lock-step effect delay and gate.
  explicit ProjectorTimeline(double latency_frames);

  /// Records a command that takes effect at frame `effective`. Commands with
  /// a seq older than the gate window are still applied; duplicates of a
  /// seq already seen are ignored (false).
  bool add(const ProjectorCommand& c, double effective);
  /// Lock-step: adds with effective = seq + latency.
  bool addLockstep(const ProjectorCommand& c) { return add(c, static_cast<double>(c.seq) + latency_); }

  /// The state during exposure of `frame` (non-decreasing frames).
  const ShownState& at(int64_t frame) { return atTime(static_cast<double>(frame)); }
  /// The state shown at time `frame` (camera frames, fractional: the
  /// binary frames between exposures); non-decreasing times, mixed freely
  /// with at(). mode_since is the first exposure at or after the change.
  const ShownState& atTime(double frame);

  /// Lock-step gate for `frame`: every loop seq s with s + latency <= frame arrived (or timed out).
  bool ready(int64_t frame);
  /// Gives up on the missing commands due before `frame`; returns how many.
  int markTimedOut(int64_t frame);
  /// Highest seq s that must have arrived before `frame` (-1 if none).
  int64_t dueSeq(int64_t frame) const;

  int64_t timedOut() const { return timed_out_; }
  int64_t received() const { return received_; }
  double latencyFrames() const { return latency_; }

 private:
  struct Pending {
    ProjectorCommand cmd;
    double effective;
  };
  bool arrived(int64_t seq) const;
  void setArrived(int64_t seq);
  double latency_;
  std::vector<Pending> pending_;     ///< sorted by effective, then arrival
  std::vector<int64_t> window_;      ///< arrival marks: window_[s % size] == s
  int64_t gate_done_ = -1;           ///< every seq <= this has arrived or timed out
  ShownState state_;
  int64_t last_frame_ = -1;
  int64_t timed_out_ = 0, received_ = 0;
};

/// The pattern shown at an exposure in the given state: F / ~F alternate by
/// frame parity in kTrack; kInit cycles WHITE, BLACK, ARUCO, ARUCO_INV from
/// mode_since; kBlank is BLANK.
FramePattern patternAt(const ShownState& s, int64_t frame);

}  // namespace stickies::rig
