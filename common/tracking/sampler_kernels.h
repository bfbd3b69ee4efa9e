#pragma once
// SIMD kernels of the samplers and of pixel selection (Highway, compiled for
// every x86 target and dispatched at run time: AVX-512, AVX2, SSE4, scalar).
#include <cstdint>

#include "tracking/frame_roi.h"

namespace stickies {

/// For n template points (u, v): (x, y) = H(u, v) in texel coordinates of an
/// image of size width x height (h: row-major 3x3, float), bilinear value and
/// image gradient from the texels, gradient taken to (u, v) through the
/// warp's Jacobian. Writes val, gu, gv and valid (1 inside, 0 outside; the
/// others 0 outside) for a whole number of SIMD vectors: the arrays need 64
/// floats of padding past n. Returns the number of valid points.
int warpAndBlend(const float* h, const float* u, const float* v, int n, const RoiTexel* texels, int width, int height,
                 float* val, float* gu, float* gv, float* valid);

/// Interior texels of one image row: for x in [x_begin, x_end) (x-1 and x+1
/// must exist), (value, central d/dx, yscale (dn - up), 0) into out[4 (x - x_begin)...].
void fillTexelRow(const uint8_t* row, const uint8_t* up, const uint8_t* dn, int x_begin, int x_end, float yscale,
                  float* out);

/// Pixel selection of the surface tracker: out[i] = 1 when (s, t) = g(u_i, v_i)
/// lies in a lit cell of the chessboard whose grid lines are lines[0..L) on
/// both axes, at least (es, et) from every line; else 0. Cell (i, j) is lit
/// when (i + j) % 2 == odd_lit (0 for F, 1 for ~F). g: row-major 3x3.
void erodedLitMask(const float* g, const float* u, const float* v, int n, const float* lines, int L, int odd_lit,
                   float es, float et, float* out);

}  // namespace stickies
