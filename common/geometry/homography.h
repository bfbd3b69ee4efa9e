#pragma once
// Plane-to-plane homographies: estimation from point pairs and application.
// A homography H maps homogeneous points p' ~ H p; all functions here keep
// H normalised to H(2,2) = 1 when that is possible and report failure (never
// a NaN matrix) when the points do not determine one.
#include <optional>
#include <span>

#include <Eigen/Core>
#include <Eigen/LU>

#include "geometry/quad.h"

namespace stickies {

using Mat3 = Eigen::Matrix3d;

/// Exact homography taking src[i] to dst[i] for the four pairs (8x8 solve).
/// nullopt when three of either set are collinear or a value is not finite.
std::optional<Mat3> homographyFrom4(const Quad& src, const Quad& dst);

/// Least-squares homography (normalised DLT, Hartley) for n >= 4 pairs.
/// nullopt for n < 4, mismatched sizes, non-finite input or a rank-deficient
/// configuration.
std::optional<Mat3> homographyLeastSquares(std::span<const Vec2> src, std::span<const Vec2> dst);

/// p' = H p with the perspective division. The result is not finite when p
/// maps to infinity; callers check with checkQuad or std::isfinite.
inline Vec2 applyH(const Mat3& H, const Vec2& p) {
  const Eigen::Vector3d q = H * Eigen::Vector3d(p.x(), p.y(), 1.0);
  return Vec2(q.x() / q.z(), q.y() / q.z());
}

Quad applyH(const Mat3& H, const Quad& q);

/// True when every entry is finite and the matrix is invertible with a
/// condition number below max_condition (2-norm).
bool isUsableHomography(const Mat3& H, double max_condition = 1e9);

}  // namespace stickies
