#pragma once
// A pipeline service's outage in lock-step, on the simulated clock
// (rig.outage): the sheet moves on while the service is away, for a fixed
// number of frames, so that lock-step shows what a user meets after a crash
// or a hang, and shows it the same way every run.
//
// Without it the lock-step gate waits for every command, so a dead service
// stops the simulated world: the sheet stands still until it is back.
//
// The schedule, with F = at_frame and D = frames (D >= 1):
//   t <  F      kNormal:   the usual gate (every command due has arrived).
//   t == F      kFreeze:   first every command up to seq F-1 (the pipeline
//               is idle, so what the victim handled is the same every run),
//               then the victim is frozen (SIGSTOP): it answers nothing, as
//               a dead or hung process; then frame F renders as kOutage.
//   F < t < F+D kOutage:   no command gate (none can come); the frame renders
//               once the victim's upstream stage answered frame t-2, the
//               gate's depth, so the live stages see every frame in order.
//   t == F+D    kTakeover: the upstream stage's answer of frame t-1 (so the
//               poses the supervisor resumes from are complete), then
//               SIGKILL, then the supervisor's own takeover (a promoted
//               spare or a restart) is awaited with the simulated clock
//               stopped: its first heartbeat and the resume templates. The
//               commands that can no longer come are given up, and the frame
//               renders through the usual gate. Commands answering the
//               outage's frames that still come are dropped.
//   t >  F+D    kNormal.
// So a kill -9 is modelled by D = the takeover time in frames, a SIGSTOP by
// D = detection + takeover. The supervisor must not replace the frozen
// victim by itself within the outage (its hang rules run on the wall
// clock): the loop tests turn them off; a replacement heard early is
// counted (earlyReplacement) and the run is then not deterministic.
//
// The victim runs on the rig's host: rig_sim signals the pid of its latest
// heartbeat.
//
// Pure schedule: frames in, phases and seqs out; no clock, no signals.
#include <cstdint>
#include <optional>
#include <string>

namespace stickies::rig {

/// The pipeline stages in order; each answers every input with one message of the same seq.
enum class PipelineStage : uint8_t { kCapture, kSurfaceTracker, kFiducialTracker, kController, kProjector };

/// The service name (supervisor `services:` name) of a stage, and back (nullopt: not a pipeline stage).
const char* serviceName(PipelineStage s);
std::optional<PipelineStage> stageOfService(const std::string& name);

struct OutageConfig {
  std::string service;    ///< the victim, a pipeline service; "" = no outage
  int64_t at_frame = -1;  ///< F: frozen just before this frame renders, >= 1
  int64_t frames = 0;     ///< D: frames rendered while it is away, >= 1
  bool enabled() const { return !service.empty(); }
};

class LockstepOutage {
 public:
  enum class Phase : uint8_t { kNormal, kFreeze, kOutage, kTakeover };

  /// Throws std::invalid_argument for a service that is not a pipeline
  /// stage, at_frame < 1 or frames < 1 (when enabled).
  explicit LockstepOutage(OutageConfig c);

  bool enabled() const { return c_.enabled(); }
  const OutageConfig& config() const { return c_; }
  PipelineStage victim() const { return victim_; }
  /// The stage before the victim, whose answers pace the outage frames;
  /// nullopt for capture (nothing runs upstream of it but the rig).
  std::optional<PipelineStage> pacingStage() const;

  /// After kFreeze, kOutage and kTakeover only once frozen() was called:
  /// a victim that could not be stopped leaves the usual gate on.
  Phase phase(int64_t frame) const;
  /// kFreeze: commands up to this seq must have arrived before the freeze.
  int64_t drainSeq() const { return c_.at_frame - 1; }
  /// kOutage / kTakeover: the seq the pacing stage must have answered before `frame` renders.
  int64_t pacingSeq(int64_t frame) const;

  /// A loop command answering a frame rendered while the victim was away
  /// (F <= seq < F+D): none can come in time; one that comes late (a
  /// promoted spare handling what queued up while it waited) arrives at a
  /// wall-clock moment, so the rig drops it to stay deterministic.
  bool answersOutageFrame(int64_t seq) const {
    return frozen_pid_ > 0 && seq >= c_.at_frame && seq < c_.at_frame + c_.frames;
  }

  /// A heartbeat of the victim's name from `pid` while it is frozen (kFreeze
  /// done, takeover not begun) whose pid is not the frozen one: the
  /// supervisor replaced it within the outage. Returns true when it counts.
  bool onVictimHeartbeat(int32_t pid);
  void frozen(int32_t pid) { frozen_pid_ = pid, away_ = true; }
  void takeoverBegun() { away_ = false; }
  int32_t frozenPid() const { return frozen_pid_; }
  int64_t earlyReplacements() const { return early_; }

 private:
  OutageConfig c_;
  PipelineStage victim_ = PipelineStage::kCapture;
  int32_t frozen_pid_ = 0;
  bool away_ = false;
  int64_t early_ = 0;
};

}  // namespace stickies::rig
