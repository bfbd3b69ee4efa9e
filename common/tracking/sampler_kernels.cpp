#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tracking/sampler_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <immintrin.h>  // SSE: one 16-byte texel per load (x86-64 baseline)

#include "tracking/sampler_kernels.h"

HWY_BEFORE_NAMESPACE();
namespace stickies {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// A row-major 3x3 homography broadcast to vectors, and its application to a
// vector of points: (x, y) = H(u, v). `front`: w > eps (the point does not
// map to infinity or behind); iw = 1/w (1 where not in front).
template <class D>
struct VecHomography {
  hn::Vec<D> h[9];
  VecHomography(D d, const float* m) {
    for (int k = 0; k < 9; ++k) h[k] = hn::Set(d, m[k]);
  }
  HWY_INLINE void apply(D d, hn::Vec<D> u, hn::Vec<D> v, float eps, hn::Vec<D>& x, hn::Vec<D>& y, hn::Vec<D>& iw,
                        hn::Mask<D>& front) const {
    const auto one = hn::Set(d, 1.0f);
    const auto W = hn::MulAdd(h[6], u, hn::MulAdd(h[7], v, h[8]));
    front = hn::Gt(W, hn::Set(d, eps));
    iw = hn::Div(one, hn::IfThenElse(front, W, one));
    x = hn::Mul(hn::MulAdd(h[0], u, hn::MulAdd(h[1], v, h[2])), iw);
    y = hn::Mul(hn::MulAdd(h[3], u, hn::MulAdd(h[4], v, h[5])), iw);
  }
};

// For each vector of points: (x, y) = H(u, v) and the warp's Jacobian (SIMD);
// the four neighbouring texels (value, d/dx, d/dy) blended bilinearly per
// lane; the chain rule to d/du, d/dv (SIMD). No arrays beyond one vector.
int WarpAndBlend(const float* h, const float* u, const float* v, int n, const RoiTexel* texels, int width,
                 int height, float* val, float* gu, float* gv, float* valid) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const size_t N = hn::Lanes(d);
  const VecHomography<decltype(d)> H(d, h);
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const auto xmax = hn::Set(d, static_cast<float>(width - 1)), ymax = hn::Set(d, static_cast<float>(height - 1));
  const auto fw4 = hn::Set(d, static_cast<float>(width * 4));
  const auto four_f = hn::Set(d, 4.0f);
  const size_t row_floats = static_cast<size_t>(width) * 4;
  const float* base = &texels[0].value;
  const size_t count = static_cast<size_t>(n);
  auto valid_count = hn::Zero(d);
  for (size_t i = 0; i < count; i += N) {
    const auto live = hn::FirstN(d, count - i);
    hn::Vec<decltype(d)> x, y, iw;
    hn::Mask<decltype(d)> front;
    H.apply(d, hn::MaskedLoad(live, d, u + i), hn::MaskedLoad(live, d, v + i), 1e-6f, x, y, iw, front);
    // Inside when all four neighbours exist (NaN fails every compare).
    const auto inside =
        hn::And(hn::And(live, front), hn::And(hn::And(hn::Ge(x, zero), hn::Lt(x, xmax)),
                                              hn::And(hn::Ge(y, zero), hn::Lt(y, ymax))));
    const auto xs = hn::IfThenElseZero(inside, x), ys = hn::IfThenElseZero(inside, y);
    const auto fx = hn::Floor(xs), fy = hn::Floor(ys);
    const auto ax = hn::Sub(xs, fx), ay = hn::Sub(ys, fy);
    const auto bx = hn::Sub(one, ax), by = hn::Sub(one, ay);
    const auto w00 = hn::Mul(bx, by), w01 = hn::Mul(ax, by), w10 = hn::Mul(bx, ay), w11 = hn::Mul(ax, ay);
    // Float offsets are exact: texel images are far below 2^24 floats.
    const auto i00 = hn::ConvertTo(di, hn::MulAdd(fy, fw4, hn::Mul(fx, four_f)));
    // Four 16-byte texel loads per lane (value, d/dx, d/dy, pad) beat 12
    // lane gathers on the machines measured (AMD Zen: gathers are slow):
    // the lane loop stays in L1 through small stack buffers.
    // Lanes outside have xs = ys = 0, so their index is 0 (a valid texel);
    // their results are masked below. No branch in the lane loop.
    constexpr size_t kMax = hn::MaxLanes(d) < 4 ? 4 : hn::MaxLanes(d);
    HWY_ALIGN int32_t lane_idx[kMax];
    HWY_ALIGN float lw00[kMax], lw01[kMax], lw10[kMax], lw11[kMax];
    HWY_ALIGN float lv[kMax], lgx[kMax], lgy[kMax];
    hn::Store(i00, di, lane_idx);
    hn::Store(w00, d, lw00);
    hn::Store(w01, d, lw01);
    hn::Store(w10, d, lw10);
    hn::Store(w11, d, lw11);
#if HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
    auto blendLane = [&](size_t j) {
      const float* p = base + lane_idx[j];
      __m128 acc = _mm_mul_ps(_mm_set1_ps(lw00[j]), _mm_loadu_ps(p));
      acc = _mm_add_ps(acc, _mm_mul_ps(_mm_set1_ps(lw01[j]), _mm_loadu_ps(p + 4)));
      acc = _mm_add_ps(acc, _mm_mul_ps(_mm_set1_ps(lw10[j]), _mm_loadu_ps(p + row_floats)));
      return _mm_add_ps(acc, _mm_mul_ps(_mm_set1_ps(lw11[j]), _mm_loadu_ps(p + row_floats + 4)));
    };
#else
    // 128-bit Highway ops on SIMD targets: fused multiply-adds where the
    // target has them.
    const hn::Full128<float> d4;
    auto blendLane = [&](size_t j) HWY_ATTR {
      const float* p = base + lane_idx[j];
      auto acc = hn::Mul(hn::Set(d4, lw00[j]), hn::LoadU(d4, p));
      acc = hn::MulAdd(hn::Set(d4, lw01[j]), hn::LoadU(d4, p + 4), acc);
      acc = hn::MulAdd(hn::Set(d4, lw10[j]), hn::LoadU(d4, p + row_floats), acc);
      return hn::MulAdd(hn::Set(d4, lw11[j]), hn::LoadU(d4, p + row_floats + 4), acc).raw;
    };
#endif
    if (N % 4 == 0) {
      // Four lanes at a time: four (v, gx, gy, pad) results transposed into
      // v[4], gx[4], gy[4] and stored as vectors.
      for (size_t j = 0; j < N; j += 4) {
        __m128 r0 = blendLane(j), r1 = blendLane(j + 1), r2 = blendLane(j + 2), r3 = blendLane(j + 3);
        _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
        _mm_store_ps(lv + j, r0);
        _mm_store_ps(lgx + j, r1);
        _mm_store_ps(lgy + j, r2);
      }
    } else {
      for (size_t j = 0; j < N; ++j) {
        HWY_ALIGN float t[4];
        _mm_store_ps(t, blendLane(j));
        lv[j] = t[0];
        lgx[j] = t[1];
        lgy[j] = t[2];
      }
    }
    const auto bv = hn::Load(d, lv), bgx = hn::Load(d, lgx), bgy = hn::Load(d, lgy);
    const auto ja = hn::Mul(hn::NegMulAdd(x, H.h[6], H.h[0]), iw), jb = hn::Mul(hn::NegMulAdd(x, H.h[7], H.h[1]), iw);
    const auto jc = hn::Mul(hn::NegMulAdd(y, H.h[6], H.h[3]), iw), jd = hn::Mul(hn::NegMulAdd(y, H.h[7], H.h[4]), iw);
    const auto okf = hn::IfThenElseZero(inside, one);
    hn::StoreU(hn::IfThenElseZero(inside, bv), d, val + i);
    hn::StoreU(hn::IfThenElseZero(inside, hn::MulAdd(bgx, ja, hn::Mul(bgy, jc))), d, gu + i);
    hn::StoreU(hn::IfThenElseZero(inside, hn::MulAdd(bgx, jb, hn::Mul(bgy, jd))), d, gv + i);
    hn::StoreU(okf, d, valid + i);
    valid_count = hn::Add(valid_count, okf);
  }
  return static_cast<int>(hn::GetLane(hn::SumOfLanes(d, valid_count)) + 0.5f);
}

