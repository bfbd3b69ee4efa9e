#pragma once
// Re-initialisation after a tracking loss (DESIGN sec. 8): one explicit
// state machine, owned by one supervisor of the loop.
//
//   INIT(0) --templates of the start-up init--> TRACKING
//   TRACKING --loss--> LOST --at once--> INIT(1)
//   INIT(n) --templates answering request n--> TRACKING
//   INIT(n) --attempt_timeout_s without an answer--> INIT(n+1)
//   INIT(n) --fail_after_s since LOST--> FAILED (the owner enters SAFE)
//   any state but FAILED --user request--> INIT(1)
//   any state but FAILED --takeover (another host's owner was lost)--> INIT(1)
//
// Loss: the fiducial tracker's detector says LOST, or `lost_after_frames`
// consecutive frames came back untracked (surface or fiducial failed, or no
// surface) while TRACKING. Frames that are neutral (skipped: not a fiducial
// frame, dropped by the transport) neither count nor reset the count; but
// `stall_frames` frames of any kind without a tracked one is a loss too (a
// blanked projector shows no fiducial: every frame is "skipped").
//
// Every INIT(n) is a new request id; a reply (templates) carrying another
// id is late or foreign and is ignored, so a slow answer to attempt n-1
// never ends attempt n with stale templates. Ids start at `id_base` (the
// owner's start time in us * 1000), so they increase across restarts of the
// owner too.
//
// Where the init frames are shown: odd attempts where the fiducial was last
// tracked (the surface was there a moment ago), even attempts at the
// configured rectangle (where a user puts the sheet back); with no good quad
// yet, always at the rectangle. "Where the fiducial was" is taken
// `lost_after_frames` good frames before the loss (the frames just before it
// are often already wrong: a 30 mm jump dragged the fiducial 57 px off
// before the detector said LOST), as the configured
// rectangle's size centred on that quad, kept inside the projector image:
// an axis-aligned marker, because the initialiser's corners are measured
// there (0.14 px), and a marker drawn into the tracked quad itself came out
// 2 px off in the loop (docs/supervision.md).
//
// Time is the loop's own (camera seq / camera fps, see FrameReport), so
// the machine is exact in lock-step runs and testable without a wall clock.
#include <algorithm>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>

#include "geometry/quad.h"

namespace stickies::supervision {

enum class ReinitState : uint8_t { kInit, kTracking, kLost, kFailed };
std::string_view toString(ReinitState s);

struct ReinitConfig {
  int lost_after_frames = 8;        ///< consecutive untracked frames while TRACKING -> LOST
  int stall_frames = 40;            ///< frames of any kind without a tracked one while TRACKING -> LOST
  double attempt_timeout_s = 0.1;   ///< loop time per attempt before a new request (and rectangle)
  double fail_after_s = 5.0;        ///< loop time from LOST to FAILED; 0 = never fail
  double startup_fail_after_s = 0;  ///< the same for the start-up init; 0 = never fail
  Quad rect{};                      ///< configured init rectangle, projector px
  double projector_width = 1024, projector_height = 768;  ///< px, to keep the moved rectangle inside
  bool reacquire = true;            ///< attempts after a loss may re-acquire (ReinitAction::reacquire)
};

/// What one fiducial-tracker answer says about frame `seq`.
struct FrameReport {
  enum class Kind : uint8_t { kTracked, kUntracked, kNeutral };
  int64_t seq = -1;
  double time_s = 0;            ///< loop time of the frame (seq / camera fps)
  Kind kind = Kind::kNeutral;
  bool detector_lost = false;   ///< the loss detector's verdict
  bool suspect = false;         ///< the loss detector doubts this frame (not a good quad)
  int64_t templates_id = -1;
  Quad projector_corners{};     ///< where the fiducial was drawn (valid when kTracked)
};

/// An instruction for the owner: show the init frames at `rect`, tagged
/// `request_id`; or give up (FAILED). `reacquire`: the attempt may find the
/// last initialisation's surface again instead (after a loss; not after a
/// user's request, which asks for a new placement).
struct ReinitAction {
  enum class Kind : uint8_t { kNone, kRequestInit, kFailed };
  Kind kind = Kind::kNone;
  int64_t request_id = -1;
  Quad rect{};
  std::string why;
  bool reacquire = false;
};

class ReinitMachine {
 public:
  ReinitMachine(const ReinitConfig& cfg, int64_t id_base);

  ReinitAction onFrame(const FrameReport& f);
  /// A templates_t (id `templates_id`) answering `request_id` (-1: start-up).
  ReinitAction onTemplates(int64_t templates_id, int64_t request_id);
  /// A user asks for a re-initialisation at loop time `time_s`.
  ReinitAction onUserRequest(double time_s, const std::string& who);
  /// This supervisor takes re-initialisation over from a lost owner at loop
  /// time `time_s`: it never saw the owner's requests, so it cannot tell
  /// which templates are current, and starts an attempt (re-acquisition first).
  ReinitAction onTakeover(double time_s, const std::string& why);
  /// A MODE_INIT request id that another supervisor sent: this machine's
  /// next ids come after it. The trackers ignore a request not newer than
  /// the last they saw, and a supervisor that took over during a network
  /// split made its ids from its takeover time, after those of the owner it
  /// hands back to (docs/multihost.md, "Network split").
  void observeRequestId(int64_t id) { next_id_ = std::max(next_id_, id); }

  ReinitState state() const { return state_; }
  int attempt() const { return attempt_; }           ///< n of INIT(n); 0 = start-up
  int64_t requestId() const { return request_id_; }  ///< -1 before the first request
  int64_t templatesId() const { return templates_id_; }
  const std::string& reason() const { return reason_; }  ///< why the last LOST / FAILED
  int64_t losses() const { return losses_; }
  int64_t recoveries() const { return recoveries_; }
  int64_t ignoredReplies() const { return ignored_; }
  /// Loop time of the last LOST and of the last return to TRACKING.
  double lostAt() const { return lost_at_; }
  double recoveredAt() const { return recovered_at_; }

 private:
  ReinitAction startAttempt(double time_s, int n);
  Quad rectAt(const Quad& where) const;
  ReinitAction lose(double time_s, const std::string& why);

  ReinitConfig cfg_;
  int64_t next_id_;
  ReinitState state_ = ReinitState::kInit;
  int attempt_ = 0;
  int64_t request_id_ = -1, templates_id_ = -1;
  double attempt_started_ = 0, lost_at_ = -1, recovered_at_ = -1, now_ = 0;
  bool started_clock_ = false;
  int untracked_ = 0, since_tracked_ = 0;
  std::deque<Quad> good_;  ///< the last lost_after_frames good quads, oldest first
  std::optional<Quad> last_good_;
  std::string reason_;
  bool user_request_ = false;  ///< the current attempts answer a user's request: a new initialisation
  int64_t losses_ = 0, recoveries_ = 0, ignored_ = 0;
};

}  // namespace stickies::supervision
