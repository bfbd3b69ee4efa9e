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

/// The error a missed crop stands for, px: the next margins grow by twice it.
constexpr double kMissErrorPx = 8.0;

}  // namespace

bool CropChooser::Track::add(int64_t at_seq, const Quad& q, int64_t max_gap) {
  if (!finiteQuad(q) || at_seq <= seq) return false;
  const bool chained = seq >= 0 && at_seq - seq <= max_gap;
  prev_seq = chained ? seq : -1;
  prev = last;
  seq = at_seq;
  last = q;
  return true;
}

Quad CropChooser::Track::at(int64_t at_seq) const {
  if (prev_seq < 0 || at_seq <= seq) return last;
  const double k = static_cast<double>(at_seq - seq) / static_cast<double>(seq - prev_seq);
  Quad q;
  for (size_t i = 0; i < q.size(); ++i) q[i] = last[i] + (last[i] - prev[i]) * k;
  return q;
}

void CropChooser::onSurface(int64_t seq, bool tracked, const Quad& corners) {
  if (!tracked || !finiteQuad(corners) || seq <= surface_.seq) return;
  const bool after_init = init_pending_ && seq > init_after_seq_;
  error_px_ *= 0.9;
  const Prediction& p = predicted_surface_[static_cast<size_t>(seq) % predicted_surface_.size()];
  if (p.seq == seq && !after_init) observeError(p.quad, corners);
  surface_.add(seq, corners, s_.max_age_frames);
  if (after_init) {
    init_pending_ = false;
    // A re-initialisation can move the quads anywhere: no velocity and no
    // error record from before it.
    surface_.prev_seq = -1;
    fiducial_ = Track{};
    error_px_ = 0;
  }
}

void CropChooser::observeError(const Quad& predicted, const Quad& q) {
  double e = 0;
  for (size_t i = 0; i < q.size(); ++i) e = std::max(e, (predicted[i] - q[i]).norm());
  error_px_ = std::max(error_px_, e);
}

void CropChooser::onFiducial(int64_t seq, bool tracked, const Quad& corners) {
  if (!tracked || !fiducial_.add(seq, corners, s_.max_age_frames)) return;
  const Prediction& p = predicted_fiducial_[static_cast<size_t>(seq) % predicted_fiducial_.size()];
  if (p.seq == seq) observeError(p.quad, corners);
}

void CropChooser::onMissed(int64_t) {
  requestFull(1);
  error_px_ = std::max(error_px_, kMissErrorPx);
}

void CropChooser::onInitRequest(int64_t latest_seq) {
  init_pending_ = true;
  init_after_seq_ = std::max(init_after_seq_, latest_seq);
}

void CropChooser::requestFull(int frames) { full_left_ = std::max(full_left_, frames); }

int CropChooser::marginPx() const {
  const double extra = std::min(static_cast<double>(s_.max_extra_px), std::ceil(2.0 * error_px_));
  return s_.margin_px + static_cast<int>(extra);
}

CropRect CropChooser::choose(int64_t seq, int width, int height) {
  if (full_left_ > 0) {
    --full_left_;
    return whole(width, height);
  }
  if (init_pending_ || surface_.seq < 0 || seq - surface_.seq > s_.max_age_frames) return whole(width, height);
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  auto add = [&](const Quad& q) {
    for (const Vec2& p : q) {
      xmin = std::min(xmin, p.x());
      ymin = std::min(ymin, p.y());
      xmax = std::max(xmax, p.x());
      ymax = std::max(ymax, p.y());
    }
  };
  // The surface tracker starts from its last tracked poses: of seq - 1 when
  // it keeps up, older when it skipped frames, but never older than the
  // answers capture has. The fiducial tracker starts from the surface of seq.
  // At a constant velocity the box of the last answer and the predictions
  // for seq - 1 and seq holds every pose in between.
  add(surface_.last);
  add(surface_.at(seq - 1));
  const Quad now = surface_.at(seq);
  add(now);
  predicted_surface_[static_cast<size_t>(seq) % predicted_surface_.size()] = Prediction{seq, now};
  // Both trackers start from their last tracked fiducial: of seq - 1 at the latest.
  if (fiducial_.seq >= 0 && seq - fiducial_.seq <= s_.max_age_frames) {
    add(fiducial_.last);
    const Quad before = fiducial_.at(seq - 1);
    add(before);
    predicted_fiducial_[static_cast<size_t>(seq - 1) % predicted_fiducial_.size()] = Prediction{seq - 1, before};
  }
  const int margin = marginPx();
  // Clamped before the casts, so that absurd corners stay defined.
  const double lo = -1e6, hi = 1e6;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::clamp(xmin, lo, hi))) - margin);
  const int y0 = std::max(0, static_cast<int>(std::floor(std::clamp(ymin, lo, hi))) - margin);
  const int x1 = std::min(width, static_cast<int>(std::ceil(std::clamp(xmax, lo, hi))) + margin + 1);
  const int y1 = std::min(height, static_cast<int>(std::ceil(std::clamp(ymax, lo, hi))) + margin + 1);
  // The quads left the image: only a search of the whole frame finds them.
  if (x1 - x0 < 3 || y1 - y0 < 3) return whole(width, height);
  const bool all = x0 == 0 && y0 == 0 && x1 == width && y1 == height;
  return CropRect{x0, y0, x1 - x0, y1 - y0, all};
}

}  // namespace stickies
