#include "tracking/surface_tracker.h"

#include <cmath>

#include "tracking/lock_check.h"
#include "tracking/sampler_kernels.h"
#include "tracking/samplers.h"

namespace stickies {

SurfaceTracker::SurfaceTracker(SurfaceTrackerConfig cfg) : cfg_(std::move(cfg)) {}

bool SurfaceTracker::setTemplates(const TrackingTemplates& templates) {
  if (!templates.valid()) return false;
  n_ = templates.iplus.rows;
  templatePointsFromImage(templates.iplus, all_);
  selected_.reserve(all_.count);
  // Fill the selection buffers to full size once so select() never grows them.
  selected_.clear();
  for (int i = 0; i < all_.count; ++i) selected_.push(0, 0, 0, 0, 0);
  selected_.clear();
  scratch_.reserve(all_.count);
  mask_.assign(static_cast<size_t>(all_.count) + 64, 0.0f);
  lines_.assign(cfg_.layout.lines().begin(), cfg_.layout.lines().end());
  return true;
}

void SurfaceTracker::select(Polarity p, const Mat3& Ps, const Mat3& Pf) {
  selected_.clear();
  // G: surface-centred -> fiducial-centred coordinates.
  const Mat3 G = Pf.inverse() * Ps;
  // Erosion radius in fiducial (s, t) units: template px -> centred units
  // (2/n), through G's local scale at the centre, then centred -> (s, t) (1/2).
  const double w0 = G(2, 2);
  const double x0 = G(0, 2) / w0, y0 = G(1, 2) / w0;
  const double det = ((G(0, 0) - x0 * G(2, 0)) * (G(1, 1) - y0 * G(2, 1)) -
                      (G(0, 1) - x0 * G(2, 1)) * (G(1, 0) - y0 * G(2, 0))) /
                     (w0 * w0);
  const double scale = std::sqrt(std::abs(det));
  const double e = cfg_.erosion_px * scale / n_;
  // (s, t) = (G(u, v) + 1) / 2 as one homography, in float for the kernel.
  Mat3 half;
  half << 0.5, 0, 0.5, 0, 0.5, 0.5, 0, 0, 1;
  const Mat3 Gst = half * G;
  float g[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) g[3 * r + c] = static_cast<float>(Gst(r, c));
  const float e_f = static_cast<float>(e);
  // F lights cells with (i + j) even; ~F the odd ones.
  erodedLitMask(g, all_.u.data(), all_.v.data(), all_.count, lines_.data(), static_cast<int>(lines_.size()),
                p == Polarity::kF ? 0 : 1, e_f, e_f, mask_.data());
  for (int i = 0; i < all_.count; ++i)
    if (mask_[i] != 0.0f) selected_.push(all_.u[i], all_.v[i], all_.t[i], all_.tgu[i], all_.tgv[i]);
}

esm::Result SurfaceTracker::track(const FrameRoi& roi, Polarity p, const Quad& surface_prev,
                                  const Quad& fiducial_prev) {
  ncc_ = NAN;
  esm::Result bad;
  bad.corners = surface_prev;
  bad.corners_by_iteration.fill(surface_prev);
  if (!ready() || roi.empty()) return bad;
  if (checkQuad(surface_prev) != QuadStatus::kOk) return bad;
  const auto Ps = esm::poseFromCorners(surface_prev);
  if (!Ps) return bad;
  esm::Options opt;
  opt.max_iterations = cfg_.iterations;
  opt.stop_step_px = cfg_.stop_step_px;
  opt.min_pixels = cfg_.min_pixels;
  opt.limits.image_width = roi.imageWidth();
  opt.limits.image_height = roi.imageHeight();
  opt.limits.margin = 0.0;
  const CameraSampler sampler{&roi};
  const esm::TemplatePoints* points = &all_;
  if (cfg_.pixel_selection) {
    if (checkQuad(fiducial_prev) != QuadStatus::kOk) return bad;
    const auto Pf = esm::poseFromCorners(fiducial_prev);
    if (!Pf) return bad;
    select(p, *Ps, *Pf);
    points = &selected_;
  }
  const esm::Result r = cfg_.gain ? esm::align<CameraSampler, esm::UniformGain>(*points, sampler, *Ps, opt, scratch_)
                                  : esm::align<CameraSampler, esm::NoAppearance>(*points, sampler, *Ps, opt, scratch_);
  if (r.ok()) ncc_ = lockNcc(*points, scratch_);
  return r;
}

}  // namespace stickies
