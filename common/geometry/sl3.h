#pragma once
// The SL(3) parameterisation of a homography increment used by ESM
// (Benhimane & Malis 2007): H(x) = exp(sum_i x_i A_i) with the eight
// generators below. Increments are composed on the right: H <- H * H(x),
// so x lives in the template's coordinates.
//
//   A1 = [0 0 1; 0 0 0; 0 0 0]   translation u
//   A2 = [0 0 0; 0 0 1; 0 0 0]   translation v
//   A3 = [0 1 0; 0 0 0; 0 0 0]   shear u by v
//   A4 = [0 0 0; 1 0 0; 0 0 0]   shear v by u
//   A5 = diag(1, -1, 0)          anisotropic scale
//   A6 = diag(0, -1, 1)          isotropic scale (with A5)
//   A7 = [0 0 0; 0 0 0; 1 0 0]   projective u
//   A8 = [0 0 0; 0 0 0; 0 1 0]   projective v
//
// The warp Jacobian at x = 0 for the template point (u, v), which ESM needs
// per pixel, is written out in sl3WarpJacobianRow (no 3x3 algebra per pixel).
#include <Eigen/Core>

namespace stickies {

using Vec8 = Eigen::Matrix<double, 8, 1>;

/// sum_i x_i A_i (traceless).
Eigen::Matrix3d sl3Algebra(const Vec8& x);

/// exp(sum_i x_i A_i), by scaling and squaring of a Taylor series: exact to
/// double precision for the increments ESM produces, determinant 1.
Eigen::Matrix3d sl3Exp(const Vec8& x);

/// Row of the 1x8 ESM Jacobian for one pixel: g^T * dw/dx at (u, v), where g
/// is the image gradient with respect to (u, v).
template <typename T>
inline void sl3WarpJacobianRow(T u, T v, T gu, T gv, T* row) {
  const T radial = gu * u + gv * v;
  row[0] = gu;
  row[1] = gv;
  row[2] = gu * v;
  row[3] = gv * u;
  row[4] = gu * u - gv * v;
  row[5] = -gu * u - T(2) * gv * v;
  row[6] = -u * radial;
  row[7] = -v * radial;
}

}  // namespace stickies
