#pragma once
// Hangs found by progress, at frame rate (docs/supervision.md, "Hangs").
//
// Heartbeats (0.5 s by default) find a hung stage in about a second. A
// pipeline stage answers its input message by message: the surface tracker
// every STICKIES_FRAME with a STICKIES_SURFACE, the fiducial tracker every
// surface with a fiducial, and so on. So a stage whose input keeps arriving
// while it answers nothing is stuck, and that shows within a few frame
// periods. Answering nothing is not proof, though: a stage can also be
// starved of CPU on a busy machine, or busy with a long initialisation, and
// killing a healthy tracker costs more than a hang does. The process's own
// state therefore decides:
//
//   suspect  >= hang_inputs inputs arrived since its last output, and the
//            oldest of them is >= hang_after_s old;
//   hung     suspect, and the process is stopped (SIGSTOP, state T/t), or it
//            sleeps (S/D) and has used no CPU since the suspicion began,
//            confirmed by a second sample >= confirm_s later;
//   not hung while it runs or waits for a CPU (R), or its CPU time moves:
//            the suspicion starts over from that sample, and the heartbeat
//            rules (slow, but blind to CPU) remain.
//
// Time is whatever the owner passes (seconds, monotonic), so tests drive it
// without a clock or processes.
#include <cstdint>
#include <string>
#include <vector>

namespace stickies::supervision {

struct ProgressWatchConfig {
  int hang_inputs = 8;        ///< unanswered inputs before a stage is suspect
  double hang_after_s = 0.03; ///< age of the oldest unanswered input, s
  double confirm_s = 0.008;   ///< between two samples of a sleeping stage, s
};

/// What /proc says about the stage's process at one instant.
struct ProcSample {
  enum class State : uint8_t { kRunning, kSleeping, kStopped, kGone };
  State state = State::kGone;
  int64_t cpu_ns = -1;  ///< time on a CPU so far (/proc/PID/schedstat), -1 unknown
};

class ProgressWatch {
 public:
  explicit ProgressWatch(const ProgressWatchConfig& cfg);

  /// A stage to watch; returns its index.
  size_t addStage(std::string name);
  void onInput(size_t stage, double t_s);
  void onOutput(size_t stage, double t_s);
  /// The stage's process was (re)started: nothing is owed yet.
  void reset(size_t stage);

  /// True when the owner should sample the stage's process now.
  bool needsSample(size_t stage, double t_s) const;
  /// Feeds a sample taken at `t_s`; returns "" or why the stage is hung.
  std::string onSample(size_t stage, double t_s, const ProcSample& s);

  const ProgressWatchConfig& config() const { return cfg_; }
  size_t stages() const { return st_.size(); }

 private:
  struct Stage {
    std::string name;
    int unanswered = 0;          ///< inputs since the last output
    double first_unanswered = 0; ///< when the oldest of them came
    bool sampled = false;        ///< a first sample of this suspicion was taken
    double sampled_at = 0;
    int64_t cpu_ns = -1;
  };
  ProgressWatchConfig cfg_;
  std::vector<Stage> st_;
};

}  // namespace stickies::supervision
