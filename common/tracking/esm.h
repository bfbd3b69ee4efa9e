#pragma once
// Efficient second-order minimisation (Benhimane & Malis 2007), written once.
//
// Problem: find the homography P (centred template coordinates -> camera
// pixels) that minimises  sum_p ( a(I(P(p))) - T(p) )^2  over template
// points p, where a() is the photometric model. With P <- P exp(A(x)), ESM
// uses the mean of the template and warped-image gradients,
//     J = 1/2 (grad T + grad (I o P)) * dw/dx,
// which gives second-order convergence with first-order cost:
//     x = -(J^T J)^-1 J^T r.
//
// Policies (small types, as in libcvd's esm.h):
//  - Sampler: warps the input at the template points under P and returns the
//    value and its gradient with respect to the template coordinates
//    (CameraSampler, NormalisedSampler in samplers.h).
//  - Appearance: NoAppearance (a = identity) or UniformGain (a(i) = g i with g
//    chosen each iteration so that the warped mean equals the template mean).
// The warp is SL(3) (geometry/sl3.h). Pixel selection is done by the caller:
// the template points passed in are the selected ones.
//
// Centred template coordinates: the template covers [-1, 1]^2 and the corners
// of the quad are P(-1,-1), P(1,-1), P(1,1), P(-1,1).
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <cstdint>
#include <string_view>
#include <vector>

#include "geometry/homography.h"
#include "geometry/quad.h"