void FillTexelRow(const uint8_t* row, const uint8_t* up, const uint8_t* dn, int x_begin, int x_end, float yscale,
                  float* out) {
  const hn::ScalableTag<float> d;
  const hn::Rebind<int32_t, decltype(d)> di;
  const hn::Rebind<uint8_t, decltype(d)> d8;
  const size_t N = hn::Lanes(d);
  const auto half = hn::Set(d, 0.5f), ys = hn::Set(d, yscale), zero = hn::Zero(d);
  auto load = [&](const uint8_t* p) { return hn::ConvertTo(d, hn::PromoteTo(di, hn::LoadU(d8, p))); };
  int x = x_begin;
  for (; x + static_cast<int>(N) <= x_end; x += static_cast<int>(N)) {
    const auto c = load(row + x);
    const auto gx = hn::Mul(half, hn::Sub(load(row + x + 1), load(row + x - 1)));
    const auto gy = hn::Mul(ys, hn::Sub(load(dn + x), load(up + x)));
    hn::StoreInterleaved4(c, gx, gy, zero, d, out + 4 * static_cast<size_t>(x - x_begin));
  }
  for (; x < x_end; ++x) {
    float* o = out + 4 * static_cast<size_t>(x - x_begin);
    o[0] = row[x];
    o[1] = 0.5f * (static_cast<float>(row[x + 1]) - static_cast<float>(row[x - 1]));
    o[2] = yscale * (static_cast<float>(dn[x]) - static_cast<float>(up[x]));
    o[3] = 0.0f;
  }
}

