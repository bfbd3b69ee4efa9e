// Compiled for every target Highway knows and dispatched at run time
// (AVX-512, AVX2, SSE4, scalar): the baseline x86-64 build has no AVX, and
// the sensor's square root does not auto-vectorise (errno semantics).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "rig/render_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include <algorithm>
#include <cmath>

#include "rig/render_kernels.h"

// The scalar reference, compiled once (this file is included per target).
#ifndef STICKIES_RIG_RENDER_REFERENCE_ONCE
#define STICKIES_RIG_RENDER_REFERENCE_ONCE
namespace stickies::rig::kernels {
namespace {
float projectorLightReference(const GeometryRow& p, int sub, float sx) {
  const float q = p.pw[sub] + p.dpw * sx;
  if (!(q > 0.0f)) return p.unlit;
  const float iq = 1.0f / q;
  const float qx = (p.pu[sub] + p.dpu * sx) * iq + 0.5f, qy = (p.pv[sub] + p.dpv * sx) * iq + 0.5f;
  if (!(qx >= 0.0f && qx < p.pat_w && qy >= 0.0f && qy < p.pat_h)) return p.unlit;
  const auto* bytes = reinterpret_cast<const uint8_t*>(p.pat_words) + p.pat_offset;
  const uint8_t v = bytes[static_cast<size_t>(qy) * static_cast<size_t>(p.pat_stride) + static_cast<size_t>(qx)];
  return p.unlit + p.per_level * static_cast<float>(v);
}
}  // namespace

void geometryRowReference(const GeometryRow& p, float* out, size_t n) {
  const size_t qs = static_cast<size_t>(p.quad_stride);
  for (size_t x = 0; x < n; ++x) {
    const float fx = static_cast<float>(x);
    const float w = p.tw + p.dw * fx;
    float e = p.background;
    if (w > 0.0f) {
      const float iw = 1.0f / w;
      const float u = (p.tu + p.du * fx) * iw, v = (p.tv + p.dv * fx) * iw;
      if (u >= p.umin && u <= p.umax && v >= p.vmin && v <= p.vmax) {
        const float fu = std::floor(u), fv = std::floor(v);
        const float au = u - fu, av = v - fv;
        const uint16_t* t = reinterpret_cast<const uint16_t*>(p.quads + static_cast<size_t>(fv) * qs + static_cast<size_t>(fu));
        const float top = t[0] + au * (static_cast<float>(t[1]) - t[0]);
        const float bot = t[2] + au * (static_cast<float>(t[3]) - t[2]);
        const float rho = top + av * (bot - top);
        float light = p.unlit;
        if (p.lit) {
          if (p.samples == 4) {
            light = 0.25f * (projectorLightReference(p, 0, fx - 0.25f) + projectorLightReference(p, 0, fx + 0.25f) +
                             projectorLightReference(p, 1, fx - 0.25f) + projectorLightReference(p, 1, fx + 0.25f));
          } else {
            light = projectorLightReference(p, 0, fx);
          }
        }
        e = rho * light;
      }
    }
    out[x] = e;
  }
}
}  // namespace stickies::rig::kernels
#endif  // STICKIES_RIG_RENDER_REFERENCE_ONCE

HWY_BEFORE_NAMESPACE();
namespace stickies::rig::kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET == HWY_SCALAR
void GeometryRowKernel(const GeometryRow& p, float* out, size_t n) { geometryRowReference(p, out, n); }
#else
// 1/x to float precision: the hardware estimate plus one Newton step, cheaper
// than a division. Callers make x finite and non-zero first.
template <class D, class V>
HWY_INLINE V Reciprocal(D d, V x) {
  const auto r = hn::ApproximateReciprocal(x);
  return hn::Mul(r, hn::NegMulAdd(x, r, hn::Set(d, 2.0f)));
}

