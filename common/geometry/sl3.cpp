#include "geometry/sl3.h"

#include <cmath>

namespace stickies {

Eigen::Matrix3d sl3Algebra(const Vec8& x) {
  Eigen::Matrix3d A;
  A << x(4), x(2), x(0),  //
      x(3), -x(4) - x(5), x(1),  //
      x(6), x(7), x(5);
  return A;
}

Eigen::Matrix3d sl3Exp(const Vec8& x) {
  Eigen::Matrix3d A = sl3Algebra(x);
  const double norm = A.cwiseAbs().rowwise().sum().maxCoeff();  // inf-norm
  int squarings = 0;
  if (std::isfinite(norm) && norm > 0.25) squarings = static_cast<int>(std::ceil(std::log2(norm / 0.25)));
  if (squarings > 60) squarings = 60;  // absurd input: keep the loop bounded
  A /= std::ldexp(1.0, squarings);
  Eigen::Matrix3d term = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d sum = Eigen::Matrix3d::Identity();
  for (int k = 1; k <= 12; ++k) {
    term = term * A / static_cast<double>(k);
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

}  // namespace stickies
