#include "command_check.h"

#include <cmath>

#include "geometry/homography.h"
#include "support/convert.h"

namespace stickies::projector {
namespace {
std::string checkQuadField(const double (&c)[4][2], const CommandLimits& l, const char* what) {
  QuadLimits q;
  q.image_width = l.width_px;
  q.image_height = l.height_px;
  q.margin = l.margin_px;
  q.min_area = l.min_area_px2;
  const Quad quad = svc::toQuad(c);
  switch (checkQuad(quad, q)) {
    case QuadStatus::kOk:
      // TL, TR, BR, BL is clockwise in image coordinates; the other order
      // would show the content mirrored.
      return signedArea(quad) > 0 ? std::string() : std::string(what) + " in the wrong order (mirrored)";
    case QuadStatus::kNotFinite: return std::string(what) + " not finite";
    case QuadStatus::kOutsideImage: return std::string(what) + " outside the projector image";
    default: return std::string(what) + " degenerate (too small, not convex or wrong order)";
  }
}
}  // namespace

std::string checkCommand(const projector_cmd_t& cmd, const CommandLimits& l) {
  switch (cmd.mode) {
    case projector_cmd_t::MODE_HOLD:
    case projector_cmd_t::MODE_BLANK: return {};
    case projector_cmd_t::MODE_INIT: return checkQuadField(cmd.init_rect, l, "init rectangle");
    case projector_cmd_t::MODE_TRACK: {
      std::string why = checkQuadField(cmd.fiducial_corners, l, "fiducial corners");
      if (!why.empty()) return why;
      const Mat3 h = svc::toMat3(cmd.content_h);
      if (!h.allFinite() || !isUsableHomography(h)) return "content homography not finite or singular";
      // The content homography must put the content's corners on the fiducial corners.
      const Quad want = svc::toQuad(cmd.fiducial_corners), unit = unitSquare();
      for (int i = 0; i < 4; ++i)
        if (!((applyH(h, unit[i]) - want[i]).norm() < 0.5)) return "content homography disagrees with the corners";
      return {};
    }
    default: return "unknown mode " + std::to_string(cmd.mode);
  }
}

}  // namespace stickies::projector
