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
// Diverged: final > initial. Converged: final < 1.0 px (surface), < 1.5 px
// (fiducial). Curves average the non-diverged trials; fiducial figures count
// only trials whose surface did not diverge.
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
/// (pixel selection + gain). refined (ours): proposed, then the mask is placed
/// again at the fiducial just found and both trackers run once more (twice
/// the tracking work); its surface curves hold both passes end to end
/// (2 x iterations + 1 values).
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

/// Per-iteration statistics of one tracker over the trials of one condition.
struct CurveStats {
  int trials = 0;              ///< trials counted (fiducial: surface did not diverge)
  double converged = 0.0;      ///< fraction of `trials`
  double converged_of_all = 0.0;  ///< fiducial: converged trials / all trials of the condition
  double diverged = 0.0;
  double final_rms_median = 0.0;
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

/// Statistics of per-trial RMS curves (each iterations+1 long).
CurveStats summarise(const std::vector<std::vector<double>>& curves, double converged_px);

}  // namespace stickies::eval
