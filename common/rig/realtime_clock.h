#pragma once
// The rig's real-time clock: frame t is due at start + t / camera_fps on the
// monotonic clock.
//
// When a loop command takes effect (camera frames, fractional: the binary
// frames between exposures count): the projector's own delay counts from the
// exposure the command answers, as in lock-step, and a command cannot take
// effect before it reached the device:
//
//   effective = max(seq + latency_frames, arrival + device_latency_us)
//   arrival   = last exposure e + (now - when e was exposed) / period,
//               capped just before exposure e + 1
//
// So a command that comes back within latency_frames of its exposure is
// shown exactly latency_frames after it (the 1.5 frames of the paper's rig),
// and one whose processing took longer is shown from its arrival on: late by
// the excess, visibly. The arrival is measured on the rig's own clock (from
// the exposure it actually made), not on the wall clock's schedule: when
// rendering falls behind the schedule, a schedule-based stamp would put every
// command that many frames into the future and add the rig's lag to the
// loop's latency. The cap: a command arriving after the rig fell a frame
// behind is shown from the next exposure it renders.
//
// It also paces the observer view (a person's view, several camera frames'
// worth of CPU): drawn when it ends before the next camera frame is due,
// else on a later frame, and after `observer_every` frames of waiting drawn
// anyway (at worst half the configured rate). Time is injected (monotonic
// us); nothing here reads a clock.
#include <cstdint>

namespace stickies::rig {

class RealtimeClock {
 public:
  /// `camera_fps` > 0 (Hz), `latency_frames` >= 0 (camera frames from the
  /// answered exposure), `device_latency_us` >= 0 (from the arrival),
  /// `observer_every` >= 0 (0: no observer view).
  RealtimeClock(double camera_fps, double latency_frames, double device_latency_us, int observer_every);

  /// Frame 0 is due at `now_us`.
  void start(int64_t now_us) { start_us_ = now_us; }
  /// When camera frame `frame` is due, monotonic us.
  int64_t dueUs(int64_t frame) const;
  /// Exposure `frame` was made (rendered and published) at `now_us`.
  void exposed(int64_t frame, int64_t now_us) {
    exposed_frame_ = frame;
    exposed_us_ = now_us;
  }
  /// The frame (fractional) at which the loop command answering exposure
  /// `seq` takes effect when it arrives at `now_us` (the rule above).
  double effectiveFrame(int64_t seq, int64_t now_us) const;
  /// Where `now_us` falls on the rig's own clock (the rule's `arrival`,
  /// without the device latency); -1 before the first exposure.
  double arrivalFrame(int64_t now_us) const;
  double latencyFrames() const { return latency_frames_; }
  double framePeriodUs() const { return period_us_; }

  /// Frame `frame` was rendered and it is `now_us`: true when the owed
  /// observer view (if any) fits before the next frame is due (or has
  /// waited observer_every frames). Counts the deferrals.
  bool observerFits(int64_t frame, int64_t now_us);
  /// An observer view took `cost_us` to draw (smoothed into the estimate).
  void observerDrawn(int64_t cost_us);
  double observerCostUs() const { return observer_us_; }
  int64_t observerDeferred() const { return observer_deferred_; }

 private:
  double period_us_;
  double latency_frames_;
  double device_latency_frames_;
  int observer_every_;
  int64_t start_us_ = 0;
  int64_t exposed_frame_ = -1;  ///< the newest exposure made, -1 none yet
  int64_t exposed_us_ = 0;      ///< when it was made, monotonic us
  double observer_us_ = 0.0;  ///< recent observer-view cost, us (smoothed)
  int observer_waited_ = 0;   ///< frames the owed view has waited
  int64_t observer_deferred_ = 0;
};

}  // namespace stickies::rig
