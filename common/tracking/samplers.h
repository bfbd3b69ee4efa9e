#pragma once
// Sampler policies for esm::align: each warps its input image at the template
// points under the pose P and writes value, gradient w.r.t. the centred
// template coordinates (u, v), and a validity weight (1 inside, 0 outside).
// Gradients come from image-space gradients through the chain rule, so only
// the selected points are touched (no dense warped patch).
#include "tracking/esm.h"
#include "tracking/frame_roi.h"

namespace stickies {

/// Homography in float, with its Jacobian at a point: (x, y) = H(u, v),
/// J = d(x, y)/d(u, v). Returns false when the point maps to infinity or
/// behind the camera (w <= 0).
struct HomographyF {
  float h[9];
  explicit HomographyF(const Mat3& H) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) h[3 * r + c] = static_cast<float>(H(r, c));
  }
  bool map(float u, float v, float& x, float& y, float& dxdu, float& dxdv, float& dydu, float& dydv) const {
    const float W = h[6] * u + h[7] * v + h[8];
    if (!(W > 1e-6f)) return false;
    const float iw = 1.0f / W;
    x = (h[0] * u + h[1] * v + h[2]) * iw;
    y = (h[3] * u + h[4] * v + h[5]) * iw;
    dxdu = (h[0] - x * h[6]) * iw;
    dxdv = (h[1] - x * h[7]) * iw;
    dydu = (h[3] - y * h[6]) * iw;
    dydv = (h[4] - y * h[7]) * iw;
    return true;
  }
};

/// The camera image itself (surface tracking; fiducial tracking at low ambient).
struct CameraSampler {
  const FrameRoi* roi;
  int warp(const Mat3& P, const esm::TemplatePoints& tp, esm::Scratch& s) const;
};

/// The camera image divided by the stored all-off template I- seen through
/// the surface pose (fiducial tracking): lit ~ I+bar/I-bar, unlit ~ 1.
struct NormalisedSampler {
  const FrameRoi* roi;
  const TexelImage* iminus;  ///< I- in surface-template pixels
  Mat3 camera_to_iminus;     ///< camera px -> I- template px (inverse surface pose, then pixel scaling)
  float min_iminus = 2.0f;   ///< darker I- pixels are not divided by (invalid)
  int warp(const Mat3& P, const esm::TemplatePoints& tp, esm::Scratch& s) const;
};

}  // namespace stickies
