#include "tracking/frame_crop.h"

#include <algorithm>
#include <cmath>

namespace stickies {
namespace {

bool finiteQuad(const Quad& q) {
  for (const Vec2& p : q)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return false;
  return true;
}

CropRect whole(int width, int height) { return CropRect{0, 0, width, height, true}; }

}  // namespace

void CropChooser::onSurface(int64_t seq, bool tracked, const Quad& corners) {
  if (!tracked || !finiteQuad(corners) || seq <= surface_seq_) return;
  surface_seq_ = seq;
  surface_ = corners;
  if (init_pending_ && seq > init_after_seq_) init_pending_ = false;
}

void CropChooser::onFiducial(int64_t seq, bool tracked, const Quad& corners) {
  if (!tracked || !finiteQuad(corners) || seq <= fiducial_seq_) return;
  fiducial_seq_ = seq;
  fiducial_ = corners;
}

void CropChooser::onInitRequest(int64_t latest_seq) {
  init_pending_ = true;
  init_after_seq_ = std::max(init_after_seq_, latest_seq);
}

void CropChooser::requestFull(int frames) { full_left_ = std::max(full_left_, frames); }

CropRect CropChooser::choose(int64_t seq, int width, int height) {
  if (full_left_ > 0) {
    --full_left_;
    return whole(width, height);
  }
  if (init_pending_ || surface_seq_ < 0 || seq - surface_seq_ > s_.max_age_frames) return whole(width, height);
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  auto add = [&](const Quad& q) {
    for (const Vec2& p : q) {
      xmin = std::min(xmin, p.x());
      ymin = std::min(ymin, p.y());
      xmax = std::max(xmax, p.x());
      ymax = std::max(ymax, p.y());
    }
  };
  add(surface_);
  if (fiducial_seq_ >= 0 && seq - fiducial_seq_ <= s_.max_age_frames) add(fiducial_);
  // Clamped before the casts, so that absurd corners stay defined.
  const double lo = -1e6, hi = 1e6;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::clamp(xmin, lo, hi))) - s_.margin_px);
  const int y0 = std::max(0, static_cast<int>(std::floor(std::clamp(ymin, lo, hi))) - s_.margin_px);
  const int x1 = std::min(width, static_cast<int>(std::ceil(std::clamp(xmax, lo, hi))) + s_.margin_px + 1);
  const int y1 = std::min(height, static_cast<int>(std::ceil(std::clamp(ymax, lo, hi))) + s_.margin_px + 1);
  // The quads left the image: only a search of the whole frame finds them.
  if (x1 - x0 < 3 || y1 - y0 < 3) return whole(width, height);
  const bool all = x0 == 0 && y0 == 0 && x1 == width && y1 == height;
  return CropRect{x0, y0, x1 - x0, y1 - y0, all};
}

}  // namespace stickies
