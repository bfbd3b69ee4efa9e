#pragma once
// Decides, frame by frame, whether tracking still holds (DESIGN sec. 5).
// Immediate loss: a pose that is not finite, a degenerate or non-convex quad,
// or one that leaves the image. Persistent loss: the surface residual or the
// surface/fiducial corner disagreement above its threshold for N consecutive
// frames (a single bad frame is only SUSPECT).
// A disagreement while the fiducial is tracked where the projector drew it
// (`fiducial_as_drawn`, tracking/drawn_fiducial.h) is not bad: the fiducial
// was drawn off the sheet (a stalled controller or projector while the sheet
// moved on), both trackers hold, and the controller re-places it; the
// content is hidden meanwhile by the controller's own misalignment rule.
#include <string_view>

#include "geometry/quad.h"
#include "tracking/esm.h"

namespace stickies {

enum class TrackingState : uint8_t { kTracking, kSuspect, kLost };
enum class LossReason : uint8_t { kNone, kNotFinite, kDegenerate, kOutsideImage, kDiverged, kResidual, kDisagreement };
std::string_view toString(TrackingState s);
std::string_view toString(LossReason r);

struct LossConfig {
  double max_residual = 40.0;          ///< surface photometric RMS (8-bit units)
  double max_disagreement_px = 12.0;   ///< RMS between surface and fiducial corners
  int frames = 5;                      ///< consecutive bad frames before LOST
  double image_width = 640, image_height = 480;
  double min_area = 64.0;              ///< px^2
};

class LossDetector {
 public:
  explicit LossDetector(LossConfig cfg = {}) : cfg_(cfg) {}
  TrackingState update(const esm::Result& surface, const esm::Result& fiducial, bool fiducial_as_drawn = false);
  void reset() { bad_ = 0, state_ = TrackingState::kTracking, reason_ = LossReason::kNone; }
  TrackingState state() const { return state_; }
  LossReason reason() const { return reason_; }
  int consecutiveBad() const { return bad_; }
  /// Frames whose disagreement the drawn fiducial explained (not counted bad).
  long drawnOffSheet() const { return drawn_off_sheet_; }

 private:
  LossConfig cfg_;
  int bad_ = 0;
  long drawn_off_sheet_ = 0;
  TrackingState state_ = TrackingState::kTracking;
  LossReason reason_ = LossReason::kNone;
};

}  // namespace stickies
