#pragma once
// The paper's section 5 on synthetic captures (DESIGN sec. 10).
//
// Dataset per texture (rendered by the virtual rig at the sheet's rest pose):
// ground-truth surface corners and H~pc; for each sigma_f, `captures` images
// of F and of ~F whose fiducial corners are the surface corners displaced by
// N(0, sigma_f^2) (mapped through H~pc to the projector); `captures` all-on
// and all-off images.
// Trial: I+ / I- from one random all-on / all-off capture at the true quad;
// a random fiducial capture; start = truth + N(0, sigma_s^2); surface
// tracking for `iterations`, then fiducial tracking from the surface
// estimate (the loop's previous fiducial sat on the surface). The surface
// tracker's pixel mask is the fiducial placed at the start estimate.
// Metrics per trial: RMS of the four corner errors after every iteration.
// Diverged: final > initial, or the tracker bailed out (ESM status invalid or
// diverged: the loop drops such a result, whatever corners it holds).
// Converged: final < 1.0 px (surface), < 1.5 px (fiducial), and no bail-out.
// Convergence frequencies divide by all trials of the condition, as the paper
// does; the fiducial is not tracked when the surface diverged, and such a
// trial counts as not converged. The fiducial's frequency over the trials
// whose surface did not diverge is kept as a second figure
// (converged_given_surface). Curves average the non-diverged trials (fiducial:
// where neither tracker diverged, the paper's Fig. 11).
// No-interference rows: tracking on another all-on capture, surface only.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "rig/rig_config.h"
#include "tracking/fiducial_tracker.h"
#include "tracking/surface_tracker.h"

namespace stickies::eval {

/// baseline: plain ESM, all pixels, no gain. proposed: the paper's method
/// (pixel selection + gain). refined (ours): two passes: proposed, then the
/// fiducial is tracked from that surface estimate, the mask is placed at the
/// fiducial found and the surface is tracked again from its first estimate
/// (then the fiducial, as for every method): twice the tracking work; its
/// surface curves hold both passes end to end (2 x iterations + 1 values).
/// A refined trial is a bail-out when either surface pass bails out; when the
/// intermediate fiducial bails out the second pass is skipped and the first
/// pass's estimate stands.
enum class Method : uint8_t { kBaseline, kProposed, kRefined };
const char* toString(Method m);
std::optional<Method> parseMethod(const std::string& s);

struct TextureSpec {
  std::string name, path;
};

struct Protocol {
  std::vector<TextureSpec> textures;
  std::vector<double> sigma_f{1, 2, 4, 8};
  std::vector<double> sigma_s{1, 2, 4, 8};
  std::vector<Method> methods{Method::kBaseline, Method::kProposed};
  int trials = 100;
  int captures = 100;
  int iterations = 15;
  bool interference = true;      ///< fiducial rows
  bool no_interference = true;   ///< all-on rows
  uint64_t seed = 1;
  int threads = 1;
  double surface_converged_px = 1.0;
  double fiducial_converged_px = 1.5;
  SurfaceTrackerConfig surface;    ///< method flags and iterations are set per method
  FiducialTrackerConfig fiducial;
};

/// One tracker's outcome in one trial.
struct TrialCurve {
  std::vector<double> rms;  ///< corner RMS after every iteration, [0] = start
  bool bailed_out = false;  ///< ESM stopped with status invalid / diverged
};

/// The RMS curve of a tracker result against `truth`; a result that is not
/// ok() (esm::Result::ok) is a bail-out.
TrialCurve trialCurve(const esm::Result& r, const Quad& truth, int iterations);

/// One trial of a condition: the surface's outcome and, with interference,
/// the fiducial's (nullopt when the surface diverged: not tracked).
struct Trial {
  TrialCurve surface;
  std::optional<TrialCurve> fiducial;
};

/// Per-iteration statistics of one tracker over the trials of one condition.
struct CurveStats {
  int trials = 0;              ///< all trials of the condition: the denominator of converged, diverged
  int tracked = 0;             ///< trials in which this tracker ran (fiducial: the surface did not diverge)
  double converged = 0.0;      ///< converged / trials (a trial not tracked is not converged)
  double converged_given_surface = 0.0;  ///< converged / tracked (fiducial: given the surface did not diverge)
  double diverged = 0.0;       ///< diverged or bailed out / trials (not tracked: not counted)
  double bailed_out = 0.0;     ///< bailed out / trials
  double final_rms_median = 0.0;  ///< over the tracked trials, a bail-out counting as +inf
  std::vector<double> rms_by_iteration;  ///< mean over non-diverged trials, iterations + 1 values (refined surface: 2 x iterations + 1)
};

struct ResultRow {
  Method method;
  std::string texture;
  std::string polarity;        ///< "F", "~F" or "none"
  bool interference;
  double sigma_f;              ///< NaN for no-interference rows
  double sigma_s;
  int trials;
  CurveStats surface;
  std::optional<CurveStats> fiducial;
};

/// Called after every finished condition: (done, total, row).
using Progress = std::function<void(int, int, const ResultRow&)>;

/// Runs the protocol. `rig` is the rig section (camera placement, lighting,
/// noise...) with the texture replaced per TextureSpec. Throws ConfigError /
/// std::runtime_error for unusable input (missing texture, content off the
/// image), before any trial runs.
std::vector<ResultRow> run(const Protocol& p, const rig::RigConfig& rig, const Progress& progress = {});

/// Statistics of per-trial curves (each the same length) of the trials in
/// which the tracker ran, out of `trials` trials (curves.size() when 0).
CurveStats summarise(const std::vector<TrialCurve>& curves, double converged_px, int trials = 0);

/// The surface and (with interference) fiducial statistics of one
/// condition's trials: every frequency over all of `trials`.
struct ConditionStats {
  CurveStats surface;
  std::optional<CurveStats> fiducial;
};
ConditionStats summariseCondition(const std::vector<Trial>& trials, bool interference, double surface_converged_px,
                                  double fiducial_converged_px);

}  // namespace stickies::eval
