#include "control/display_timing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stickies::control {
namespace {

constexpr double kSameCornersPx = 1e-6;

bool sameCorners(const Quad& a, const Quad& b) { return maxCornerDistance(a, b) <= kSameCornersPx; }

}  // namespace

DisplayTiming::DisplayTiming(double initial_delay_frames, double forward_us)
    : forward_us_(forward_us), delay_(initial_delay_frames) {
  if (!(initial_delay_frames >= 0.0) || !std::isfinite(initial_delay_frames))
    throw std::invalid_argument("DisplayTiming: initial_delay_frames must be finite and >= 0");
  if (!(forward_us >= 0.0) || !std::isfinite(forward_us))
    throw std::invalid_argument("DisplayTiming: forward_us must be finite and >= 0");
}

void DisplayTiming::resetCommands() {
  for (Sent& s : sent_) s.seq = -1;  // the corners are unread while seq < 0
  last_drawn_cmd_ = -1;
}

void DisplayTiming::restartSeq() {
  resetCommands();
  last_seq_ = -1;
  timed_seq_ = -1;
  timed_utime_ = 0;
}

void DisplayTiming::commanded(int64_t seq, const Quad& corners) {
  if (seq < 0 || !allFinite(corners)) return;
  Sent& s = sent_[static_cast<size_t>(seq % kMaxDelay)];
  s.seq = seq;
  s.corners = corners;
}

int64_t DisplayTiming::commandOf(const Quad& drawn, int64_t newest) const {
  int64_t found = -1;
  for (const Sent& s : sent_) {
    if (s.seq < 0 || s.seq > newest || s.seq <= newest - kMaxDelay || !sameCorners(s.corners, drawn)) continue;
    if (found >= 0) return -1;  // two commands drew the same corners: which one is shown is unknown
    found = s.seq;
  }
  return found;
}

void DisplayTiming::exposed(int64_t seq, int64_t exposure_utime, const Quad& drawn) {
  if (seq <= last_seq_) return;  // late or repeated: the history is by seq
  if (exposure_utime > 0) {
    if (timed_seq_ >= 0 && seq > timed_seq_) {
      const double step = static_cast<double>(exposure_utime - timed_utime_) / static_cast<double>(seq - timed_seq_);
      if (step > 0.0 && std::isfinite(step)) {
        steps_[static_cast<size_t>(next_step_)] = step;
        next_step_ = (next_step_ + 1) % kSamples;
        n_steps_ = std::min(n_steps_ + 1, kSamples);
        std::array<double, kSamples> sorted = steps_;
        std::nth_element(sorted.begin(), sorted.begin() + n_steps_ / 2, sorted.begin() + n_steps_);
        period_us_ = sorted[static_cast<size_t>(n_steps_ / 2)];
      }
    }
    timed_seq_ = seq;
    timed_utime_ = exposure_utime;
  }
  // Commands answer earlier exposures: the one drawn at `seq` answers seq - 1 or older.
  const int64_t cmd = allFinite(drawn) ? commandOf(drawn, seq - 1) : -1;
  if (cmd >= 0 && last_drawn_cmd_ >= 0 && seq == last_seq_ + 1 && cmd > last_drawn_cmd_) {
    samples_[static_cast<size_t>(next_sample_)] = static_cast<double>(seq - cmd) - 0.5;
    next_sample_ = (next_sample_ + 1) % kSamples;
    n_samples_ = std::min(n_samples_ + 1, kSamples);
    double sum = 0.0;
    for (int i = 0; i < n_samples_; ++i) sum += samples_[static_cast<size_t>(i)];
    delay_ = sum / n_samples_;
  }
  last_drawn_cmd_ = cmd;
  last_seq_ = seq;
}

double DisplayTiming::horizonFrames(int64_t exposure_utime, int64_t now_utime) const {
  double effect = delay_;
  if (period_us_ > 0.0 && exposure_utime > 0) {
    const double age = (static_cast<double>(now_utime - exposure_utime) + forward_us_) / period_us_;
    if (std::isfinite(age)) effect = std::max(effect, age);
  }
  return effect + 0.5;
}

}  // namespace stickies::control
