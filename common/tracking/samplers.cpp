#include "tracking/samplers.h"

#include <algorithm>

#include "tracking/sampler_kernels.h"

namespace stickies {
namespace {

// Row-major float copy of P moved into texel coordinates of an image whose
// origin is at (x0, y0) of the camera image.
void toTexelHomography(const Mat3& P, double x0, double y0, float* h) {
  Mat3 Pr = P;
  Pr.row(0) -= x0 * P.row(2);
  Pr.row(1) -= y0 * P.row(2);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) h[3 * r + c] = static_cast<float>(Pr(r, c));
}

}  // namespace

int CameraSampler::warp(const Mat3& P, const esm::TemplatePoints& tp, esm::Scratch& s) const {
  float h[9];
  toTexelHomography(P, roi->x0(), roi->y0(), h);
  return warpAndBlend(h, tp.u.data(), tp.v.data(), tp.count, roi->texels(), roi->width(), roi->height(), s.val.data(),
                      s.gu.data(), s.gv.data(), s.valid.data());
}

int NormalisedSampler::warp(const Mat3& P, const esm::TemplatePoints& tp, esm::Scratch& s) const {
  float h[9], g[9];
  toTexelHomography(P, roi->x0(), roi->y0(), h);
  toTexelHomography(camera_to_divisor * P, 0.0, 0.0, g);
  esm::DivisorBuffers& m = s.divisor;
  warpAndBlend(h, tp.u.data(), tp.v.data(), tp.count, roi->texels(), roi->width(), roi->height(), s.val.data(),
               s.gu.data(), s.gv.data(), s.valid.data());
  const Quad corners = esm::poseCorners(P);
  if (!m.fresh || cornerRms(corners, m.sampled_at) > resample_px) {
    warpAndBlend(g, tp.u.data(), tp.v.data(), tp.count, divisor->texels.data(), divisor->width, divisor->height,
                 m.v.data(), m.gu.data(), m.gv.data(), m.valid.data());
    m.sampled_at = corners;
    m.fresh = true;
  }
  int n = 0;
  const float lo = min_divisor;
  const float inv_mean = divisor_mean > 0.0f ? 1.0f / divisor_mean : 0.0f;
  const bool weighted = weight_by_divisor;
  float* __restrict val = s.val.data();
  float* __restrict gu = s.gu.data();
  float* __restrict gv = s.gv.data();
  float* __restrict valid = s.valid.data();
  const float* __restrict mv = m.v.data();
  const float* __restrict mgu = m.gu.data();
  const float* __restrict mgv = m.gv.data();
  const float* __restrict mvalid = m.valid.data();
#pragma omp simd reduction(+ : n)
  for (int i = 0; i < tp.count; ++i) {
    const bool ok = valid[i] != 0.0f && mvalid[i] != 0.0f && mv[i] >= lo;
    const float inv = ok ? 1.0f / mv[i] : 0.0f;
    const float nv = val[i] * inv;
    // d(I/M) = dI/M - (I/M) dM/M, each through its own warp's Jacobian.
    gu[i] = (gu[i] - nv * mgu[i]) * inv;
    gv[i] = (gv[i] - nv * mgv[i]) * inv;
    val[i] = nv;
    // The kernels weight residual and Jacobian by valid[i], i.e. the squared
    // residual by valid^2: M / mean(M) makes that the inverse variance of
    // I/M under additive camera noise (var(I/M) ~ sigma^2 / M^2).
    const float w = weighted ? std::min(mv[i] * inv_mean, 4.0f) : 1.0f;
    valid[i] = ok ? w : 0.0f;
    n += ok ? 1 : 0;
  }
  return n;
}

}  // namespace stickies
