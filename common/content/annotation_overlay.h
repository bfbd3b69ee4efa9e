#pragma once
// Annotations anchored to places on the surface texture (a city on a map, a
// word on a page): each anchor is a point in texture px (the print's image,
// pixel-centre convention), drawn in projector px where that point is now.
//
// The chain: texture px -> the content unit square through the surface
// corners in texture px (where the content's corners sit on the print: the
// initialisation's anchor points), then the command's content_h (unit
// square -> projector px). So an anchor follows the surface exactly as far
// as the content does, and may lie outside the content rectangle (the
// projector lights the whole frame). Labels are drawn upright in projector
// px (readable, their size follows the marker's), markers as filled discs
// with a dark ring.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/homography.h"
#include "geometry/quad.h"

namespace stickies::content {

struct Anchor {
  std::string label;
  Vec2 texel{0, 0};                    ///< texture px
  cv::Scalar bgr{0, 255, 255};         ///< marker and label colour, 0..255 per channel
};

class AnnotationOverlay {
 public:
  explicit AnnotationOverlay(std::vector<Anchor> anchors = {}, double radius_px = 8.0);
  bool empty() const { return anchors_.empty(); }
  const std::vector<Anchor>& anchors() const { return anchors_; }

  /// The projector px of texture point `texel` for content corners at
  /// `surface_texels` (TL TR BR BL) and content homography `content_h`;
  /// nullopt when the quad is degenerate or the point maps to infinity.
  static std::optional<Vec2> projectorPoint(const Quad& surface_texels, const Mat3& content_h, const Vec2& texel);

  /// Draws every anchor into the three channel planes (B, G, R; CV_8UC1,
  /// projector size) with value colour * level / 255. Returns how many were
  /// inside the picture.
  int draw(const Quad& surface_texels, const Mat3& content_h, double level, std::array<cv::Mat, 3>& planes) const;

 private:
  std::vector<Anchor> anchors_;
  double radius_px_;
};

}  // namespace stickies::content