// Byte offset of the nearest projector pixel lighting camera columns sx of
// one projector sub-row, or -1 where the projector does not reach (outside
// its image or behind it).
template <class D, class V>
HWY_INLINE hn::Vec<hn::RebindToSigned<D>> ProjectorByte(D d, const GeometryRow& p, int sub, V sx) {
  const hn::RebindToSigned<D> di;
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f), half = hn::Set(d, 0.5f);
  const auto q = hn::MulAdd(hn::Set(d, p.dpw), sx, hn::Set(d, p.pw[sub]));
  const auto front = hn::Gt(q, zero);
  const auto iq = Reciprocal(d, hn::IfThenElse(front, q, one));
  const auto qx = hn::MulAdd(hn::MulAdd(hn::Set(d, p.dpu), sx, hn::Set(d, p.pu[sub])), iq, half);
  const auto qy = hn::MulAdd(hn::MulAdd(hn::Set(d, p.dpv), sx, hn::Set(d, p.pv[sub])), iq, half);
  const auto inside = hn::And(hn::And(front, hn::And(hn::Ge(qx, zero), hn::Lt(qx, hn::Set(d, p.pat_w)))),
                              hn::And(hn::Ge(qy, zero), hn::Lt(qy, hn::Set(d, p.pat_h))));
  // Byte offset in float (exact below 2^24), floors of non-negative values.
  const auto fx = hn::Floor(hn::IfThenElseZero(inside, qx));
  const auto fy = hn::Floor(hn::IfThenElseZero(inside, qy));
  const auto byte = hn::ConvertTo(di, hn::MulAdd(fy, hn::Set(d, static_cast<float>(p.pat_stride)),
                                                 hn::Add(fx, hn::Set(d, static_cast<float>(p.pat_offset)))));
  return hn::IfThenElse(hn::RebindMask(di, inside), byte, hn::Set(di, -1));
}

// Light for byte offsets from ProjectorByte: unlit + per_level * pattern value.
template <class D, class VI>
HWY_INLINE hn::Vec<D> ProjectorLight(D d, const GeometryRow& p, VI byte) {
  const hn::RebindToSigned<D> di;
  const hn::RebindToUnsigned<D> du;
  const auto inside = hn::Gt(byte, hn::Set(di, -1));
  const auto b = hn::IfThenElseZero(inside, byte);
  const auto word = hn::GatherIndex(di, reinterpret_cast<const int32_t*>(p.pat_words), hn::ShiftRight<2>(b));
  const auto shift = hn::BitCast(du, hn::ShiftLeft<3>(hn::And(b, hn::Set(di, 3))));
  const auto value = hn::And(hn::BitCast(du, word) >> shift, hn::Set(du, 0xFFu));
  const auto light = hn::MulAdd(hn::ConvertTo(d, hn::BitCast(di, value)), hn::Set(d, p.per_level), hn::Set(d, p.unlit));
  return hn::IfThenElse(hn::RebindMask(d, inside), light, hn::Set(d, p.unlit));
}

