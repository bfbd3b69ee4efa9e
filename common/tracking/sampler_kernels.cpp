#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tracking/sampler_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "tracking/sampler_kernels.h"

HWY_BEFORE_NAMESPACE();
namespace stickies {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void WarpCoordinates(const float* h, const float* u, const float* v, int n, int width, int height,
                     esm::WarpBuffers& out) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const size_t N = hn::Lanes(d);
  const auto h0 = hn::Set(d, h[0]), h1 = hn::Set(d, h[1]), h2 = hn::Set(d, h[2]);
  const auto h3 = hn::Set(d, h[3]), h4 = hn::Set(d, h[4]), h5 = hn::Set(d, h[5]);
  const auto h6 = hn::Set(d, h[6]), h7 = hn::Set(d, h[7]), h8 = hn::Set(d, h[8]);
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f), eps = hn::Set(d, 1e-6f);
  const auto xmax = hn::Set(d, static_cast<float>(width - 1)), ymax = hn::Set(d, static_cast<float>(height - 1));
  const auto fw = hn::Set(d, static_cast<float>(width));
  const auto minus1 = hn::Set(di, -1);
  const size_t count = static_cast<size_t>(n);
  for (size_t i = 0; i < count; i += N) {
    const size_t left = count - i;
    const auto m = hn::FirstN(d, left);
    const auto vu = hn::MaskedLoad(m, d, u + i), vv = hn::MaskedLoad(m, d, v + i);
    const auto W = hn::MulAdd(h6, vu, hn::MulAdd(h7, vv, h8));
    const auto front = hn::Gt(W, eps);
    const auto iw = hn::Div(one, hn::IfThenElse(front, W, one));
    const auto x = hn::Mul(hn::MulAdd(h0, vu, hn::MulAdd(h1, vv, h2)), iw);
    const auto y = hn::Mul(hn::MulAdd(h3, vu, hn::MulAdd(h4, vv, h5)), iw);
    // Inside when both neighbours exist: 0 <= x < width-1 (NaN fails every compare).
    const auto inside = hn::And(hn::And(front, hn::And(hn::Ge(x, zero), hn::Lt(x, xmax))),
                                hn::And(hn::Ge(y, zero), hn::Lt(y, ymax)));
    const auto xs = hn::IfThenElseZero(inside, x), ys = hn::IfThenElseZero(inside, y);
    const auto fx = hn::Floor(xs), fy = hn::Floor(ys);
    const auto ax = hn::Sub(xs, fx), ay = hn::Sub(ys, fy);
    const auto bx = hn::Sub(one, ax), by = hn::Sub(one, ay);
    const auto idx_f = hn::MulAdd(fy, fw, fx);
    const auto idx = hn::IfThenElse(hn::RebindMask(di, inside), hn::ConvertTo(di, idx_f), minus1);
    const auto inside_only = [&](decltype(x) a) { return hn::IfThenElseZero(inside, a); };
    hn::StoreU(idx, di, out.idx.data() + i);
    hn::StoreU(inside_only(hn::Mul(bx, by)), d, out.w00.data() + i);
    hn::StoreU(inside_only(hn::Mul(ax, by)), d, out.w01.data() + i);
    hn::StoreU(inside_only(hn::Mul(bx, ay)), d, out.w10.data() + i);
    hn::StoreU(inside_only(hn::Mul(ax, ay)), d, out.w11.data() + i);
    hn::StoreU(hn::Mul(hn::NegMulAdd(x, h6, h0), iw), d, out.ja.data() + i);
    hn::StoreU(hn::Mul(hn::NegMulAdd(x, h7, h1), iw), d, out.jb.data() + i);
    hn::StoreU(hn::Mul(hn::NegMulAdd(y, h6, h3), iw), d, out.jc.data() + i);
    hn::StoreU(hn::Mul(hn::NegMulAdd(y, h7, h4), iw), d, out.jd.data() + i);
  }
}