void ErodedLitMask(const float* g, const float* u, const float* v, int n, const float* lines, int L, int odd_lit,
                   float es, float et, float* out) {
  const hn::ScalableTag<float> d;
  const size_t N = hn::Lanes(d);
  const VecHomography<decltype(d)> G(d, g);
  const auto one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f);
  const auto ves = hn::Set(d, es), vet = hn::Set(d, et);
  const auto first = hn::Set(d, lines[0]), last = hn::Set(d, lines[L - 1]);
  const auto parity = hn::Set(d, static_cast<float>(odd_lit));
  const size_t count = static_cast<size_t>(n);
  for (size_t i = 0; i < count; i += N) {
    const auto m = hn::FirstN(d, count - i);
    hn::Vec<decltype(d)> s, t, iw;
    hn::Mask<decltype(d)> front;
    G.apply(d, hn::MaskedLoad(m, d, u + i), hn::MaskedLoad(m, d, v + i), 1e-9f, s, t, iw, front);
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
HWY_EXPORT(WarpAndBlend);
HWY_EXPORT(ErodedLitMask);
HWY_EXPORT(FillTexelRow);
void fillTexelRow(const uint8_t* row, const uint8_t* up, const uint8_t* dn, int x_begin, int x_end, float yscale,
                  float* out) {
  HWY_DYNAMIC_DISPATCH(FillTexelRow)(row, up, dn, x_begin, x_end, yscale, out);
}
int warpAndBlend(const float* h, const float* u, const float* v, int n, const RoiTexel* texels, int width, int height,
                 float* val, float* gu, float* gv, float* valid) {
  return HWY_DYNAMIC_DISPATCH(WarpAndBlend)(h, u, v, n, texels, width, height, val, gu, gv, valid);
}
void erodedLitMask(const float* g, const float* u, const float* v, int n, const float* lines, int L, int odd_lit,
                   float es, float et, float* out) {
  HWY_DYNAMIC_DISPATCH(ErodedLitMask)(g, u, v, n, lines, L, odd_lit, es, et, out);
}
}  // namespace stickies
#endif
