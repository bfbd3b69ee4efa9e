#pragma once
// The controller's decisions without LCM: what it answers to each
// STICKIES_FIDUCIAL, given the STICKIES_TEMPLATES and STICKIES_MODE seen so
// far (main.cpp wires it to LCM; tests/fuzz and tests/loop feed it garbage).
//   - after an initialisation (templates of that frame): TRACK with the
//     fiducial at the init rectangle, where the marker was shown;
//   - a tracked frame: H_pc from the tracked fiducial corners (camera) and
//     where they were drawn (projector), goal = H_pc(surface corners), next
//     corners from the control law, content homography to them: TRACK;
//   - templates republished after a restart (resume = true): the first
//     tracked frame with them restarts the law from where that fiducial was
//     drawn, then as above;
//   - anything else (init, lost, untracked, degenerate geometry): HOLD, so
//     the projector keeps the last good state and lock-step peers go on.
// Nothing non-finite or degenerate is ever commanded in TRACK.
#include <cstdint>
#include <memory>

#include "control/corner_controller.h"
#include "geometry/quad.h"
#include "stickies/fiducial_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/projector_cmd_t.hpp"
#include "stickies/templates_t.hpp"

namespace stickies::control {

class ControllerLogic {
 public:
  /// `limits`: the projector image a commanded quad must stay inside.
  ControllerLogic(const ControllerConfig& config, const QuadLimits& limits);

  void onMode(const mode_t& m);
  void onTemplates(const templates_t& m);
  /// The command answering `f` (every field but the utimes, which the
  /// service fills in when it publishes).
  const projector_cmd_t& onFiducial(const fiducial_t& f);

  const CornerController& law() const { return *ctl_; }
  int64_t tracked() const { return tracked_; }
  int64_t heldBad() const { return held_bad_; }

 private:
  const projector_cmd_t& command(int8_t mode, const Quad& corners, const Quad& goal);

  struct Start {
    int64_t id = -1, seq = -1;
    Quad rect{};
    int64_t request_id = -1;
  };
  std::unique_ptr<CornerController> ctl_;
  QuadLimits limits_;
  projector_cmd_t cmd_{};
  Start start_;
  bool tracking_ = false;
  int64_t templates_id_ = -1;
  int64_t latest_request_ = -1;  ///< newest MODE_INIT request id seen
  int64_t resume_id_ = -1;       ///< templates republished for a resume, until the first tracked frame
  Quad commanded_{};
  int64_t last_update_seq_ = -1, tracked_ = 0, held_bad_ = 0;
};

}  // namespace stickies::control