// Two passes over the row: the coordinates (divisions, floors) first, then
// the lookups. Each pass has short dependency chains, so the out-of-order
// core overlaps many vectors and hides the gathers' latency.
void GeometryRowKernel(const GeometryRow& p, float* out, size_t n) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const hn::RebindToUnsigned<decltype(d)> du;
  const hn::Half<decltype(di)> dih;
  const hn::Repartition<int64_t, decltype(d)> d64;
  const size_t N = hn::Lanes(d);
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f), quarter = hn::Set(d, 0.25f);
  const auto vtu = hn::Set(d, p.tu), vdu = hn::Set(d, p.du), vtv = hn::Set(d, p.tv), vdv = hn::Set(d, p.dv);
  const auto vtw = hn::Set(d, p.tw), vdw = hn::Set(d, p.dw);
  const auto umin = hn::Set(d, p.umin), umax = hn::Set(d, p.umax), vmin = hn::Set(d, p.vmin), vmax = hn::Set(d, p.vmax);
  const auto stride = hn::Set(d, static_cast<float>(p.quad_stride));
  const auto off = hn::Set(di, -1);
  const auto iota = hn::Iota(d, 0.0f);
  const int subs = p.lit ? p.samples : 0;
  GeometryScratch& sc = *p.scratch;

  for (size_t x = 0; x < n; x += N) {
    const auto fx = hn::Add(iota, hn::Set(d, static_cast<float>(x)));
    const auto w = hn::MulAdd(vdw, fx, vtw);
    const auto front = hn::Gt(w, zero);  // the sheet's plane is in front of the camera (NaN fails)
    const auto iw = Reciprocal(d, hn::IfThenElse(front, w, one));
    const auto u = hn::Mul(hn::MulAdd(vdu, fx, vtu), iw);
    const auto v = hn::Mul(hn::MulAdd(vdv, fx, vtv), iw);
    const auto on = hn::And(front, hn::And(hn::And(hn::Ge(u, umin), hn::Le(u, umax)),
                                           hn::And(hn::Ge(v, vmin), hn::Le(v, vmax))));
    if (hn::AllFalse(d, on)) {  // most of a frame is background: no lookups there
      hn::StoreU(off, di, sc.texel + x);
      continue;
    }
    const auto fu = hn::Floor(u), fv = hn::Floor(v);
    const auto idx = hn::ConvertTo(di, hn::MulAdd(hn::IfThenElseZero(on, fv), stride, hn::IfThenElseZero(on, fu)));
    hn::StoreU(hn::IfThenElse(hn::RebindMask(di, on), idx, off), di, sc.texel + x);
    hn::StoreU(hn::Sub(u, fu), d, sc.au + x);
    hn::StoreU(hn::Sub(v, fv), d, sc.av + x);
    // Gathers defeat the hardware prefetcher; a texture level or a pattern
    // bigger than the L2 cache then costs a miss per lookup. The lookups of
    // this row come in the second pass: touch their cache lines now (the
    // first, middle and last lane cover a vector's ~1-3 lines).
    for (size_t k = 0; k < N; k += (N > 2 ? N / 2 - 1 : 1)) {
      const int32_t t = sc.texel[x + k];
      if (t >= 0) hwy::Prefetch(p.quads + t);
    }
    if (subs == 1) {
      hn::StoreU(ProjectorByte(d, p, 0, fx), di, sc.byte[0] + x);
      for (size_t k = 0; k < N; k += (N > 1 ? N - 1 : 1)) {
        const int32_t b = sc.byte[0][x + k];
        if (b >= 0) hwy::Prefetch(reinterpret_cast<const uint8_t*>(p.pat_words) + b);
      }
    } else if (subs == 4) {
      const auto left = hn::Sub(fx, quarter), right = hn::Add(fx, quarter);
      hn::StoreU(ProjectorByte(d, p, 0, left), di, sc.byte[0] + x);
      hn::StoreU(ProjectorByte(d, p, 0, right), di, sc.byte[1] + x);
      hn::StoreU(ProjectorByte(d, p, 1, left), di, sc.byte[2] + x);
      hn::StoreU(ProjectorByte(d, p, 1, right), di, sc.byte[3] + x);
      for (size_t k = 0; k < N; k += (N > 1 ? N - 1 : 1))
        for (int j : {0, 3}) {
          const int32_t b = sc.byte[j][x + k];
          if (b >= 0) hwy::Prefetch(reinterpret_cast<const uint8_t*>(p.pat_words) + b);
        }
    }
  }

  const auto low16 = hn::Set(du, 0xFFFFu);
  const auto unlit = hn::Set(d, p.unlit), background = hn::Set(d, p.background);
  const auto* quads = reinterpret_cast<const int64_t*>(p.quads);
  for (size_t x = 0; x < n; x += N) {
    const auto t = hn::LoadU(di, sc.texel + x);
    const auto on = hn::Gt(t, hn::Set(di, -1));
    auto e = background;
    if (!hn::AllFalse(di, on)) {
      const auto idx = hn::IfThenElseZero(on, t);
      // One 64-bit gather per pixel fetches its four 16-bit texels.
      const auto qa = hn::BitCast(du, hn::GatherIndex(d64, quads, hn::PromoteTo(d64, hn::LowerHalf(dih, idx))));
      const auto qb = hn::BitCast(du, hn::GatherIndex(d64, quads, hn::PromoteTo(d64, hn::UpperHalf(dih, idx))));
      const auto row0 = hn::ConcatEven(du, qb, qa);  // texel (i, j) | (i+1, j) << 16
      const auto row1 = hn::ConcatOdd(du, qb, qa);   // texel (i, j+1) | (i+1, j+1) << 16
      const auto t00 = hn::ConvertTo(d, hn::BitCast(di, hn::And(row0, low16)));
      const auto t01 = hn::ConvertTo(d, hn::BitCast(di, hn::ShiftRight<16>(row0)));
      const auto t10 = hn::ConvertTo(d, hn::BitCast(di, hn::And(row1, low16)));
      const auto t11 = hn::ConvertTo(d, hn::BitCast(di, hn::ShiftRight<16>(row1)));
      const auto au = hn::LoadU(d, sc.au + x), av = hn::LoadU(d, sc.av + x);
      const auto top = hn::MulAdd(au, hn::Sub(t01, t00), t00);
      const auto bot = hn::MulAdd(au, hn::Sub(t11, t10), t10);
      const auto rho = hn::MulAdd(av, hn::Sub(bot, top), top);
      auto light = unlit;
      if (subs == 1) {
        light = ProjectorLight(d, p, hn::LoadU(di, sc.byte[0] + x));
      } else if (subs == 4) {
        light = hn::Add(hn::Add(ProjectorLight(d, p, hn::LoadU(di, sc.byte[0] + x)),
                                ProjectorLight(d, p, hn::LoadU(di, sc.byte[1] + x))),
                        hn::Add(ProjectorLight(d, p, hn::LoadU(di, sc.byte[2] + x)),
                                ProjectorLight(d, p, hn::LoadU(di, sc.byte[3] + x))));
        light = hn::Mul(light, quarter);
      }
      e = hn::IfThenElse(hn::RebindMask(d, on), hn::Mul(rho, light), background);
    }
    if (x + N <= n) {
      hn::StoreU(e, d, out + x);
    } else {
      hn::BlendedStore(e, hn::FirstN(d, n - x), d, out + x);
    }
  }
}
#endif  // HWY_TARGET == HWY_SCALAR

