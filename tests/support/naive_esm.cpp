#include "naive_esm.h"

#include <Eigen/Dense>

#include "geometry/sl3.h"
#include "tracking/esm.h"
#include "tracking/templates.h"

namespace stickies::testing {
namespace {
double bilinear(const cv::Mat& img, double x, double y, bool& ok) {
  const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
  if (ix < 0 || iy < 0 || ix + 1 >= img.cols || iy + 1 >= img.rows) {
    ok = false;
    return 0.0;
  }
  const double ax = x - ix, ay = y - iy;
  const uint8_t* r0 = img.ptr<uint8_t>(iy);
  const uint8_t* r1 = img.ptr<uint8_t>(iy + 1);
  ok = true;
  return (1 - ax) * (1 - ay) * r0[ix] + ax * (1 - ay) * r0[ix + 1] + (1 - ax) * ay * r1[ix] + ax * ay * r1[ix + 1];
}
}  // namespace

Quad naiveEsm(const cv::Mat& tpl, const cv::Mat& image, const Quad& start, int iterations, cv::Mat& warped,
              cv::Mat& valid) {
  const int n = tpl.rows;
  Mat3 P = *esm::poseFromCorners(start);
  const Mat3 S = templatePixelToCentred(n);
  for (int it = 0; it < iterations; ++it) {
    const Mat3 M = P * S;  // template px -> camera px
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        bool ok;
        const Vec2 c = applyH(M, Vec2(x, y));
        warped.at<float>(y, x) = static_cast<float>(bilinear(image, c.x(), c.y(), ok));
        valid.at<uint8_t>(y, x) = ok;
      }
    Eigen::Matrix<double, 8, 8> A = Eigen::Matrix<double, 8, 8>::Zero();
    Eigen::Matrix<double, 8, 1> b = Eigen::Matrix<double, 8, 1>::Zero();
    for (int y = 1; y < n - 1; ++y)
      for (int x = 1; x < n - 1; ++x) {
        if (!valid.at<uint8_t>(y, x) || !valid.at<uint8_t>(y, x - 1) || !valid.at<uint8_t>(y, x + 1) ||
            !valid.at<uint8_t>(y - 1, x) || !valid.at<uint8_t>(y + 1, x))
          continue;
        const double s = 0.5 * n;  // template px -> centred units
        const double wgx = 0.5 * (warped.at<float>(y, x + 1) - warped.at<float>(y, x - 1)) * s;
        const double wgy = 0.5 * (warped.at<float>(y + 1, x) - warped.at<float>(y - 1, x)) * s;
        const double tgx = 0.5 * (tpl.at<float>(y, x + 1) - tpl.at<float>(y, x - 1)) * s;
        const double tgy = 0.5 * (tpl.at<float>(y + 1, x) - tpl.at<float>(y - 1, x)) * s;
        const double u = 2.0 * (x + 0.5) / n - 1.0, v = 2.0 * (y + 0.5) / n - 1.0;
        Eigen::Matrix<double, 8, 1> j;
        sl3WarpJacobianRow(u, v, 0.5 * (wgx + tgx), 0.5 * (wgy + tgy), j.data());
        const double r = warped.at<float>(y, x) - tpl.at<float>(y, x);
        A += j * j.transpose();
        b -= j * r;
      }
    const Eigen::Matrix<double, 8, 1> dx = A.ldlt().solve(b);
    if (!dx.allFinite()) break;
    P = P * sl3Exp(dx);
  }
  return esm::poseCorners(P);
}

}  // namespace stickies::testing
