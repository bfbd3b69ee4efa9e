#include "geometry/quad.h"

#include <algorithm>
#include <cmath>

namespace stickies {

double cornerRms(const Quad& a, const Quad& b) {
  double s = 0.0;
  for (int i = 0; i < 4; ++i) s += (a[i] - b[i]).squaredNorm();
  return std::sqrt(s / 4.0);
}

double maxCornerDistance(const Quad& a, const Quad& b) {
  double d = 0.0;
  for (int i = 0; i < 4; ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

std::string_view toString(QuadStatus s) {
  switch (s) {
    case QuadStatus::kOk: return "ok";
    case QuadStatus::kNotFinite: return "not finite";
    case QuadStatus::kDegenerate: return "degenerate";
    case QuadStatus::kNotConvex: return "not convex";
    case QuadStatus::kOutsideImage: return "outside image";
  }
  return "unknown";
}

double signedArea(const Quad& q) {
  double a = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Vec2& p = q[i];
    const Vec2& n = q[(i + 1) % 4];
    a += p.x() * n.y() - n.x() * p.y();
  }
  return 0.5 * a;
}

bool allFinite(const Quad& q) {
  for (const Vec2& p : q)
    if (!p.allFinite()) return false;
  return true;
}

QuadStatus checkQuad(const Quad& q, const QuadLimits& lim) {
  for (const Vec2& p : q)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return QuadStatus::kNotFinite;
  for (int i = 0; i < 4; ++i)
    if ((q[(i + 1) % 4] - q[i]).norm() < lim.min_side) return QuadStatus::kDegenerate;
  const double area = signedArea(q);
  if (std::abs(area) < lim.min_area) return QuadStatus::kDegenerate;
  // Convex and simple iff every consecutive turn has the sign of the area.
  for (int i = 0; i < 4; ++i) {
    const Vec2 e0 = q[(i + 1) % 4] - q[i];
    const Vec2 e1 = q[(i + 2) % 4] - q[(i + 1) % 4];
    const double cross = e0.x() * e1.y() - e0.y() * e1.x();
    if (cross * area <= 0.0) return QuadStatus::kNotConvex;
  }
  if (lim.image_width > 0.0 && lim.image_height > 0.0) {
    for (const Vec2& p : q) {
      if (p.x() < -lim.margin || p.y() < -lim.margin || p.x() > lim.image_width - 1 + lim.margin ||
          p.y() > lim.image_height - 1 + lim.margin)
        return QuadStatus::kOutsideImage;
    }
  }
  return QuadStatus::kOk;
}

PixelBox pixelBox(const Quad& q, int width, int height) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const Vec2& p : q) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return {};
    x0 = std::min(x0, p.x());
    y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x());
    y1 = std::max(y1, p.y());
  }
  PixelBox b;
  b.x0 = static_cast<int>(std::max(0.0, std::floor(x0)));
  b.y0 = static_cast<int>(std::max(0.0, std::floor(y0)));
  b.x1 = static_cast<int>(std::min(width - 1.0, std::ceil(x1)));
  b.y1 = static_cast<int>(std::min(height - 1.0, std::ceil(y1)));
  return b;
}

Quad unitSquare() { return rectQuad(0, 0, 1, 1); }

Quad rectQuad(double x, double y, double w, double h) {
  return {Vec2(x, y), Vec2(x + w, y), Vec2(x + w, y + h), Vec2(x, y + h)};
}

}  // namespace stickies
