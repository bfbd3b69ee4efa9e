#pragma once
// What the device shows at an exposure it has not reported yet, predicted
// from the commands the projector handed it and the device's sequencing
// rules, and the check of every published prediction against the report
// that comes later. Capture publishes a frame at once when the prediction
// is certain by the rules and waits for the report otherwise (docs/camera.md,
// "Predicted shown states").
//
// Rules (the lock-step device: the virtual rig's projector, which the
// twin's board reports, rig/projector_timeline.h; the board's own pattern
// rules, device/board_sequencer.h):
//   - a loop command of camera frame s is in effect from slot
//     s + effect_slots on (lock-step: its effect is its seq plus the rig's
//     latency, and the rig renders that slot only once it has arrived), and
//     not before; a HOLD changes nothing shown;
//   - commands take effect in the order they were handed over: one not yet
//     in effect means none after it is;
//   - the projector's own commands (seq < 0: a mode request, a watchdog)
//     take effect when the device next renders, which nothing here knows:
//     a state they may have changed is never predicted. The projector
//     announces them before it hands them over and capture handles LCM
//     before it predicts, so one that can be in effect is known here;
//   - TRACK alternates F (even slots of the counter) and ~F across TRACK
//     commands; a predicted mode change starts its sequence as the board
//     does (sequenceStartBinaryFrame).
// Certain means: the newest reported state is in the forward log, no log
// entry after it is missing, every loop command that could be in effect at
// the slot is in the log (the newest loop seq >= slot - effect_slots), none
// of the projector's own commands after it is unreported, and the slot is
// at most `horizon_slots` past the device's last report (a device that
// stopped reporting is never predicted for long).
// A report that contradicts a published prediction (another command, mode
// or pattern: a command the device dropped or applied late), or cannot
// check it (the device's reports of that slot were lost), is counted, and
// no slot is predicted until the reports have gone `fallback_slots` past
// it: frames wait for reports as without prediction.
// Slots and binary frames are the device's counters (int64, never wrapped).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "device/exposure_map.h"
#include "device/shown_history.h"
#include "tracking/frame_pattern.h"

namespace stickies::device {

struct PredictionConfig {
  int binary_per_camera = 6;     ///< binary frames per slot, >= 1
  int effect_slots = 2;          ///< a loop command of frame s is in effect from slot s + this, >= 1
  int horizon_slots = 4;         ///< predict at most this many slots past the last report, >= 1
  int64_t fallback_slots = 400;  ///< after a contradiction: reports only for this many slots, >= 0
};

/// One command the projector handed its device, in order (index 1, 2, ...).
struct ForwardedCommand {
  int64_t index = 0;                 ///< the projector's count of commands handed over, HOLD included
  int64_t seq = kStartupSeq;         ///< projector_cmd_t.seq (device/command_origin.h)
  BoardMode mode = BoardMode::kHold;
  Quad fiducial = zeroQuad();        ///< kTrack: fiducial corners, projector px
};

enum class WaitReason : uint8_t {
  kNone,
  kNoReport,           ///< no reported state to start from
  kFallback,           ///< a contradiction lately: reports only
  kBeyondHorizon,      ///< too far past the device's last report
  kReportsLost,        ///< the newest reported stretch is unreported
  kBaseNotForwarded,   ///< the reported state's command is not in the log (older than it, or ambiguous)
  kLogGap,             ///< a log entry after it is missing (a lost publication)
  kLocalCommand,       ///< one of the projector's own commands after it is not reported yet
  kCommandNotSeen,     ///< a loop command that could be in effect is not in the log yet
  kNoGeometry,         ///< a predicted change to a mode whose geometry the log does not carry (keep last: counters are sized by it)
};
const char* toString(WaitReason r);

struct Prediction {
  bool certain = false;
  WaitReason wait = WaitReason::kNone;  ///< !certain: why the frame waits for the report
  int64_t slot = 0;
  FramePattern pattern = FramePattern::kUnknown;
  ShownEntry entry{};                   ///< certain: the state predicted
};

enum class CheckOutcome : uint8_t { kConfirmed, kContradicted, kUnconfirmable };

class ShownPredictor {
 public:
  explicit ShownPredictor(const PredictionConfig& c = {});

  /// A log entry (duplicates and older indices are ignored; a skipped index is a gap).
  void onForwarded(const ForwardedCommand& c);
  /// The state shown at `slot`, which `h` has not reported yet (mapExposure said kNotYet).
  Prediction predict(const ShownHistory& h, int64_t slot) const;
  /// `p` (certain) was published: to be checked against the report.
  void onPublished(const Prediction& p);
  /// Checks the published predictions `h` now covers; returns how many of
  /// each outcome (indexed by CheckOutcome). A contradiction or an
  /// unconfirmable one starts the fallback.
  std::array<int64_t, 3> check(const ShownHistory& h);

  int64_t predicted() const { return predicted_; }
  int64_t confirmed() const { return confirmed_; }
  int64_t contradicted() const { return contradicted_; }
  int64_t unconfirmable() const { return unconfirmable_; }
  /// Published predictions not checked yet.
  size_t unchecked() const { return published_.size(); }
  /// The report that would be needed after a contradiction (binary frame), -1 none.
  int64_t fallbackUntil() const { return fallback_until_; }

  static constexpr size_t kKeepLog = 64;  ///< commands: > horizon + effect slots of 400 Hz commands

 private:
  PredictionConfig c_;
  std::vector<ForwardedCommand> log_;  ///< in index order, reserved once
  int64_t gap_after_ = 0;              ///< indices <= this may be missing from the log
  std::vector<Prediction> published_;  ///< reserved once
  int64_t fallback_until_ = -1;
  int64_t predicted_ = 0, confirmed_ = 0, contradicted_ = 0, unconfirmable_ = 0;
};

}  // namespace stickies::device
