#pragma once
// Sampler policies for esm::align: each warps its input image at the template
// points under the pose P and writes value, gradient w.r.t. the centred
// template coordinates (u, v), and a validity weight (1 inside, 0 outside).
// Gradients come from image-space gradients through the chain rule, so only
// the selected points are touched (no dense warped patch). The heavy passes
// are the SIMD kernels of sampler_kernels.h.
#include "tracking/esm.h"
#include "tracking/frame_roi.h"

namespace stickies {

/// The camera image itself (surface tracking; fiducial tracking at low ambient).
struct CameraSampler {
  const FrameRoi* roi;
  int warp(const Mat3& P, const esm::TemplatePoints& tp, esm::Scratch& s) const;
};

/// The camera image divided by a stored template M seen through the surface
/// pose (fiducial tracking). M is I- (lit ~ I+bar/I-bar, unlit ~ 1), or I+ in
/// the low-ambient fallback.
struct NormalisedSampler {
  const FrameRoi* roi;
  const TexelImage* divisor;  ///< M in surface-template pixels
  Mat3 camera_to_divisor;     ///< camera px -> M template px (inverse surface pose, then pixel scaling)
  float divisor_mean = 0.0f;      ///< mean of M
  bool weight_by_divisor = true;  ///< inverse-variance weights (M / mean M)^2; false: uniform
  float min_divisor = 2.0f;       ///< darker divisor pixels are not divided by (invalid)
  /// The divisor is sampled again only when the pose's corners moved more than
  /// this (camera px RMS) since it was last sampled; 0 = every iteration.
  /// The pose is fixed in the surface's frame, so late ESM iterations (moves
  /// of hundredths of a pixel) reuse it.
  double resample_px = 0.0;
  int warp(const Mat3& P, const esm::TemplatePoints& tp, esm::Scratch& s) const;
};

}  // namespace stickies
