#pragma once
// What initialisation leaves for tracking: the all-on (I+) and all-off (I-)
// appearance of the surface quad, sampled into an N x N template, and their
// means I+bar, I-bar (8-bit units).
#include <optional>

#include <opencv2/core.hpp>

#include "geometry/homography.h"
#include "tracking/esm.h"

namespace stickies {

struct TrackingTemplates {
  cv::Mat iplus;    ///< CV_32FC1, N x N, sampled from the WHITE capture
  cv::Mat iminus;   ///< CV_32FC1, N x N, sampled from the BLACK capture
  /// The same at `kDivisorScale` times the resolution: the fiducial tracker
  /// divides the camera image by these, and at 112 px the I- template is
  /// coarser than the camera sees the quad (~140 px), which leaves texture
  /// residue in the normalised image (docs/tracking.md).
  cv::Mat iplus_fine, iminus_fine;
  static constexpr int kDivisorScale = 2;
  double iplus_mean = 0.0;
  double iminus_mean = 0.0;
  Quad surface_corners{};  ///< where they were sampled (camera px)
  bool valid() const;
};

/// Maps template pixel coordinates (x, y in [0, n)) to centred template
/// coordinates in [-1, 1] (pixel centres at 2(x+0.5)/n - 1).
Mat3 templatePixelToCentred(int n);

/// Samples `image` (CV_8UC1) over `corners` into an n x n float template
/// (bilinear). nullopt for an empty or wrongly typed image or a bad quad.
std::optional<cv::Mat> sampleQuad(const cv::Mat& image, const Quad& corners, int n);

/// I+ from `white`, I- from `black`, both over `corners`.
std::optional<TrackingTemplates> makeTemplates(const cv::Mat& white, const cv::Mat& black, const Quad& corners, int n);
/// The same with I+ over `white_corners` and I- over `black_corners` (where
/// the sheet points under `corners` were when a moving sheet was captured);
/// surface_corners = `corners`.
std::optional<TrackingTemplates> makeTemplates(const cv::Mat& white, const Quad& white_corners, const cv::Mat& black,
                                               const Quad& black_corners, const Quad& corners, int n);

/// Every pixel of the square template `t` (CV_32FC1) as ESM points: centred
/// coordinates, value, central-difference gradient w.r.t. (u, v).
void templatePointsFromImage(const cv::Mat& t, esm::TemplatePoints& tp);

}  // namespace stickies
