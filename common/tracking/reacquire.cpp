#include "tracking/reacquire.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "tracking/frame_roi.h"
#include "tracking/surface_tracker.h"

namespace stickies {
namespace {

cv::Ptr<cv::ORB> makeOrb(int features, const ReacquireConfig& cfg) {
  return cv::ORB::create(features, 1.2f, 8, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31, cfg.fast_threshold);
}

bool usableImage(const cv::Mat& m) { return !m.empty() && m.type() == CV_8UC1 && m.cols >= 32 && m.rows >= 32; }

double quadArea(const Quad& q) { return std::abs(signedArea(q)); }

}  // namespace

std::string_view toString(ReacquireFailure f) {
  switch (f) {
    case ReacquireFailure::kNone: return "ok";
    case ReacquireFailure::kBadInput: return "bad input";
    case ReacquireFailure::kFewMatches: return "too few feature matches";
    case ReacquireFailure::kNoHomography: return "no consistent homography";
    case ReacquireFailure::kBadQuad: return "implausible quad";
    case ReacquireFailure::kDiverged: return "refinement diverged";
    case ReacquireFailure::kLowNcc: return "does not look like the template";
  }
  return "unknown";
}

double normalisedCrossCorrelation(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || a.size() != b.size() || a.type() != CV_32FC1 || b.type() != CV_32FC1) return 0.0;
  cv::Scalar ma, sa, mb, sb;
  cv::meanStdDev(a, ma, sa);
  cv::meanStdDev(b, mb, sb);
  if (!(sa[0] > 1e-6) || !(sb[0] > 1e-6)) return 0.0;
  cv::Mat da = a - ma[0], db = b - mb[0];
  const double n = static_cast<double>(a.total());
  return da.dot(db) / (n * sa[0] * sb[0]);
}

std::optional<ReacquireReference> makeReacquireReference(const TrackingTemplates& templates,
                                                         const ReacquireConfig& cfg) {
  if (!templates.valid() || templates.iplus.type() != CV_32FC1) return std::nullopt;
  // ORB describes a 31 px patch and keeps keypoints that far from the
  // border: at 112 px that leaves the middle 50. A mirrored border lets the
  // whole template have keypoints; the mask keeps them off the mirror.
  cv::Mat img8, padded;
  templates.iplus.convertTo(img8, CV_8UC1);  // saturating: I+ is 8-bit DN as float
  cv::copyMakeBorder(img8, padded, kReferenceBorder, kReferenceBorder, kReferenceBorder, kReferenceBorder,
                     cv::BORDER_REFLECT_101);
  cv::Mat mask(padded.size(), CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(kReferenceBorder, kReferenceBorder, img8.cols, img8.rows)).setTo(255);
  auto orb = makeOrb(cfg.reference_features, cfg);
  std::vector<cv::KeyPoint> kp;
  ReacquireReference ref;
  orb->detectAndCompute(padded, mask, kp, ref.descriptors);
  if (static_cast<int>(kp.size()) < cfg.min_inliers) return std::nullopt;
  for (const cv::KeyPoint& k : kp) ref.points.push_back(k.pt);
  // The quad's outer corners: template px -0.5 and n - 0.5 (pixel centres at
  // 2(x + 0.5)/n - 1), shifted by the border.
  const double n = templates.iplus.cols, lo = kReferenceBorder - 0.5, hi = kReferenceBorder + n - 0.5;
  ref.corners = {Vec2(lo, lo), Vec2(hi, lo), Vec2(hi, hi), Vec2(lo, hi)};
  return ref;
}

bool plausibleReacquiredQuad(const Quad& q, const TrackingTemplates& templates, int image_width, int image_height,
                              double min_area_ratio) {
  // A convex quad in the image, of an area near the one the templates were sampled over.
  QuadLimits lim;
  lim.image_width = image_width;
  lim.image_height = image_height;
  if (checkQuad(q, lim) != QuadStatus::kOk || !(signedArea(q) > 0)) return false;
  const double ratio = quadArea(q) / quadArea(templates.surface_corners);
  return ratio >= min_area_ratio && ratio <= 1.0 / min_area_ratio;
}

double reacquiredNcc(const cv::Mat& white, const Quad& corners, const TrackingTemplates& templates) {
  const auto live = sampleQuad(white, corners, templates.iplus.cols);
  return live ? normalisedCrossCorrelation(*live, templates.iplus) : 0.0;
}

ReacquireResult reacquire(const ReacquireReference& ref, const TrackingTemplates& templates, const cv::Mat& white,
                          const ReacquireConfig& cfg) {
  ReacquireResult res;
  if (!ref.valid() || !templates.valid() || !usableImage(white)) return res;

  // 1. Features.
  auto orb = makeOrb(cfg.max_features, cfg);
  std::vector<cv::KeyPoint> kp;
  cv::Mat desc;
  orb->detectAndCompute(white, cv::noArray(), kp, desc);
  res.failure = ReacquireFailure::kFewMatches;
  if (static_cast<int>(kp.size()) < cfg.min_inliers) return res;
  cv::BFMatcher matcher(cv::NORM_HAMMING);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(ref.descriptors, desc, knn, 2);
  std::vector<cv::Point2f> from, to;
  for (const auto& m : knn) {
    if (m.size() < 2 || !(m[0].distance < cfg.ratio * m[1].distance)) continue;
    from.push_back(ref.points[static_cast<size_t>(m[0].queryIdx)]);
    to.push_back(kp[static_cast<size_t>(m[0].trainIdx)].pt);
  }
  res.matches = static_cast<int>(from.size());
  if (res.matches < cfg.min_inliers) return res;

  // 2. Geometry.
  std::vector<unsigned char> inlier;
  const cv::Mat H = cv::findHomography(from, to, cv::RANSAC, cfg.ransac_px, inlier);
  res.failure = ReacquireFailure::kNoHomography;
  res.inliers = static_cast<int>(std::count(inlier.begin(), inlier.end(), 1));
  if (H.empty() || res.inliers < cfg.min_inliers) return res;
  Mat3 h;
  cv::cv2eigen(H, h);
  const Quad coarse = applyH(h, ref.corners);
  res.failure = ReacquireFailure::kBadQuad;
  auto plausible = [&](const Quad& q) {
    return plausibleReacquiredQuad(q, templates, white.cols, white.rows, cfg.min_area_ratio);
  };
  if (!plausible(coarse)) return res;

  // 3. Refinement: plain ESM with a gain, every template pixel (all lit).
  SurfaceTrackerConfig tc;
  tc.pixel_selection = false;
  tc.gain = true;
  tc.iterations = cfg.esm_iterations;
  SurfaceTracker esm(tc);
  FrameRoi roi(white.cols, white.rows);
  res.failure = ReacquireFailure::kDiverged;
  if (!esm.setTemplates(templates) || !roi.build(white, {&coarse}, 8)) return res;
  const esm::Result r = esm.track(roi, Polarity::kF, coarse, coarse);
  if (!r.ok() || !allFinite(r.corners)) return res;
  res.corners = r.corners;
  res.failure = ReacquireFailure::kBadQuad;
  if (!plausible(r.corners)) return res;

  // 4. Verification against I+.
  res.ncc = reacquiredNcc(white, r.corners, templates);
  res.failure = res.ncc >= cfg.min_ncc ? ReacquireFailure::kNone : ReacquireFailure::kLowNcc;
  return res;
}

}  // namespace stickies
