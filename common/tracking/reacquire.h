#pragma once
// Re-acquisition: finding the first initialisation's surface again in a
// WHITE capture (the projector's whole image lit), wherever the sheet is
// now, so that tracking goes on with the same templates on the same sheet
// points instead of a new initialisation (docs/supervision.md,
// "Re-acquisition").
//
//   1. Features: ORB keypoints of the reference, I+ itself (the WHITE
//      capture of the initialisation over the surface quad, so only points
//      on the sheet; any process holding the templates can make it, a
//      restarted one too), matched to the live WHITE capture (Hamming,
//      Lowe's ratio test).
//   2. Geometry: a RANSAC homography reference -> live over the matches;
//      the reference corners through it are the coarse estimate.
//   3. Refinement: ESM of I+ over all its pixels with a uniform gain (the
//      capture is lit like I+ was), from the coarse estimate.
//   4. Verification, so that a frame without the sheet, or another sheet,
//      locks onto nothing: enough RANSAC inliers, a convex quad of
//      plausible area, ESM converged, and the normalised cross-correlation
//      of the live capture over the refined quad with I+ at least min_ncc.
//
// A failed search is a result, not an exception. Pure code: no LCM.
#include <optional>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/quad.h"
#include "tracking/templates.h"

namespace stickies {

struct ReacquireConfig {
  int max_features = 2000;       ///< ORB keypoints in the live capture
  int reference_features = 800;  ///< ORB keypoints kept inside the reference quad
  int fast_threshold = 8;        ///< ORB's FAST threshold, 8-bit DN (OpenCV's 20 finds 3 corners on a
                                 ///< smooth 130 px sheet of 140 DN contrast, 8 finds ~200)
  double ratio = 0.8;            ///< Lowe's ratio test on the two nearest matches
  int min_inliers = 12;          ///< RANSAC inliers needed
  double ransac_px = 3.0;        ///< RANSAC reprojection threshold, camera px
  double min_area_ratio = 0.25;  ///< refined quad area / reference quad area, both ways
  int esm_iterations = 15;
  double min_ncc = 0.7;          ///< live capture over the refined quad vs I+
};

/// What re-acquisition looks for, made from the templates.
struct ReacquireReference {
  std::vector<cv::Point2f> points;  ///< keypoints, px of the reference image
  cv::Mat descriptors;              ///< their ORB descriptors, one row each
  Quad corners{};                   ///< the surface quad in the reference image
  bool valid() const { return !descriptors.empty() && descriptors.rows == static_cast<int>(points.size()); }
};

/// From I+ (with a mirrored border of kReferenceBorder px for ORB's patch);
/// nullopt for invalid templates or fewer than min_inliers keypoints (a
/// surface without corners to match).
std::optional<ReacquireReference> makeReacquireReference(const TrackingTemplates& templates,
                                                         const ReacquireConfig& cfg = {});
inline constexpr int kReferenceBorder = 32;

enum class ReacquireFailure : uint8_t { kNone, kBadInput, kFewMatches, kNoHomography, kBadQuad, kDiverged, kLowNcc };
std::string_view toString(ReacquireFailure f);

struct ReacquireResult {
  ReacquireFailure failure = ReacquireFailure::kBadInput;
  Quad corners{};    ///< camera px of the live capture (valid when ok())
  int matches = 0;   ///< ratio-test matches
  int inliers = 0;   ///< RANSAC inliers
  double ncc = 0.0;  ///< of the refined quad (0 before step 4)
  bool ok() const { return failure == ReacquireFailure::kNone; }
};

/// Searches `white` (CV_8UC1, the whole projector lit) for the surface of
/// `ref` / `templates`.
ReacquireResult reacquire(const ReacquireReference& ref, const TrackingTemplates& templates, const cv::Mat& white,
                          const ReacquireConfig& cfg = {});

/// Step 4's geometry: a convex quad inside the image whose area is within
/// [min_area_ratio, 1 / min_area_ratio] of the templates' quad.
bool plausibleReacquiredQuad(const Quad& q, const TrackingTemplates& templates, int image_width, int image_height,
                              double min_area_ratio);
/// Step 4's appearance: NCC of `white` sampled over `corners` with I+ (0
/// when the quad cannot be sampled).
double reacquiredNcc(const cv::Mat& white, const Quad& corners, const TrackingTemplates& templates);

/// Normalised cross-correlation of two same-size CV_32FC1 images; 0 when
/// either is flat.
double normalisedCrossCorrelation(const cv::Mat& a, const cv::Mat& b);

}  // namespace stickies
