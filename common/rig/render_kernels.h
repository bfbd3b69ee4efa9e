#pragma once
// SIMD row kernels of the renderer (Highway, dispatched at run time): the
// per-pixel scene radiance, the separable blur and the sensor model.
// Internal to common/rig.
#include <cstddef>
#include <cstdint>

namespace stickies::rig::kernels {

/// Per-row scratch of the SIMD geometry kernel (texel indices, bilinear
/// weights, projector byte offsets; -1 = none). Each array holds at least
/// round_up(width, kScratchLanes) values.
struct GeometryScratch {
  static constexpr size_t kScratchLanes = 64;  ///< >= the widest vector, in lanes
  int32_t* texel = nullptr;
  float* au = nullptr;
  float* av = nullptr;
  int32_t* byte[4] = {nullptr, nullptr, nullptr, nullptr};
};

/// One camera row of scene radiance (before blur and noise). Homographies are
/// given as row bases (value at x = 0 of this row) and per-pixel steps, so a
/// pixel costs one multiply-add per coordinate and two divisions.
struct GeometryRow {
  // camera px -> padded texel of the chosen level (numerators u, v, denominator w)
  float tu = 0, du = 0, tv = 0, dv = 0, tw = 0, dw = 0;
  // camera px -> projector px; two sub-rows (y -+ 1/4) when samples == 4, else [0]
  float pu[2] = {0, 0}, pv[2] = {0, 0}, pw[2] = {0, 0};
  float dpu = 0, dpv = 0, dpw = 0;
  float umin = 0, umax = 0, vmin = 0, vmax = 0;  ///< the sheet, padded texels
  const uint64_t* quads = nullptr;                ///< TextureLevel::quads, row-major
  int32_t quad_stride = 0;                        ///< quads per row (< 2^24 quads in all)
  /// Pattern bytes read as aligned 32-bit words (a gather needs 32-bit lanes):
  /// pixel (x, y) is byte pat_offset + y pat_stride + x of pat_words. The
  /// buffer must start 4-aligned and hold a whole number of words.
  const uint32_t* pat_words = nullptr;
  int32_t pat_offset = 0, pat_stride = 0;
  float pat_w = 0, pat_h = 0;  ///< projector size, px
  bool lit = false;            ///< the projector lights the face the camera sees
  int samples = 1;             ///< projector samples per pixel: 1 or 4
  // Light in DN per 16-bit reflectance unit (the quads hold 65535 rho):
  float unlit = 0;       ///< g A / 65535
  float per_level = 0;   ///< g P / (255 * 65535), per pattern level
  float background = 0;  ///< g B, DN
  GeometryScratch* scratch = nullptr;  ///< SIMD version only
};
void geometryRow(const GeometryRow& p, float* out, size_t n);
/// The same in plain scalar C++: the reference the SIMD version is tested
/// against, and the HWY_SCALAR target.
void geometryRowReference(const GeometryRow& p, float* out, size_t n);

/// out[x] = sum_{k=-r..r} w[|k|] in[x + k] for x in [0, n). `in` points at
/// pixel 0 of a row with r valid (replicated) values before and after.
void blurRow(const float* in, const float* w, int r, float* out, size_t n);

/// The sensor: s = sum_k w[|k|] rows[r + k][x] (vertical blur over 2r+1 row
/// pointers; r = 0 is a copy), then, when `gauss` is not null,
/// s + sqrt(shot * s + read2) * gauss[x] (shot noise with variance
/// shot * s, read noise with variance read2, one Gaussian draw), rounded to
/// nearest, saturated to [0, 255].
void sensorRow(const float* const* rows, const float* w, int r, const float* gauss, float shot, float read2,
               uint8_t* out, size_t n);

/// sensorRow split in two for rows whose whole blur window is background
/// (most rows): sensorPrepare writes, per x, the blurred signal s and, when
/// `with_noise`, the noise's standard deviation sqrt(max(shot s + read2, 0))
/// (computed once per frame setting, not per row); sensorRowUniform then
/// gives exactly the bytes sensorRow gives for those rows: the same
/// operations in the same order, only the per-row work left.
void sensorPrepare(const float* const* rows, const float* w, int r, bool with_noise, float shot, float read2,
                   float* s, float* sigma, size_t n);
void sensorRowUniform(const float* s, const float* sigma, const float* gauss, uint8_t* out, size_t n);

}  // namespace stickies::rig::kernels