void BlurRow(const float* in, const float* w, int r, float* out, size_t n) {
  const hn::ScalableTag<float> d;
  const size_t N = hn::Lanes(d);
  size_t x = 0;
  for (; x + N <= n; x += N) {
    auto acc = hn::Mul(hn::Set(d, w[0]), hn::LoadU(d, in + x));
    for (int k = 1; k <= r; ++k)
      acc = hn::MulAdd(hn::Set(d, w[k]), hn::Add(hn::LoadU(d, in + x - k), hn::LoadU(d, in + x + k)), acc);
    hn::StoreU(acc, d, out + x);
  }
  for (; x < n; ++x) {
    float acc = w[0] * in[x];
    for (int k = 1; k <= r; ++k) acc += w[k] * (in[x - k] + in[x + k]);
    out[x] = acc;
  }
}

void SensorRow(const float* const* rows, const float* w, int r, const float* gauss, float shot, float read2,
               uint8_t* out, size_t n) {
  const hn::ScalableTag<float> d;
  const hn::Rebind<uint8_t, decltype(d)> d8;
  const size_t N = hn::Lanes(d);
  const auto vshot = hn::Set(d, shot), vread2 = hn::Set(d, read2), zero = hn::Zero(d);
  const float* centre = rows[r];
  size_t x = 0;
  for (; x + N <= n; x += N) {
    auto s = hn::Mul(hn::Set(d, w[0]), hn::LoadU(d, centre + x));
    for (int k = 1; k <= r; ++k)
      s = hn::MulAdd(hn::Set(d, w[k]), hn::Add(hn::LoadU(d, rows[r - k] + x), hn::LoadU(d, rows[r + k] + x)), s);
    if (gauss) {
      const auto var = hn::Max(hn::MulAdd(vshot, s, vread2), zero);
      s = hn::MulAdd(hn::Sqrt(var), hn::LoadU(d, gauss + x), s);
    }
    // DemoteTo saturates int32 -> uint8: values below 0 become 0, above 255 become 255.
    const auto q = hn::NearestInt(hn::Min(hn::Max(s, zero), hn::Set(d, 255.0f)));
    hn::StoreU(hn::DemoteTo(d8, q), d8, out + x);
  }
  for (; x < n; ++x) {
    float s = w[0] * centre[x];
    for (int k = 1; k <= r; ++k) s += w[k] * (rows[r - k][x] + rows[r + k][x]);
    if (gauss) s += std::sqrt(std::max(shot * s + read2, 0.0f)) * gauss[x];
    out[x] = static_cast<uint8_t>(std::lrint(std::clamp(s, 0.0f, 255.0f)));
  }
}

