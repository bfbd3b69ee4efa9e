#pragma once
// When the controller's command will be seen, learnt from what the camera
// reports was drawn at each exposure, not assumed as a fixed number of frames
// (docs/control.md, "The horizon in real time").
//
// Units: camera frames (seq) and us (utimes, one clock for exposure and now).
//
// What it learns, per exposure e the controller hears of (fiducial_t: seq e,
// exposure_utime, projector_corners = the fiducial drawn at e):
//   - the frame period: the median over the last kSamples of (exposure_utime
//     difference / seq difference) between consecutive exposures heard, so
//     dropped frames do not bias it (seq, not arrival count) and a stall or a
//     bogus time (<= 0: none, ignored) does not spoil it;
//   - the display delay d: the command answering exposure c (its corners
//     recorded by commanded()) is first drawn at exposure e. When exposure
//     e - 1 was heard too and drew an older command, c took effect in
//     (e - 1, e]: sample e - 0.5 - c. A command is identified by its corners
//     only when exactly one command of the last kMaxDelay frames has them
//     (within 1e-6 px), so a still sheet (repeated corners) gives no sample
//     rather than a wrong one. d = mean of the last kSamples samples (a step
//     in the plant's latency is followed within kSamples commands).
//
// The horizon for the command answering exposure s, computed at now_utime:
//
//   age     = (now_utime - exposure_utime(s)) / period + forward_us / period
//   effect  = max(d, age)          a command that cannot arrive before its
//                                  slot is extrapolated to the one it hits
//   horizon = effect + 0.5         the middle of the frame it stays shown
//
// Before the first delay sample, d = `initial_delay_frames`; before the
// period is known, or for an exposure without a time, the age term is left
// out. Everything is indexed by seq: a dropped frame leaves a gap, a frame
// heard late or twice is ignored.
// No allocation after construction; time is injected.
#include <array>
#include <cstdint>

#include "geometry/quad.h"

namespace stickies::control {

class DisplayTiming {
 public:
  static constexpr int kMaxDelay = 16;  ///< frames a command may take to be drawn (longer: no sample)
  static constexpr int kSamples = 16;   ///< delay samples averaged

  /// `initial_delay_frames` >= 0 (the delay until one is measured),
  /// `forward_us` >= 0 (controller -> device hop after the command is made).
  DisplayTiming(double initial_delay_frames, double forward_us);

  /// Forgets the commands (a new law start); keeps the period and delay.
  void resetCommands();
  /// The camera's count started again (a restarted capture): forgets the
  /// commands and the exposures heard, so the new, lower seqs are not taken
  /// for late ones; keeps the period and delay.
  void restartSeq();
  /// The command answering exposure `seq` drew the fiducial at `corners`.
  void commanded(int64_t seq, const Quad& corners);
  /// Exposure `seq`, made at `exposure_utime`, drew the fiducial at `drawn`.
  /// Older or repeated seqs are ignored.
  void exposed(int64_t seq, int64_t exposure_utime, const Quad& drawn);

  /// Frames from exposure `seq` (made at `exposure_utime`) to the middle of
  /// the frame its command is shown in, the command leaving at `now_utime`.
  double horizonFrames(int64_t exposure_utime, int64_t now_utime) const;

  double delayFrames() const { return delay_; }
  double periodUs() const { return period_us_; }  ///< 0 until two timed exposures were heard
  int samples() const { return n_samples_; }

 private:
  /// The seq of the only recent command with these corners, -1 none or several.
  int64_t commandOf(const Quad& drawn, int64_t newest) const;

  struct Sent {
    int64_t seq = -1;
    Quad corners{};
  };
  double forward_us_;
  std::array<Sent, kMaxDelay> sent_{};  ///< by seq % kMaxDelay
  int64_t last_seq_ = -1;                     ///< newest exposure heard
  int64_t timed_seq_ = -1, timed_utime_ = 0;  ///< newest exposure heard with a time
  int64_t last_drawn_cmd_ = -1;  ///< command drawn at exposure last_seq_, -1 unknown
  double period_us_ = 0.0;
  std::array<double, kSamples> steps_{};  ///< recent period measurements, us per frame
  int n_steps_ = 0, next_step_ = 0;
  std::array<double, kSamples> samples_{};
  int n_samples_ = 0, next_sample_ = 0;
  double delay_;
};

}  // namespace stickies::control
