#pragma once
// Quadrilaterals: the four control points the trackers and the controller
// talk about (surface corners, fiducial corners), and the checks that stop a
// bad one from going further down the pipeline.
//
// Corner order everywhere in stickies: top-left, top-right, bottom-right,
// bottom-left of the template / projector rectangle, i.e. the images of
// (0,0), (1,0), (1,1), (0,1) in quad-normalised coordinates.
#include <Eigen/Core>
#include <array>
#include <string_view>

namespace stickies {

using Vec2 = Eigen::Vector2d;
using Quad = std::array<Vec2, 4>;

/// Root mean square of the four corner distances, in the quads' units (px).
double cornerRms(const Quad& a, const Quad& b);
/// The largest of the four corner distances |a_i - b_i| (NaN corners are
/// skipped by std::max: pass finite quads).
double maxCornerDistance(const Quad& a, const Quad& b);

/// Why a quad may not be used.
enum class QuadStatus {
  kOk,
  kNotFinite,     ///< a coordinate is NaN or infinite
  kDegenerate,    ///< area below the minimum, or a side shorter than the minimum
  kNotConvex,     ///< self-intersecting or concave (the homography folds the plane)
  kOutsideImage,  ///< a corner lies outside the image bounds (with margin)
};
std::string_view toString(QuadStatus s);

struct QuadLimits {
  double min_area = 16.0;     ///< px^2
  double min_side = 2.0;      ///< px
  double image_width = 0.0;   ///< <= 0: no image-bounds check
  double image_height = 0.0;
  double margin = 0.0;        ///< px a corner may lie outside the image
};

/// Checks in the order of the enum: finite, then size, then convexity, then bounds.
QuadStatus checkQuad(const Quad& q, const QuadLimits& limits = {});

/// Every coordinate finite.
bool allFinite(const Quad& q);

/// Signed area (shoelace); positive for clockwise order in image coordinates
/// (y down), which is the order of the corner convention above.
double signedArea(const Quad& q);

/// The pixels (inclusive bounds) of a width x height image that the quad's
/// bounding box touches; empty (x0 > x1) when it misses the image or a corner
/// is not finite.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  bool empty() const { return x0 > x1 || y0 > y1; }
};
PixelBox pixelBox(const Quad& q, int width, int height);

/// Axis-aligned unit square corners in the corner order: (0,0),(1,0),(1,1),(0,1).
Quad unitSquare();

/// The rectangle [x, x+w] x [y, y+h] in the corner order.
Quad rectQuad(double x, double y, double w, double h);

}  // namespace stickies
