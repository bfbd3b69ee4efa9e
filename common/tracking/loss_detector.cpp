#include "tracking/loss_detector.h"

namespace stickies {

std::string_view toString(TrackingState s) {
  switch (s) {
    case TrackingState::kTracking: return "tracking";
    case TrackingState::kSuspect: return "suspect";
    case TrackingState::kLost: return "lost";
  }
  return "unknown";
}

std::string_view toString(LossReason r) {
  switch (r) {
    case LossReason::kNone: return "none";
    case LossReason::kNotFinite: return "not finite";
    case LossReason::kDegenerate: return "degenerate quad";
    case LossReason::kOutsideImage: return "outside image";
    case LossReason::kDiverged: return "diverged";
    case LossReason::kResidual: return "residual above threshold";
    case LossReason::kDisagreement: return "surface/fiducial disagreement";
  }
  return "unknown";
}

TrackingState LossDetector::update(const esm::Result& s, const esm::Result& f, bool fiducial_as_drawn) {
  if (state_ == TrackingState::kLost) return state_;  // sticky until reset() (re-initialisation)
  QuadLimits lim;
  lim.image_width = cfg_.image_width;
  lim.image_height = cfg_.image_height;
  lim.min_area = cfg_.min_area;
  LossReason immediate = LossReason::kNone;
  for (const Quad* q : {&s.corners, &f.corners}) {
    switch (checkQuad(*q, lim)) {
      case QuadStatus::kOk: break;
      case QuadStatus::kNotFinite: immediate = LossReason::kNotFinite; break;
      case QuadStatus::kDegenerate:
      case QuadStatus::kNotConvex: immediate = LossReason::kDegenerate; break;
      case QuadStatus::kOutsideImage: immediate = LossReason::kOutsideImage; break;
    }
    if (immediate != LossReason::kNone) break;
  }
  if (immediate != LossReason::kNone) {
    reason_ = immediate;
    state_ = TrackingState::kLost;
    return state_;
  }
  LossReason soft = LossReason::kNone;
  if (!s.ok() || !f.ok())
    soft = LossReason::kDiverged;
  else if (!(s.residual_rms <= cfg_.max_residual))
    soft = LossReason::kResidual;
  else if (!(cornerRms(s.corners, f.corners) <= cfg_.max_disagreement_px)) {
    if (fiducial_as_drawn)
      ++drawn_off_sheet_;
    else
      soft = LossReason::kDisagreement;
  }
  if (soft == LossReason::kNone) {
    bad_ = 0;
    reason_ = LossReason::kNone;
    state_ = TrackingState::kTracking;
    return state_;
  }
  ++bad_;
  reason_ = soft;
  state_ = bad_ >= cfg_.frames ? TrackingState::kLost : TrackingState::kSuspect;
  return state_;
}

}  // namespace stickies
