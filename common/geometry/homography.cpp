#include "geometry/homography.h"

#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace stickies {
namespace {

bool allFinite(std::span<const Vec2> pts) {
  for (const Vec2& p : pts)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return false;
  return true;
}

std::optional<Mat3> normalised(const Mat3& H) {
  if (!H.allFinite()) return std::nullopt;
  if (std::abs(H(2, 2)) > 1e-12) {
    Mat3 out = H / H(2, 2);
    if (!out.allFinite()) return std::nullopt;
    return out;
  }
  const double n = H.norm();
  if (n < 1e-300) return std::nullopt;
  return Mat3(H / n);
}

// Similarity that moves the centroid to 0 and the mean distance to sqrt(2).
Mat3 hartleyNormaliser(std::span<const Vec2> pts) {
  Vec2 c = Vec2::Zero();
  for (const Vec2& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  double d = 0.0;
  for (const Vec2& p : pts) d += (p - c).norm();
  d /= static_cast<double>(pts.size());
  const double s = d > 1e-12 ? std::sqrt(2.0) / d : 1.0;
  Mat3 T;
  T << s, 0, -s * c.x(), 0, s, -s * c.y(), 0, 0, 1;
  return T;
}

// Three of four points collinear (relative to the quad's size)?
bool hasCollinearTriple(const Quad& q) {
  double scale = 0.0;
  for (int i = 0; i < 4; ++i) scale = std::max(scale, (q[i] - q[(i + 1) % 4]).norm());
  if (scale <= 0.0) return true;
  for (int skip = 0; skip < 4; ++skip) {
    Vec2 t[3];
    int k = 0;
    for (int i = 0; i < 4; ++i)
      if (i != skip) t[k++] = q[i];
    const Vec2 a = t[1] - t[0], b = t[2] - t[0];
    if (std::abs(a.x() * b.y() - a.y() * b.x()) < 1e-9 * scale * scale) return true;
  }
  return false;
}

}  // namespace

std::optional<Mat3> homographyFrom4(const Quad& src, const Quad& dst) {
  if (!allFinite(src) || !allFinite(dst)) return std::nullopt;
  if (hasCollinearTriple(src) || hasCollinearTriple(dst)) return std::nullopt;
  // Conditioning matters for pixel-scale coordinates: normalise both sides.
  const Mat3 Ts = hartleyNormaliser(src), Td = hartleyNormaliser(dst);
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> b;
  for (int i = 0; i < 4; ++i) {
    const Vec2 s = applyH(Ts, src[i]);
    const Vec2 d = applyH(Td, dst[i]);
    A.row(2 * i) << s.x(), s.y(), 1, 0, 0, 0, -d.x() * s.x(), -d.x() * s.y();
    A.row(2 * i + 1) << 0, 0, 0, s.x(), s.y(), 1, -d.y() * s.x(), -d.y() * s.y();
    b(2 * i) = d.x();
    b(2 * i + 1) = d.y();
  }
  Eigen::FullPivLU<Eigen::Matrix<double, 8, 8>> lu(A);
  if (!lu.isInvertible()) return std::nullopt;
  const Eigen::Matrix<double, 8, 1> h = lu.solve(b);
  Mat3 Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  return normalised(Td.inverse() * Hn * Ts);
}

std::optional<Mat3> homographyLeastSquares(std::span<const Vec2> src, std::span<const Vec2> dst) {
  const size_t n = src.size();
  if (n < 4 || dst.size() != n || !allFinite(src) || !allFinite(dst)) return std::nullopt;
  const Mat3 Ts = hartleyNormaliser(src), Td = hartleyNormaliser(dst);
  Eigen::MatrixXd A(2 * n, 9);
  for (size_t i = 0; i < n; ++i) {
    const Vec2 s = applyH(Ts, src[i]);
    const Vec2 d = applyH(Td, dst[i]);
    A.row(2 * i) << s.x(), s.y(), 1, 0, 0, 0, -d.x() * s.x(), -d.x() * s.y(), -d.x();
    A.row(2 * i + 1) << 0, 0, 0, s.x(), s.y(), 1, -d.y() * s.x(), -d.y() * s.y(), -d.y();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  // The null space must be one-dimensional: the second smallest singular value
  // clearly above zero.
  if (sv(7) < 1e-9 * sv(0)) return std::nullopt;
  const Eigen::VectorXd h = svd.matrixV().col(8);
  Mat3 Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  return normalised(Td.inverse() * Hn * Ts);
}

Quad applyH(const Mat3& H, const Quad& q) {
  Quad out;
  for (int i = 0; i < 4; ++i) out[i] = applyH(H, q[i]);
  return out;
}

bool isUsableHomography(const Mat3& H, double max_condition) {
  if (!H.allFinite()) return false;
  // Singular values are the square roots of the eigenvalues of H^T H.
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(H.transpose() * H, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
  if (!(ev(0) > 0.0)) return false;
  return std::sqrt(ev(2) / ev(0)) < max_condition;
}

}  // namespace stickies
