#pragma once
// Corner controllers: from the goal corners and the corners shown, the next
// fiducial corners to command, once per camera frame (docs/control.md).
//
// Units: projector pixels for every corner; time in camera frames (400 Hz).
// Corner order: TL, TR, BR, BL (geometry/quad.h). Each of the 4 corners, and
// each of its 2 coordinates, is controlled independently with the same law.
//
// The plant. The command c_t computed from frame t is drawn from t + L on
// (L = latency in camera frames, 1 < L <= 2 on the paper's rig), so that the
// corners shown in frame s are y_s = c_j for the latest j with j + L <= s: an
// integrator (next = current + u) with dead time, y_{t+2} = c_t for L = 1.5.
//
// type "paper" (Kagami & Hashimoto 2019, "Tracking Control"): Smith predictor
// around a PD law, plant model = pure integrator, k = modelled dead time:
//
//   e_t = y_d(t) - y_t - sum_{n=1..k} u_{t-n}
//   u_t = Kp e_t + Kd (e_t - e_{t-1}) / g_t        g_t = frames since last update
//   c_t = c_{t-1} + clamp(u_t, max_step_px * g_t)
//
//   y_d goal, y shown, u the corner step (px/frame), c the command. The in-flight
//   sum counts the steps commanded in the last k camera frames (frames lost
//   contributed no step). The derivative is taken per frame. Paper values
//   k = 1, Kp = 0.15, Kd = 4.0. Implemented literally; with our plant model
//   these gains are unstable (a pole at z = -4.1), so the clamp is what keeps
//   the output bounded: see docs/control.md.
//
// type "predictive": the goal is predicted at the frame the command will be
// visible and commanded directly (absolute, not incremental):
//
//   p(tau) = weighted least-squares polynomial of degree `degree` (default 3)
//            fitted to the finite goals of the last `window` frames (default
//            24) at their frame times tau_i <= 0 (tau = 0 now), weights
//            1 - (tau_i / window)^2 (`tapered`, default) or 1
//   c_t    = p(0) + clamp(p(h) - p(0), max_lead_px)        h = horizon_frames
//   c_t    = c_{t-1} + clamp(c_t - c_{t-1}, max_step_px * g_t)
//
//   The shown corners are known exactly (reported, not measured) and the
//   projector draws what it is told, so there is no plant error for feedback to
//   remove: the error left is the goal's prediction error plus its noise.
//   Absolute commands also make a lost command harmless (the next replaces it).
//   Goals older than `window` frames are dropped (after a long gap the fit
//   restarts from the new goals).
//
// Preconditions: frames_since_last >= 1 (smaller values are treated as 1).
// Non-finite input (goal, or shown for "paper"): the last command is returned
// unchanged, the state is not touched and status() says kHeldNonFinite. Outputs
// are always finite once reset() was given finite corners. update() does not
// allocate.
#include <memory>
#include <optional>
#include <string>

#include "geometry/quad.h"
#include "util/config.h"

namespace stickies::control {

/// How the last update() (or reset()) went.
enum class ControlStatus {
  kOk,
  kClamped,        ///< a step or lead clamp limited the command
  kHeldNonFinite,  ///< a non-finite input: the previous command was held
};
const char* toString(ControlStatus s);

struct ControllerConfig {
  std::string type = "paper";  ///< "paper" | "predictive"
  // paper
  int k = 1;           ///< modelled dead time (frames), 0..kMaxK
  double kp = 0.15;    ///< dimensionless gain on the position error (px/frame per px)
  double kd = 4.0;     ///< gain on the per-frame change of the error
  // predictive
  double horizon_frames = 2.0;  ///< frames from the goal's frame to the frame the command is seen
  /// Learn the horizon from when commands are drawn and how late each is made
  /// (control/display_timing.h); horizon_frames - 0.5 is then the delay until
  /// one is measured. The controller service turns it on in real time.
  bool learn_horizon = false;
  int degree = 3;               ///< polynomial degree of the goal model, 0..3
  int window = 24;              ///< goals in the fit (frames), degree+1 .. kMaxWindow
  bool tapered = true;          ///< weights 1 - (age/window)^2 instead of uniform
  double max_lead_px = 30.0;    ///< |p(h) - p(0)| per corner
  // both
  double max_step_px = 80.0;    ///< |c_t - c_{t-1}| per corner and frame
  // When the content may be shown (services/controller/controller_logic.h; not the law)
  // (camera px, max over the corners)
  bool hide_content = true;     ///< hide the content while tracking is not trusted (false: always show it)
  double hide_drift_px = 2.0;   ///< untracked frames: hide once the sheet's speed x frames held exceeds this
  double show_within_px = 1.5;  ///< hidden content returns when the fiducial is seen this close to the sheet
  double hide_misaligned_px = 4.0;  ///< a tracked frame whose fiducial is seen this far off the sheet hides it
  // Frame order (services/controller/controller_logic.h; not the law)
  /// A frame more than this many frames before the newest one used is a new
  /// seq origin (the camera's count restarted), not a late frame: 1..1e9.
  int seq_restart_frames = 100;
};

constexpr int kMaxK = 8;
constexpr int kMaxWindow = 64;

/// Reads a controller section: keys type, k, kp, kd, horizon_frames, learn_horizon, degree,
/// window, tapered, max_lead_px, max_step_px, hide_content, hide_drift_px,
/// show_within_px, hide_misaligned_px, seq_restart_frames (all optional). Every bad value and every
/// unknown key -> ConfigError "file: path.key: ...".
ControllerConfig parseControllerConfig(const Config& section);

class CornerController {
 public:
  virtual ~CornerController() = default;
  /// Start from the corners now shown (forgets all history).
  virtual void reset(const Quad& shown) = 0;
  /// The next corners to command, from the goal y_d(t), the corners shown in
  /// frame t and the camera frames since the previous update (1 normally).
  virtual Quad update(const Quad& goal, const Quad& shown, int frames_since_last) = 0;
  virtual const char* name() const = 0;
  /// "predictive": predict to `frames` (finite, in [0, 10]) from the next
  /// update on, instead of horizon_frames (the display delay learnt in real
  /// time, control/display_timing.h). "paper" models whole frames of dead
  /// time (k) and ignores it.
  virtual void setHorizonFrames(double /*frames*/) {}
  ControlStatus status() const { return status_; }

 protected:
  ControlStatus status_ = ControlStatus::kOk;
};

/// Throws std::invalid_argument for an unknown type or out-of-range sizes and
/// limits (parseControllerConfig has already rejected those for configs read
/// from a file).
std::unique_ptr<CornerController> makeController(const ControllerConfig& config);

/// H_pc from the 4 tracked fiducial corners (camera px) to where they were
/// drawn (projector px), then the goal = H_pc(surface corners in the camera).
/// nullopt when H_pc is degenerate or any value is non-finite.
std::optional<Quad> goalCorners(const Quad& fiducial_cam, const Quad& fiducial_proj, const Quad& surface_cam);

}  // namespace stickies::control
