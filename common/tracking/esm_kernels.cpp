// SIMD kernel of the ESM normal equations, compiled for every target Highway
// knows and dispatched at run time (AVX-512, AVX2, SSE4, scalar).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tracking/esm_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "tracking/esm.h"

HWY_BEFORE_NAMESPACE();
namespace stickies::esm {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// One pass over the points: J_i = (a g grad(I o P) + (1 - a) grad T) dw/dx
// (a = image_share: 1/2 for ESM, 1 for the forward-compositional Jacobian),
// r_i = g I - T, both multiplied by the validity weight (0 or 1). The 8x8
// upper triangle, J^T r and r^T r are 45 vector accumulators, reduced to
// double at the end; float lanes are enough for the few thousand pixels of a
// template (tested against the scalar reference in double).
void Accumulate(const TemplatePoints& tp, const Scratch& s, float gain, float image_share, NormalEquations& out) {
  const hn::ScalableTag<float> d;
  const size_t N = hn::Lanes(d);
  const auto vg = hn::Set(d, gain);
  const auto vag = hn::Set(d, image_share * gain);
  const auto vb = hn::Set(d, 1.0f - image_share);
  const auto two = hn::Set(d, 2.0f);
  using V = decltype(hn::Zero(d));
  V acc[8][8];
  V accr[8];
  V accrr = hn::Zero(d);
  V accn = hn::Zero(d);
  for (int a = 0; a < 8; ++a) {
    accr[a] = hn::Zero(d);
    for (int b = a; b < 8; ++b) acc[a][b] = hn::Zero(d);
  }
  const size_t count = static_cast<size_t>(tp.count);
  for (size_t i = 0; i < count; i += N) {
    const size_t left = count - i;
    V u, v, t, tgu, tgv, val, gu, gv, w;
    if (left >= N) {
      u = hn::LoadU(d, tp.u.data() + i);
      v = hn::LoadU(d, tp.v.data() + i);
      t = hn::LoadU(d, tp.t.data() + i);
      tgu = hn::LoadU(d, tp.tgu.data() + i);
      tgv = hn::LoadU(d, tp.tgv.data() + i);
      val = hn::LoadU(d, s.val.data() + i);
      gu = hn::LoadU(d, s.gu.data() + i);
      gv = hn::LoadU(d, s.gv.data() + i);
      w = hn::LoadU(d, s.valid.data() + i);
    } else {
      const auto m = hn::FirstN(d, left);
      u = hn::MaskedLoad(m, d, tp.u.data() + i);
      v = hn::MaskedLoad(m, d, tp.v.data() + i);
      t = hn::MaskedLoad(m, d, tp.t.data() + i);
      tgu = hn::MaskedLoad(m, d, tp.tgu.data() + i);
      tgv = hn::MaskedLoad(m, d, tp.tgv.data() + i);
      val = hn::MaskedLoad(m, d, s.val.data() + i);
      gu = hn::MaskedLoad(m, d, s.gu.data() + i);
      gv = hn::MaskedLoad(m, d, s.gv.data() + i);
      w = hn::MaskedLoad(m, d, s.valid.data() + i);
    }
    const V r = hn::Mul(w, hn::Sub(hn::Mul(vg, val), t));
    const V eu = hn::Mul(w, hn::MulAdd(vag, gu, hn::Mul(vb, tgu)));
    const V ev = hn::Mul(w, hn::MulAdd(vag, gv, hn::Mul(vb, tgv)));
    const V radial = hn::MulAdd(eu, u, hn::Mul(ev, v));
    V j[8];
    j[0] = eu;
    j[1] = ev;
    j[2] = hn::Mul(eu, v);
    j[3] = hn::Mul(ev, u);
    j[4] = hn::Sub(hn::Mul(eu, u), hn::Mul(ev, v));
    j[5] = hn::Neg(hn::MulAdd(two, hn::Mul(ev, v), hn::Mul(eu, u)));
    j[6] = hn::Neg(hn::Mul(u, radial));
    j[7] = hn::Neg(hn::Mul(v, radial));
    for (int a = 0; a < 8; ++a) {
      accr[a] = hn::MulAdd(j[a], r, accr[a]);
      for (int b = a; b < 8; ++b) acc[a][b] = hn::MulAdd(j[a], j[b], acc[a][b]);
    }
    accrr = hn::MulAdd(r, r, accrr);
    accn = hn::Add(accn, w);
  }
  for (int a = 0; a < 8; ++a) {
    out.Jtr[a] = hn::GetLane(hn::SumOfLanes(d, accr[a]));
    for (int b = a; b < 8; ++b) {
      const double x = hn::GetLane(hn::SumOfLanes(d, acc[a][b]));
      out.JtJ[a][b] = x;
      out.JtJ[b][a] = x;
    }
  }
  out.rtr = hn::GetLane(hn::SumOfLanes(d, accrr));
  out.n = static_cast<int>(hn::GetLane(hn::SumOfLanes(d, accn)) + 0.5f);
}

}  // namespace HWY_NAMESPACE
}  // namespace stickies::esm
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace stickies::esm {
HWY_EXPORT(Accumulate);
void accumulateNormalEquations(const TemplatePoints& tp, const Scratch& s, float gain, float image_share,
                               NormalEquations& out) {
  HWY_DYNAMIC_DISPATCH(Accumulate)(tp, s, gain, image_share, out);
}
}  // namespace stickies::esm
#endif
