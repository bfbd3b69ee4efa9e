#pragma once
// Where the projector image goes in a display window: scaled uniformly to
// fit, centred, black around it (a 1024 x 768 projector on a 1920 x 1080
// monitor: scale 1.40625, 240 px black bars left and right). Nearest
// neighbour, so binary patterns stay binary. Pure.
#include <opencv2/core.hpp>

#include "geometry/quad.h"

namespace stickies::display {

struct Placement {
  double scale = 1.0;  ///< window px per projector px (the fit asked for)
  cv::Rect rect;       ///< the projector image in the window, window px (sizes rounded)
  cv::Size projector;  ///< the projector image's size
};

/// Largest uniform fit of `projector` into `window` (both at least 1 x 1),
/// centred. `max_scale` > 0 caps the scale (1: never enlarge).
Placement fitPlacement(cv::Size projector, cv::Size window, double max_scale = 0.0);

/// A projector pixel position (pixel-centre convention: pixel (i, j) is the
/// point (i, j)) in window pixels.
Vec2 toWindow(const Placement& p, const Vec2& projector_px);
Quad toWindow(const Placement& p, const Quad& projector_px);

/// Draws `projector8u` (CV_8UC1) into `window8u` (CV_8UC1, allocated to
/// `window` when it differs): black outside p.rect, nearest neighbour inside.
void placeInto(const cv::Mat& projector8u, const Placement& p, cv::Size window, cv::Mat& window8u);

}  // namespace stickies::display
