#pragma once
// The projector's image and its init rectangle, as the projector, the
// controller and the supervisor's re-initialisation all read them from the
// `projector` section (one parser, one set of checks, one default).
#include <vector>

#include "geometry/quad.h"
#include "util/config.h"

namespace stickies::support {

struct ProjectorGeometry {
  double width_px = 1024, height_px = 768;           ///< projector image, px
  Quad init_rect = rectQuad(351.5, 223.5, 320, 320);  ///< projector.init_rect_px: where the init frames go
};

/// projector.{width_px, height_px, init_rect_px}; ConfigError naming the key
/// for a size under 16 x 16 or a rectangle that is not [x, y, w, h] inside
/// the image with w, h > 8.
inline ProjectorGeometry parseProjectorGeometry(const Config& root) {
  ProjectorGeometry g;
  const Config p = root.sectionOr("projector");
  g.width_px = p.get<double>("width_px", g.width_px);
  g.height_px = p.get<double>("height_px", g.height_px);
  if (!(g.width_px >= 16 && g.height_px >= 16))
    throw ConfigError(p.where("width_px") + ": projector size must be at least 16 x 16");
  if (p.has("init_rect_px")) {
    const auto r = p.get<std::vector<double>>("init_rect_px");
    if (r.size() != 4 || !(r[2] > 8 && r[3] > 8) || r[0] < 0 || r[1] < 0 || r[0] + r[2] > g.width_px ||
        r[1] + r[3] > g.height_px)
      throw ConfigError(p.where("init_rect_px") + ": expected [x, y, width, height] inside the projector image");
    g.init_rect = rectQuad(r[0], r[1], r[2], r[3]);
  }
  return g;
}

}  // namespace stickies::support
