// Geometry: homographies, SL(3), quad checks. Seeded, tolerances stated.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>
#include <unsupported/Eigen/MatrixFunctions>

#include "geometry/homography.h"
#include "geometry/sl3.h"

using namespace stickies;

namespace {
Mat3 randomHomography(cv::RNG& rng) {
  Mat3 H;
  H << rng.uniform(0.5, 1.5), rng.uniform(-0.3, 0.3), rng.uniform(-50., 50.),  //
      rng.uniform(-0.3, 0.3), rng.uniform(0.5, 1.5), rng.uniform(-50., 50.),   //
      rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3), 1.0;
  return H;
}
}  // namespace

TEST(Homography, FourPointsExact) {
  cv::RNG rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const Mat3 H = randomHomography(rng);
    const Quad src = rectQuad(rng.uniform(0., 100.), rng.uniform(0., 100.), rng.uniform(50., 300.),
                              rng.uniform(50., 300.));
    const Quad dst = applyH(H, src);
    const auto est = homographyFrom4(src, dst);
    ASSERT_TRUE(est);
    // Tolerance: 1e-6 px on points, 1e-6 relative on the matrix.
    EXPECT_LT(cornerRms(applyH(*est, src), dst), 1e-6);
    EXPECT_LT((*est - H).norm() / H.norm(), 1e-6);
  }
}

TEST(Homography, LeastSquaresWithNoise) {
  cv::RNG rng(11);
  const Mat3 H = randomHomography(rng);
  std::vector<Vec2> src, dst;
  for (int i = 0; i < 200; ++i) {
    const Vec2 p(rng.uniform(0., 640.), rng.uniform(0., 480.));
    src.push_back(p);
    dst.push_back(applyH(H, p) + Vec2(rng.gaussian(0.5), rng.gaussian(0.5)));
  }
  const auto est = homographyLeastSquares(src, dst);
  ASSERT_TRUE(est);
  // 200 points with 0.5 px noise: the fitted map is within 0.2 px RMS of the truth.
  double s = 0;
  for (const Vec2& p : src) s += (applyH(*est, p) - applyH(H, p)).squaredNorm();
  EXPECT_LT(std::sqrt(s / src.size()), 0.2);
}

TEST(Homography, DegenerateInputsGiveNothing) {
  const Quad sq = rectQuad(0, 0, 10, 10);
  Quad collinear = {Vec2(0, 0), Vec2(5, 0), Vec2(10, 0), Vec2(0, 10)};
  EXPECT_FALSE(homographyFrom4(sq, collinear));
  EXPECT_FALSE(homographyFrom4(collinear, sq));
  Quad nan = sq;
  nan[2].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(homographyFrom4(sq, nan));
  Quad same = {Vec2(1, 1), Vec2(1, 1), Vec2(1, 1), Vec2(1, 1)};
  EXPECT_FALSE(homographyFrom4(same, sq));
  std::vector<Vec2> few = {Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)};
  EXPECT_FALSE(homographyLeastSquares(few, few));
}

TEST(Sl3, ExpMatchesEigenAndHasUnitDeterminant) {
  cv::RNG rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    Vec8 x;
    const double scale = trial < 100 ? 0.1 : 2.0;
    for (int i = 0; i < 8; ++i) x(i) = rng.uniform(-scale, scale);
    const Eigen::Matrix3d A = sl3Algebra(x);
    EXPECT_NEAR(A.trace(), 0.0, 1e-15);
    const Eigen::Matrix3d ref = A.exp();
    const Eigen::Matrix3d ours = sl3Exp(x);
    EXPECT_LT((ours - ref).norm() / ref.norm(), 1e-11);
    EXPECT_NEAR(ours.determinant(), 1.0, 1e-9);
  }
}

TEST(Sl3, WarpJacobianMatchesFiniteDifferences) {
  // d/dx_i of the warped point at x = 0 against central differences of exp.
  cv::RNG rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const double u = rng.uniform(-1., 1.), v = rng.uniform(-1., 1.);
    const double gu = rng.uniform(-1., 1.), gv = rng.uniform(-1., 1.);
    double row[8];
    sl3WarpJacobianRow(u, v, gu, gv, row);
    for (int i = 0; i < 8; ++i) {
      Vec8 dx = Vec8::Zero();
      const double h = 1e-6;
      dx(i) = h;
      const Vec2 p1 = applyH(sl3Exp(dx), Vec2(u, v));
      const Vec2 p0 = applyH(sl3Exp(-dx), Vec2(u, v));
      const Vec2 d = (p1 - p0) / (2 * h);
      EXPECT_NEAR(row[i], gu * d.x() + gv * d.y(), 1e-7) << "generator " << i;
    }
  }
}

TEST(Quad, Checks) {
  QuadLimits lim;
  lim.image_width = 640;
  lim.image_height = 480;
  EXPECT_EQ(checkQuad(rectQuad(10, 10, 100, 100), lim), QuadStatus::kOk);
  Quad bow = {Vec2(10, 10), Vec2(110, 10), Vec2(30, 110), Vec2(110, 90)};  // self-intersecting, area != 0
  EXPECT_EQ(checkQuad(bow, lim), QuadStatus::kNotConvex);
  Quad concave = {Vec2(10, 10), Vec2(110, 10), Vec2(30, 30), Vec2(10, 110)};
  EXPECT_EQ(checkQuad(concave, lim), QuadStatus::kNotConvex);
  EXPECT_EQ(checkQuad(rectQuad(10, 10, 0.5, 100), lim), QuadStatus::kDegenerate);
  EXPECT_EQ(checkQuad(rectQuad(600, 10, 100, 100), lim), QuadStatus::kOutsideImage);
  Quad inf = rectQuad(10, 10, 100, 100);
  inf[1].y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(checkQuad(inf, lim), QuadStatus::kNotFinite);
  EXPECT_NEAR(cornerRms(rectQuad(0, 0, 1, 1), rectQuad(3, 4, 1, 1)), 5.0, 1e-12);
}

TEST(Homography, Usability) {
  EXPECT_TRUE(isUsableHomography(Mat3::Identity()));
  Mat3 sing = Mat3::Identity();
  sing(1, 1) = 0;
  EXPECT_FALSE(isUsableHomography(sing));
  Mat3 nan = Mat3::Identity();
  nan(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(isUsableHomography(nan));
}
