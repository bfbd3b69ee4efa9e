#include "tracking/fiducial_tracker.h"

#include "tracking/samplers.h"

namespace stickies {

FiducialTracker::FiducialTracker(FiducialTrackerConfig cfg) : cfg_(std::move(cfg)) {}

bool FiducialTracker::setTemplates(const TrackingTemplates& t) {
  ready_ = false;
  if (!t.valid() || cfg_.template_size < 8) return false;
  low_ambient_ = t.iminus_mean < cfg_.low_ambient_threshold;
  const bool by_iplus = low_ambient_ && cfg_.low_ambient_mode == LowAmbientMode::kDivideByIPlus;
  const bool fine = cfg_.fine_divisor && !t.iminus_fine.empty() && !t.iplus_fine.empty();
  const cv::Mat& divisor = by_iplus ? (fine ? t.iplus_fine : t.iplus) : (fine ? t.iminus_fine : t.iminus);
  divisor_.build(divisor);
  divisor_n_ = divisor.rows;
  divisor_mean_ = static_cast<float>(by_iplus ? t.iplus_mean : t.iminus_mean);
  float lit = static_cast<float>(t.iplus_mean / std::max(t.iminus_mean, 1e-6)), unlit = 1.0f;
  if (low_ambient_ && by_iplus) {
    lit = 1.0f;
    unlit = static_cast<float>(t.iminus_mean / t.iplus_mean);
  } else if (low_ambient_) {
    lit = static_cast<float>(t.iplus_mean);
    unlit = static_cast<float>(t.iminus_mean);
  }
  for (Polarity p : {Polarity::kF, Polarity::kNotF}) {
    const cv::Mat tpl = cfg_.layout.makeTemplate(cfg_.template_size, p, lit, unlit, cfg_.template_blur_sigma);
    templatePointsFromImage(tpl, points_[static_cast<int>(p)]);
  }
  scratch_.reserve(cfg_.template_size * cfg_.template_size);
  ready_ = true;
  return true;
}

esm::Result FiducialTracker::track(const FrameRoi& roi, Polarity p, const Quad& surface_now,
                                   const Quad& fiducial_prev) {
  esm::Result bad;
  bad.corners = fiducial_prev;
  bad.corners_by_iteration.fill(fiducial_prev);
  if (!ready_ || roi.empty()) return bad;
  if (checkQuad(fiducial_prev) != QuadStatus::kOk || checkQuad(surface_now) != QuadStatus::kOk) return bad;
  const auto Pf = esm::poseFromCorners(fiducial_prev);
  const auto Ps = esm::poseFromCorners(surface_now);
  if (!Pf || !Ps) return bad;
  esm::Options opt;
  opt.max_iterations = cfg_.iterations;
  opt.stop_step_px = cfg_.stop_step_px;
  opt.min_pixels = cfg_.min_pixels;
  opt.forward_iterations = cfg_.forward_iterations;
  opt.limits.image_width = roi.imageWidth();
  opt.limits.image_height = roi.imageHeight();
  const esm::TemplatePoints& pts = points_[static_cast<int>(p)];
  if (low_ambient_ && cfg_.low_ambient_mode == LowAmbientMode::kGainAdapted) {
    const CameraSampler sampler{&roi};
    return esm::align<CameraSampler, esm::UniformGain>(pts, sampler, *Pf, opt, scratch_);
  }
  // camera px -> surface-centred -> divisor template px
  const Mat3 to_divisor = templatePixelToCentred(divisor_n_).inverse() * Ps->inverse();
  NormalisedSampler sampler{&roi, &divisor_, to_divisor, divisor_mean_, cfg_.inverse_variance_weights};
  sampler.resample_px = cfg_.divisor_resample_px;
  scratch_.divisor.fresh = false;
  return esm::align<NormalisedSampler, esm::NoAppearance>(pts, sampler, *Pf, opt, scratch_);
}

}  // namespace stickies
