#pragma once
// Re-acquisition near a prediction: where the sheet should be now, from the
// poses tracked before the loss, searched by coarse-to-fine ESM of I+ in the
// WHITE capture (docs/supervision.md, "Re-acquisition").
//
// The global search (tracking/reacquire.h: ORB over the whole frame) takes
// 20-40 ms on this machine. In real time the sheet moves on meanwhile (on
// the 4 Hz circle, 10-20 mm), so the pose it finds is stale by the time the
// trackers use it, tracking from it fails, and the loop asks again. Around
// a prediction, a pyramid (each level half the size of the one below, the
// template resized alike) widens ESM's basin by 2^(levels-1), and the whole
// search is a few ms over a crop.
//
//   1. crop: the bounding box of all starts grown by margin_px;
//   2. from each start: at the coarsest level, the translation that best
//      correlates I+ as drawn at the start pose with the crop (the whole
//      crop is the basin); then ESM (all pixels, uniform gain: the capture
//      is lit like I+ was) at each level from the coarser result (a level
//      that diverges keeps the estimate);
//   3. verification as the global search's step 4 (reacquire.h:
//      `verifyReacquired`): converged at full resolution, a convex quad of
//      plausible area, NCC with I+ at least min_ncc. The start whose result
//      correlates best wins.
// Nothing found is a result (the caller goes on with the global search).
// Pure code: no LCM, no clock.
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/quad.h"
#include "tracking/reacquire.h"
#include "tracking/templates.h"

namespace stickies {

struct NearSearchConfig {
  int levels = 4;          ///< pyramid levels (1 = full resolution only); the template is n >> (levels - 1) px at the top
  int margin_px = 96;      ///< crop margin around the starts, camera px (the largest error it can correct)
  int iterations = 20;     ///< ESM iterations per level
  double min_ncc = 0.9;    ///< of the result with I+ (stricter than the global search's 0.7: on a smooth
                           ///< texture a lock 27 px off correlated 0.85; right ones 0.95-0.99)
  double min_area_ratio = 0.25;
};

/// Searches `white` (CV_8UC1, the projector's whole image lit) for the
/// surface of `templates` from each quad of `starts` (camera px). kBadInput
/// for no start, invalid templates or image.
ReacquireResult reacquireNear(const TrackingTemplates& templates, const cv::Mat& white, const std::vector<Quad>& starts,
                              const NearSearchConfig& cfg = {});

/// Runs both searches (this one and the global one) once on a synthetic
/// scene: the first call in a process pays OpenCV's first-use costs (a
/// promoted spare's first search took 145 ms against 1-3 ms later), which a
/// service pays at start-up instead. Returns whether both found the sheet.
bool warmUpReacquisition();

}  // namespace stickies
