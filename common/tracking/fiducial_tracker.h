#pragma once
// Fiducial tracking: where is the projected F / ~F in this frame?
//
// Once the surface pose is known, the camera image is divided by the all-off
// template I- seen through that pose. The texture cancels: a pixel lit by a
// white cell becomes ~ I+bar/I-bar, an unlit one ~ 1, whatever the surface
// reflectance. ESM then aligns a binary template of the pattern (48 x 48 by
// default, values I+bar/I-bar and 1) to that normalised image.
// When the ambient light is too low to divide by (I-bar < 16 in 8-bit units,
// as in the paper), one of two fallbacks is used:
//  - kDivideByIPlus (default, ours): divide by I+ instead; lit ~ 1, unlit ~
//    I-bar/I+bar. The texture still cancels, and I+ is bright.
//  - kGainAdapted (the paper's): the raw image with a uniform gain against a
//    binary template of values I+bar / I-bar. The texture does not cancel;
//    on the seeded low-ambient test cases it converged in 3 of 20, the
//    I+ division in 20 of 20 (docs/tracking.md).
#include "tracking/esm.h"
#include "tracking/fiducial_pattern.h"
#include "tracking/frame_roi.h"
#include "tracking/templates.h"

namespace stickies {

enum class LowAmbientMode : uint8_t { kDivideByIPlus, kGainAdapted };

struct FiducialTrackerConfig {
  int template_size = 48;
  int iterations = 5;                   ///< paper: 5 at run time, 15 in the evaluation
  double low_ambient_threshold = 16.0;  ///< I-bar below this: gain-adapted fallback
  LowAmbientMode low_ambient_mode = LowAmbientMode::kDivideByIPlus;
  /// Weight each pixel of the normalised image by (I- / I-bar)^2, the inverse
  /// of its noise variance: dark texture is noisy after division (ours; the
  /// paper weights uniformly).
  bool inverse_variance_weights = true;
  double template_blur_sigma = 0.0;     ///< template px. Keep ~0: ESM's mean-gradient Jacobian biases the
                                        ///< corners inward when template and image edges differ in blur
                                        ///< (measured: 1.5-2 px at sigma 1, see docs/tracking.md)
  double stop_step_px = 1e-3;
  int min_pixels = 64;
  int forward_iterations = 0;  ///< last iterations with the image-only Jacobian (esm::Options)
  /// Divide by the 2x templates (iminus_fine): ~0.03 px lower median error on
  /// the rig's stand-ins, ~20% slower (the 224 px divisor leaves the cache).
  bool fine_divisor = false;
  /// Re-sample the divisor only when the estimate moved more than this
  /// (camera px) since the last sampling; 0 = every iteration.
  double divisor_resample_px = 0.2;
  FiducialLayout layout;
};

class FiducialTracker {
 public:
  explicit FiducialTracker(FiducialTrackerConfig cfg = {});

  /// Builds the I- texel image and the binary templates of both polarities.
  bool setTemplates(const TrackingTemplates& templates);
  bool ready() const { return ready_; }
  /// True when the gain-adapted fallback is in use (I-bar below threshold).
  bool lowAmbient() const { return low_ambient_; }

  /// Tracks the fiducial of polarity `p` from `fiducial_prev`, normalising
  /// through the current surface estimate `surface_now` (camera px).
  esm::Result track(const FrameRoi& roi, Polarity p, const Quad& surface_now, const Quad& fiducial_prev);
  const FiducialTrackerConfig& config() const { return cfg_; }

 private:
  FiducialTrackerConfig cfg_;
  bool ready_ = false, low_ambient_ = false;
  TexelImage divisor_;  ///< I-, or I+ in the low-ambient fallback
  int divisor_n_ = 0;
  float divisor_mean_ = 0.0f;
  esm::TemplatePoints points_[2];
  esm::Scratch scratch_;
};

}  // namespace stickies