// The first half of SensorRow (same operations).
void SensorPrepare(const float* const* rows, const float* w, int r, bool with_noise, float shot, float read2,
                   float* s_out, float* sigma_out, size_t n) {
  const hn::ScalableTag<float> d;
  const size_t N = hn::Lanes(d);
  const auto vshot = hn::Set(d, shot), vread2 = hn::Set(d, read2), zero = hn::Zero(d);
  const float* centre = rows[r];
  size_t x = 0;
  for (; x + N <= n; x += N) {
    auto s = hn::Mul(hn::Set(d, w[0]), hn::LoadU(d, centre + x));
    for (int k = 1; k <= r; ++k)
      s = hn::MulAdd(hn::Set(d, w[k]), hn::Add(hn::LoadU(d, rows[r - k] + x), hn::LoadU(d, rows[r + k] + x)), s);
    hn::StoreU(s, d, s_out + x);
    if (with_noise) hn::StoreU(hn::Sqrt(hn::Max(hn::MulAdd(vshot, s, vread2), zero)), d, sigma_out + x);
  }
  for (; x < n; ++x) {
    float s = w[0] * centre[x];
    for (int k = 1; k <= r; ++k) s += w[k] * (rows[r - k][x] + rows[r + k][x]);
    s_out[x] = s;
    if (with_noise) sigma_out[x] = std::sqrt(std::max(shot * s + read2, 0.0f));
  }
}

// The second half of SensorRow (same operations), from SensorPrepare's output.
void SensorRowUniform(const float* s_in, const float* sigma, const float* gauss, uint8_t* out, size_t n) {
  const hn::ScalableTag<float> d;
  const hn::Rebind<uint8_t, decltype(d)> d8;
  const size_t N = hn::Lanes(d);
  const auto zero = hn::Zero(d);
  size_t x = 0;
  for (; x + N <= n; x += N) {
    auto s = hn::LoadU(d, s_in + x);
    if (gauss) s = hn::MulAdd(hn::LoadU(d, sigma + x), hn::LoadU(d, gauss + x), s);
    const auto q = hn::NearestInt(hn::Min(hn::Max(s, zero), hn::Set(d, 255.0f)));
    hn::StoreU(hn::DemoteTo(d8, q), d8, out + x);
  }
  for (; x < n; ++x) {
    float s = s_in[x];
    if (gauss) s += sigma[x] * gauss[x];
    out[x] = static_cast<uint8_t>(std::lrint(std::clamp(s, 0.0f, 255.0f)));
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace stickies::rig::kernels
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace stickies::rig::kernels {
HWY_EXPORT(GeometryRowKernel);
HWY_EXPORT(BlurRow);
HWY_EXPORT(SensorRow);
HWY_EXPORT(SensorPrepare);
HWY_EXPORT(SensorRowUniform);

void geometryRow(const GeometryRow& p, float* out, size_t n) { HWY_DYNAMIC_DISPATCH(GeometryRowKernel)(p, out, n); }

void blurRow(const float* in, const float* w, int r, float* out, size_t n) {
  HWY_DYNAMIC_DISPATCH(BlurRow)(in, w, r, out, n);
}

void sensorRow(const float* const* rows, const float* w, int r, const float* gauss, float shot, float read2,
               uint8_t* out, size_t n) {
  HWY_DYNAMIC_DISPATCH(SensorRow)(rows, w, r, gauss, shot, read2, out, n);
}

void sensorPrepare(const float* const* rows, const float* w, int r, bool with_noise, float shot, float read2,
                   float* s, float* sigma, size_t n) {
  HWY_DYNAMIC_DISPATCH(SensorPrepare)(rows, w, r, with_noise, shot, read2, s, sigma, n);
}

void sensorRowUniform(const float* s, const float* sigma, const float* gauss, uint8_t* out, size_t n) {
  HWY_DYNAMIC_DISPATCH(SensorRowUniform)(s, sigma, gauss, out, n);
}
}  // namespace stickies::rig::kernels
#endif
