#pragma once
// The chessboard-like fiducial F and its complement ~F.
//
// The pattern lives in quad-normalised coordinates (s, t) in [0,1]^2, whose
// corners (0,0), (1,0), (1,1), (0,1) are the *fiducial corners*: the control
// points that the controller drives onto the surface corners. A layout is the
// list of grid-line positions (the same on both axes); the cells between them
// alternate, cell (0,0) lit in F. Outside the outermost lines nothing is lit.
//
// Default: lines {0, 1/6, 1/2, 5/6, 1}, a 4x4 board whose outer ring is half
// as wide as the inner cells. Edges are what position the fiducial, so two of
// the three interior lines per axis sit close to the periphery of the content
// quad (1/6 from it) as the paper asks, while the inner cells stay large
// enough that the eroded white cells still hold many pixels for the surface
// tracker. Lit area is exactly half for F and for ~F. See docs/fiducial.md.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/quad.h"

namespace stickies {

enum class Polarity : uint8_t { kF = 0, kNotF = 1 };
inline Polarity opposite(Polarity p) { return p == Polarity::kF ? Polarity::kNotF : Polarity::kF; }

class FiducialLayout {
 public:
  FiducialLayout();  ///< the default layout above
  /// Ascending line positions, at least 3 (2 cells per axis); throws
  /// std::invalid_argument otherwise (configuration time, not per frame).
  explicit FiducialLayout(std::vector<double> lines);

  const std::vector<double>& lines() const { return lines_; }
  int cells() const { return static_cast<int>(lines_.size()) - 1; }

  /// Is (s, t) lit under this polarity?
  bool lit(double s, double t, Polarity p) const;
  /// Lit, and at least (es, et) away from every cell border (an eroded cell).
  bool litEroded(double s, double t, Polarity p, double es, double et) const;

  /// Renders the pattern mapped onto `corners` (projector pixels) into `out`
  /// (CV_8UC1, 255 lit, 0 unlit), leaving pixels outside the pattern as they
  /// are. Pixel centres are sampled (a DMD is binary).
  void renderInto(cv::Mat& out, const Quad& corners, Polarity p) const;

  /// Area-sampled template of size n x n over the quad, CV_32FC1, with values
  /// `lit_value` / `unlit_value`, blurred by a Gaussian of `blur_sigma` template
  /// px (0: none) to widen the basin of convergence of the alignment.
  cv::Mat makeTemplate(int n, Polarity p, float lit_value, float unlit_value, double blur_sigma) const;

 private:
  int cellIndex(double x) const;  ///< -1 outside
  std::vector<double> lines_;
};

}  // namespace stickies
