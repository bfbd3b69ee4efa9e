#pragma once
// Is the surface lock on the sheet its template shows? (docs/tracking.md,
// "Wrong locks".)
//
// ESM converges to the nearest minimum: started from a pose the sheet has
// moved away from (a resume after a restart, a frame after a jump), it can
// settle on another part of the sheet, or on the background, with a residual
// the loss detector's absolute threshold lets through (it is in DN and must
// allow dark, low-contrast sheets). The normalised cross-correlation of the
// warped live pixels with the template over the same pixels (the ones ESM
// used: the lit cells) does not depend on contrast or gain: a lock on the
// right sheet points correlates (lowest 0.989-0.998 over the lock-step loop
// runs: still, circle, camera shake, moving start-up init, standby
// takeover), a lock elsewhere does not (-0.2 to 0.6 on another sheet).
//
// The rule: a tracked frame with ncc below min_ncc is doubtful; `frames`
// consecutive doubtful frames are a wrong lock, which the caller treats as
// a loss (it answers the frames untracked; the supervisor re-acquires).
// A frame with ncc at or above min_ncc ends the run. Untracked frames
// (NaN) are neutral. Sticky until reset() (new templates, a resume).
// Pure code: no LCM, no clock.
#include "tracking/esm.h"

namespace stickies {

struct LockCheckConfig {
  double min_ncc = 0.8;  ///< below: doubtful (0 = the check is off)
  int frames = 3;        ///< consecutive doubtful frames before a wrong lock
};

enum class LockVerdict : uint8_t { kTrusted, kDoubtful, kWrong };

class LockCheck {
 public:
  explicit LockCheck(LockCheckConfig cfg = {}) : cfg_(cfg) {}
  /// `ncc` of this frame's lock, NaN for a frame that was not tracked.
  LockVerdict update(double ncc);
  void reset() { doubtful_ = 0, verdict_ = LockVerdict::kTrusted; }
  LockVerdict verdict() const { return verdict_; }
  int consecutiveDoubtful() const { return doubtful_; }

 private:
  LockCheckConfig cfg_;
  int doubtful_ = 0;
  LockVerdict verdict_ = LockVerdict::kTrusted;
};

/// NCC of the warped values in `s` (valid points only) with the template
/// values of `tp`, as left by the last esm::align call; NaN for fewer than
/// 16 valid points or a flat template, 0 for a flat live patch.
double lockNcc(const esm::TemplatePoints& tp, const esm::Scratch& s);

}  // namespace stickies
