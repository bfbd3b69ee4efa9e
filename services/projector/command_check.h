#pragma once
// What the projector refuses to show: a command is checked before any
// backend sees it. checkCommand is pure (tests feed it garbage); CommandGate
// adds the checks that need the past (corner speed, request ids) and counts
// every rejection by reason for projector_state_t.
#include <array>
#include <cstdint>
#include <string>

#include "geometry/quad.h"
#include "stickies/projector_cmd_t.hpp"

namespace stickies::projector {

struct CommandLimits {
  double width_px = 1024, height_px = 768;  ///< projector image
  double margin_px = 0.0;                   ///< how far a corner may lie outside it
  double min_area_px2 = 100.0;
  /// Condition number of the content homography after normalising both sides
  /// (unit square and fiducial quad to centroid 0, mean radius sqrt 2): 1 for
  /// a square, large for a quad squashed towards a line or a point.
  /// 0 = off. Projector config: projector.max_condition.
  double max_condition = 50.0;
  /// Largest move of any fiducial corner between consecutive TRACK commands,
  /// projector px per camera frame (seq difference, at least 1, at most
  /// max_step_frames). 0 = off. Projector config: projector.max_corner_step_px.
  double max_corner_step_px = 40.0;
  int64_t max_step_frames = 20;
};

/// Empty when `cmd` may be shown, else why not (geometry and conditioning only).
std::string checkCommand(const projector_cmd_t& cmd, const CommandLimits& limits);

/// Condition number of the normalised content homography (see max_condition);
/// infinity when it is singular or not finite.
double contentCondition(const projector_cmd_t& cmd);

enum class Reject : int { kGeometry = 0, kConditioning, kSpeed, kRequest, kCount };
const char* rejectName(Reject r);

/// The projector's gate: checkCommand plus
///  - speed: a TRACK after a TRACK may move each corner at most
///    max_corner_step_px per camera frame; the first TRACK after an INIT,
///    a BLANK or a start, and a TRACK answering the current request id
///    (the controller's first command after re-initialisation), may jump;
///  - requests: an INIT command on STICKIES_PROJECTOR_CMD lights up init
///    patterns the loop did not ask for and is accepted only with the
///    supervisor's current request id (the newest mode_t request the
///    projector saw). The controller sends only TRACK and HOLD. BLANK is
///    always accepted: it is the safe state (SAFE and the watchdog use it).
class CommandGate {
 public:
  explicit CommandGate(const CommandLimits& limits) : limits_(limits) {}
  const CommandLimits& limits() const { return limits_; }

  /// A mode_t request of the supervisor (STICKIES_MODE) was seen.
  void noteRequest(int64_t request_id);
  int64_t currentRequest() const { return request_id_; }

  /// Empty when `cmd` may go to the backend; else why not (counted).
  std::string check(const projector_cmd_t& cmd);
  /// `cmd` reached the backend (whatever its source): the speed reference.
  void applied(const projector_cmd_t& cmd);

  int64_t rejected(Reject r) const { return counts_[static_cast<int>(r)]; }
  int64_t rejectedTotal() const;
  /// The largest accepted corner step per frame and condition number seen
  /// (how close the loop comes to the limits; logged at exit).
  double maxStepSeen() const { return max_step_seen_; }
  double maxConditionSeen() const { return max_condition_seen_; }

 private:
  std::string reject(Reject r, std::string why);
  CommandLimits limits_;
  std::array<int64_t, static_cast<int>(Reject::kCount)> counts_{};
  int64_t request_id_ = -1;
  bool have_track_ = false;  ///< the last mode applied is TRACK (HOLD keeps it)
  double last_corners_[4][2] = {};
  int64_t last_seq_ = -1;
  double max_step_seen_ = 0, max_condition_seen_ = 0;
};

}  // namespace stickies::projector