void ErodedLitMask(const float* g, const float* u, const float* v, int n, const float* lines, int L, int odd_lit,
                   float es, float et, float* out) {
  const hn::ScalableTag<float> d;
  const size_t N = hn::Lanes(d);
  const auto g0 = hn::Set(d, g[0]), g1 = hn::Set(d, g[1]), g2 = hn::Set(d, g[2]);
  const auto g3 = hn::Set(d, g[3]), g4 = hn::Set(d, g[4]), g5 = hn::Set(d, g[5]);
  const auto g6 = hn::Set(d, g[6]), g7 = hn::Set(d, g[7]), g8 = hn::Set(d, g[8]);
  const auto one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f), eps = hn::Set(d, 1e-9f);
  const auto ves = hn::Set(d, es), vet = hn::Set(d, et);
  const auto first = hn::Set(d, lines[0]), last = hn::Set(d, lines[L - 1]);
  const auto parity = hn::Set(d, static_cast<float>(odd_lit));
  const size_t count = static_cast<size_t>(n);
  for (size_t i = 0; i < count; i += N) {
    const auto m = hn::FirstN(d, count - i);
    const auto vu = hn::MaskedLoad(m, d, u + i), vv = hn::MaskedLoad(m, d, v + i);
    const auto W = hn::MulAdd(g6, vu, hn::MulAdd(g7, vv, g8));
    const auto front = hn::Gt(W, eps);
    const auto iw = hn::Div(one, hn::IfThenElse(front, W, one));
    const auto s = hn::Mul(hn::MulAdd(g0, vu, hn::MulAdd(g1, vv, g2)), iw);
    const auto t = hn::Mul(hn::MulAdd(g3, vu, hn::MulAdd(g4, vv, g5)), iw);
    auto cs = hn::Zero(d), ct = hn::Zero(d);
    auto ds = hn::Set(d, 1e30f), dt = hn::Set(d, 1e30f);
    for (int k = 0; k < L; ++k) {
      const auto line = hn::Set(d, lines[k]);
      cs = hn::Add(cs, hn::IfThenElseZero(hn::Ge(s, line), one));
      ct = hn::Add(ct, hn::IfThenElseZero(hn::Ge(t, line), one));
      ds = hn::Min(ds, hn::Abs(hn::Sub(s, line)));
      dt = hn::Min(dt, hn::Abs(hn::Sub(t, line)));
    }
    // Cell indices are cs-1, ct-1; their parity is that of cs+ct.
    const auto sum = hn::Add(cs, ct);
    const auto odd = hn::Sub(sum, hn::Mul(two, hn::Floor(hn::Mul(sum, hn::Set(d, 0.5f)))));
    const auto inside = hn::And(hn::And(hn::Ge(s, first), hn::Lt(s, last)), hn::And(hn::Ge(t, first), hn::Lt(t, last)));
    const auto eroded = hn::And(hn::Ge(ds, ves), hn::Ge(dt, vet));
    const auto lit = hn::Eq(odd, parity);
    hn::StoreU(hn::IfThenElseZero(hn::And(front, hn::And(inside, hn::And(eroded, lit))), one), d, out + i);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace stickies
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace stickies {
HWY_EXPORT(WarpCoordinates);
HWY_EXPORT(ErodedLitMask);
void erodedLitMask(const float* g, const float* u, const float* v, int n, const float* lines, int L, int odd_lit,
                   float es, float et, float* out) {
  HWY_DYNAMIC_DISPATCH(ErodedLitMask)(g, u, v, n, lines, L, odd_lit, es, et, out);
}
void warpCoordinates(const float* h, const float* u, const float* v, int n, int width, int height,
                     esm::WarpBuffers& out) {
  HWY_DYNAMIC_DISPATCH(WarpCoordinates)(h, u, v, n, width, height, out);
}
// One texel is one 16-byte SSE vector (baseline x86-64): four loads and four
// multiply-adds per point, no gathers; the chain rule through the warp's
// Jacobian is applied on the way out.
int blendTexels(const RoiTexel* texels, int width, int n, const esm::WarpBuffers& w, float* val, float* gu,
                float* gv, float* valid) {
  typedef float v4 __attribute__((vector_size(16), aligned(4)));
  const float* base = &texels[0].value;
  const size_t row = static_cast<size_t>(width) * 4;
  int count = 0;
  for (int i = 0; i < n; ++i) {
    const int32_t k = w.idx[i];
    if (k < 0) {
      val[i] = gu[i] = gv[i] = valid[i] = 0.0f;
      continue;
    }
    const float* p = base + static_cast<size_t>(k) * 4;
    v4 a, b, c, e;
    __builtin_memcpy(&a, p, 16);
    __builtin_memcpy(&b, p + 4, 16);
    __builtin_memcpy(&c, p + row, 16);
    __builtin_memcpy(&e, p + row + 4, 16);
    const v4 acc = w.w00[i] * a + w.w01[i] * b + w.w10[i] * c + w.w11[i] * e;
    val[i] = acc[0];
    gu[i] = acc[1] * w.ja[i] + acc[2] * w.jc[i];
    gv[i] = acc[1] * w.jb[i] + acc[2] * w.jd[i];
    valid[i] = 1.0f;
    ++count;
  }
  return count;
}

}  // namespace stickies
#endif
