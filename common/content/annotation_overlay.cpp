#include "content/annotation_overlay.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace stickies::content {

AnnotationOverlay::AnnotationOverlay(std::vector<Anchor> anchors, double radius_px)
    : anchors_(std::move(anchors)), radius_px_(radius_px) {}

std::optional<Vec2> AnnotationOverlay::projectorPoint(const Quad& surface_texels, const Mat3& content_h,
                                                      const Vec2& texel) {
  const auto to_unit = homographyFrom4(surface_texels, rectQuad(0, 0, 1, 1));
  if (!to_unit) return std::nullopt;
  const Eigen::Vector3d p = content_h * (*to_unit) * Eigen::Vector3d(texel.x(), texel.y(), 1.0);
  if (!(std::abs(p.z()) > 1e-12)) return std::nullopt;
  const Vec2 q(p.x() / p.z(), p.y() / p.z());
  if (!q.allFinite()) return std::nullopt;
  return q;
}

int AnnotationOverlay::draw(const Quad& surface_texels, const Mat3& content_h, double level,
                            std::array<cv::Mat, 3>& planes) const {
  int inside = 0;
  const cv::Size size = planes[0].size();
  const int r = std::max(2, static_cast<int>(std::lround(radius_px_)));
  for (const Anchor& a : anchors_) {
    const auto p = projectorPoint(surface_texels, content_h, a.texel);
    if (!p || p->x() < -4 * r || p->y() < -4 * r || p->x() > size.width + 4 * r || p->y() > size.height + 4 * r)
      continue;
    ++inside;
    // Sub-pixel centre (shift 4: 1/16 px) so that the disc's centroid is where the anchor is.
    constexpr int kShift = 4;
    const cv::Point c(static_cast<int>(std::lround(p->x() * (1 << kShift))),
                      static_cast<int>(std::lround(p->y() * (1 << kShift))));
    const cv::Point text_at(static_cast<int>(p->x()) + r + 3, static_cast<int>(p->y()) + r / 2);
    for (int ch = 0; ch < 3; ++ch) {
      const double v = std::clamp(a.bgr[ch] * level, 0.0, 255.0);
      cv::circle(planes[static_cast<size_t>(ch)], c, (r + 2) << kShift, cv::Scalar(0), cv::FILLED, cv::LINE_AA,
                 kShift);
      cv::circle(planes[static_cast<size_t>(ch)], c, r << kShift, cv::Scalar(v), cv::FILLED, cv::LINE_AA, kShift);
      if (!a.label.empty())
        cv::putText(planes[static_cast<size_t>(ch)], a.label, text_at, cv::FONT_HERSHEY_SIMPLEX,
                    std::max(0.4, radius_px_ / 10.0), cv::Scalar(v), std::max(1, r / 5), cv::LINE_AA);
    }
  }
  return inside;
}

}  // namespace stickies::content