namespace stickies::esm {

constexpr int kMaxIterations = 32;

enum class Status : uint8_t {
  kConverged,      ///< the last update moved the corners less than stop_step_px
  kMaxIterations,  ///< used every iteration; the result is the last estimate
  kDiverged,       ///< the estimate became unusable (singular system, bad quad); corners are the last good ones
  kInvalid,        ///< bad input: too few usable pixels, not-finite or degenerate start
};
std::string_view toString(Status s);

struct Options {
  int max_iterations = 8;       ///< clamped to [1, kMaxIterations]
  double stop_step_px = 1e-3;   ///< corner RMS motion below which iterating stops
  int min_pixels = 32;          ///< fewer valid pixels than this: kInvalid / kDiverged
  QuadLimits limits;            ///< the estimate must stay a valid quad under these
  /// The last `forward_iterations` iterations use the image-only
  /// (forward-compositional) Jacobian. ESM's mean of template and image
  /// gradients converges faster, but its fixed point is not the least-squares
  /// optimum when template and image edges differ in profile (a binary
  /// template against a blurred camera edge): finishing with exact
  /// Gauss-Newton steps removes that bias (docs/tracking.md).
  int forward_iterations = 0;
};

/// Template points, structure of arrays in centred template coordinates.
struct TemplatePoints {
  std::vector<float> u, v;     ///< position
  std::vector<float> t;        ///< template value
  std::vector<float> tgu, tgv; ///< template gradient w.r.t. (u, v)
  int count = 0;
  void reserve(int n);
  void clear() { count = 0; }
  void push(float pu, float pv, float pt, float pgu, float pgv);
};

/// The second image a sampler reads (the divisor of the normalised image):
/// its warped value, gradient w.r.t. (u, v) and validity per point.
struct DivisorBuffers {
  std::vector<float> v, gu, gv, valid;
  Quad sampled_at{};     ///< pose corners (camera px) where v, gu, gv were sampled
  bool fresh = false;    ///< false: sample at the next warp (set by the caller per track call)
  void reserve(int n);
};

/// Per-call scratch, preallocated so that align() does not allocate.
struct Scratch {
  std::vector<float> val, gu, gv, valid;  ///< padded: SIMD kernels store whole vectors
  DivisorBuffers divisor;
  void reserve(int n);
};

struct Result {
  Status status = Status::kInvalid;
  int iterations = 0;               ///< updates applied
  Quad corners{};                   ///< final estimate (camera px)
  Mat3 pose = Mat3::Identity();     ///< centred template -> camera
  std::array<Quad, kMaxIterations + 1> corners_by_iteration{};  ///< [0] = start, [k] = after k updates
  std::array<float, kMaxIterations> step_px{};                   ///< corner RMS motion of update k
  double residual_rms = 0.0;        ///< photometric RMS at the start of the last iteration
  double gain = 1.0;                ///< photometric gain of the last iteration
  int pixels = 0;                   ///< valid pixels in the last iteration
  bool ok() const { return status == Status::kConverged || status == Status::kMaxIterations; }
};

/// Corners of a centred-template pose.
Quad poseCorners(const Mat3& P);
/// Pose whose corners are `corners`; nullopt for a degenerate quad.
std::optional<Mat3> poseFromCorners(const Quad& corners);

struct NoAppearance {
  static constexpr bool kAdapts = false;
};
struct UniformGain {
  static constexpr bool kAdapts = true;
};

/// Accumulates J^T J, J^T r and r^T r over the valid pixels (SIMD kernel).
struct NormalEquations {
  double JtJ[8][8];
  double Jtr[8];
  double rtr;
  int n;
};
/// image_share a: J = (a g grad(I o P) + (1 - a) grad T) dw/dx; 1/2 is ESM,
/// 1 the forward-compositional (image-only) Jacobian.
void accumulateNormalEquations(const TemplatePoints& tp, const Scratch& s, float gain, float image_share,
                               NormalEquations& out);
/// The same, written plainly: the reference the SIMD kernel is tested against.
void accumulateNormalEquationsScalar(const TemplatePoints& tp, const Scratch& s, float gain, float image_share,
                                     NormalEquations& out);

/// The UniformGain policy's gain: sum(valid t) / sum(valid warped), 1 when
/// nothing is valid.
float uniformGain(const TemplatePoints& tp, const Scratch& s);

/// Solves for the increment and applies it; false when the system is singular
/// or the step is not finite.
bool solveIncrement(const NormalEquations& ne, Mat3& pose);

template <class Sampler, class Appearance>
Result align(const TemplatePoints& tp, const Sampler& sampler, const Mat3& start, const Options& opt,
             Scratch& scratch) {
  Result res;
  res.pose = start;
  res.corners = poseCorners(start);
  res.corners_by_iteration.fill(res.corners);
  if (tp.count < opt.min_pixels || checkQuad(res.corners, opt.limits) != QuadStatus::kOk) return res;
  const int iters = std::clamp(opt.max_iterations, 1, kMaxIterations);
  Mat3 pose = start;
  res.status = Status::kMaxIterations;
  for (int k = 0; k < iters; ++k) {
    const int n = sampler.warp(pose, tp, scratch);
    if (n < opt.min_pixels) {
      res.status = k == 0 ? Status::kInvalid : Status::kDiverged;
      break;
    }
    float gain = 1.0f;
    if constexpr (Appearance::kAdapts) {
      gain = uniformGain(tp, scratch);
    }
    NormalEquations ne;
    const bool forward = k >= iters - opt.forward_iterations;
    accumulateNormalEquations(tp, scratch, gain, forward ? 1.0f : 0.5f, ne);
    res.residual_rms = std::sqrt(ne.rtr / std::max(ne.n, 1));
    res.gain = gain;
    res.pixels = ne.n;
    Mat3 next = pose;
    if (!solveIncrement(ne, next)) {
      res.status = Status::kDiverged;
      break;
    }
    const Quad c = poseCorners(next);
    if (checkQuad(c, opt.limits) != QuadStatus::kOk) {
      res.status = Status::kDiverged;
      break;
    }
    res.step_px[k] = static_cast<float>(cornerRms(c, res.corners));
    pose = next;
    res.pose = pose;
    res.corners = c;
    res.iterations = k + 1;
    for (int j = k + 1; j <= kMaxIterations; ++j) res.corners_by_iteration[j] = c;
    if (res.step_px[k] < opt.stop_step_px) {
      res.status = Status::kConverged;
      break;
    }
  }
  return res;
}

}  // namespace stickies::esm
