#pragma once
// The two SIMD passes every sampler is made of (Highway, run-time dispatch):
//  1. warpCoordinates: (x, y) = H(u, v) for a block of points, the warp's
//     Jacobian, the texel index and bilinear weights (index -1 outside);
//  2. blendTexels: per point, four 16-byte texel loads weighted into
//     (value, d/dx, d/dy), then the chain rule to d/du, d/dv. No gathers:
//     the four neighbours are two pairs of adjacent 16-byte loads, cheaper
//     than 12 lane gathers here.
#include "tracking/esm.h"
#include "tracking/frame_roi.h"

namespace stickies {

/// h: row-major 3x3 homography (float), mapping template (u, v) to texel
/// coordinates of an image of size width x height.
void warpCoordinates(const float* h, const float* u, const float* v, int n, int width, int height,
                     esm::WarpBuffers& out);
/// Writes value, gradient w.r.t. (u, v) and validity (0/1) per point;
/// returns the number of valid points.
int blendTexels(const RoiTexel* texels, int width, int n, const esm::WarpBuffers& w, float* val, float* gu,
                float* gv, float* valid);

/// Pixel selection of the surface tracker: out[i] = 1 when (s, t) = g(u_i, v_i)
/// lies in a lit cell of the chessboard whose grid lines are lines[0..L) on
/// both axes, at least (es, et) from every line; else 0. Cell (i, j) is lit
/// when (i + j) % 2 == odd_lit (0 for F, 1 for ~F). g: row-major 3x3.
void erodedLitMask(const float* g, const float* u, const float* v, int n, const float* lines, int L, int odd_lit,
                   float es, float et, float* out);

}  // namespace stickies
