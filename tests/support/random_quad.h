// Seeded random quads around an image, for tests that compare a fast path
// with its reference on placements of every kind.
#pragma once

#include <cmath>
#include <random>

#include "geometry/homography.h"

namespace stickies::test {

/// How far around the image, and how large, randomQuad's quads are (px).
struct QuadSpread {
  double width = 1024, height = 768;  ///< the image the quads are placed around
  double margin = 200;                ///< corners up to this far outside it; centres up to half of it
  double min_side = 2, side_span = 500;  ///< side = min_side + side_span * u * u (mostly small)
};

/// A rotated, scaled, perspective-distorted square (each corner moved by up
/// to 40 % of the side) somewhere around the image, sometimes partly or
/// wholly outside it; one in eight is four independent random points (often
/// not convex: the homography then has a pole inside the quad's box).
inline Quad randomQuad(std::mt19937_64& rng, const QuadSpread& s = {}) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Quad q;
  if (rng() % 8 == 0) {
    for (Vec2& p : q) p = Vec2(-s.margin + (s.width + 2 * s.margin) * u(rng), -s.margin + (s.height + 2 * s.margin) * u(rng));
    return q;
  }
  const double cx = -s.margin / 2 + (s.width + s.margin) * u(rng), cy = -s.margin / 2 + (s.height + s.margin) * u(rng);
  const double side = s.min_side + s.side_span * u(rng) * u(rng), a = 6.283 * u(rng);
  const double c = std::cos(a), sn = std::sin(a);
  const Vec2 unit[4] = {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)};
  for (int i = 0; i < 4; ++i) {
    const double x = unit[i].x() * (1 + 0.4 * (2 * u(rng) - 1)), y = unit[i].y() * (1 + 0.4 * (2 * u(rng) - 1));
    q[static_cast<size_t>(i)] = Vec2(cx + 0.5 * side * (c * x - sn * y), cy + 0.5 * side * (sn * x + c * y));
  }
  return q;
}

}  // namespace stickies::test
