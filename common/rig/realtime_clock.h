#pragma once
// The rig's real-time clock: frame t is due at start + t / camera_fps on the
// monotonic clock, and a loop command takes effect on the rig's own clock
// (the next frame it renders) plus the device latency. The rig's own clock,
// not the arrival's wall-clock time: when rendering falls behind the wall
// clock, a wall-clock stamp would put every command that many frames into
// the future and add the rig's lag to the loop's latency.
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
  /// `camera_fps` > 0 (Hz), `device_latency_us` >= 0, `observer_every` >= 0 (0: no observer view).
  RealtimeClock(double camera_fps, double device_latency_us, int observer_every);

  /// Frame 0 is due at `now_us`.
  void start(int64_t now_us) { start_us_ = now_us; }
  /// When camera frame `frame` is due, monotonic us.
  int64_t dueUs(int64_t frame) const;
  /// The frame (fractional) at which a loop command arriving while
  /// `next_frame` is the next to render takes effect.
  double effectiveFrame(int64_t next_frame) const;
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
  double device_latency_frames_;
  int observer_every_;
  int64_t start_us_ = 0;
  double observer_us_ = 0.0;  ///< recent observer-view cost, us (smoothed)
  int observer_waited_ = 0;   ///< frames the owed view has waited
  int64_t observer_deferred_ = 0;
};

}  // namespace stickies::rig
