#pragma once
// Files of an evaluation run: summary.json, the CSVs
// behind every curve (rms_surface.csv, rms_fiducial.csv, convergence.csv)
// and report.md with the headline table. The figures are drawn from the
// CSVs by scripts/plot_eval.py.
#include <string>
#include <vector>

#include "eval/protocol.h"

namespace stickies::eval {

void writeOutputs(const std::string& dir, const Protocol& p, const std::vector<ResultRow>& rows, double seconds);

/// Mean of a row statistic over textures and polarities, for the headline
/// table: rows matching (method, interference, sigma_f, sigma_s). The
/// given-surface frequency pools the rows (converged / tracked trials); the
/// median is the mean over the rows in which some trial tracked the fiducial
/// (NaN when none did).
struct Headline {
  double surface_converged = 0;
  double fiducial_converged = 0;                ///< over all trials (the paper's figure)
  double fiducial_converged_given_surface = 0;  ///< over the trials whose surface did not diverge (pooled)
  double fiducial_median = 0;  ///< mean of the rows' medians (over their tracked trials)
  int rows = 0, median_rows = 0;
};
Headline headline(const std::vector<ResultRow>& rows, Method m, bool interference, double sigma_f, double sigma_s);

}  // namespace stickies::eval
