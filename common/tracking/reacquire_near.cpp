#include "tracking/reacquire_near.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "tracking/frame_roi.h"
#include "tracking/surface_tracker.h"

namespace stickies {
namespace {

/// Pixel-centre coordinates at a level `k` steps coarser (cv::pyrDown halves them about the centre of pixel 0).
Quad toLevel(const Quad& q, int k, double x0, double y0) {
  const double s = std::ldexp(1.0, -k);
  Quad out;
  for (int i = 0; i < 4; ++i) out[i] = Vec2((q[i].x() - x0 + 0.5) * s - 0.5, (q[i].y() - y0 + 0.5) * s - 0.5);
  return out;
}

Quad fromLevel(const Quad& q, int k, double x0, double y0) {
  const double s = std::ldexp(1.0, k);
  Quad out;
  for (int i = 0; i < 4; ++i) out[i] = Vec2((q[i].x() + 0.5) * s - 0.5 + x0, (q[i].y() + 0.5) * s - 0.5 + y0);
  return out;
}

/// The templates at level k: I+ and I- resized to n >> k (the means do not change).
TrackingTemplates templatesAt(const TrackingTemplates& t, int k) {
  if (k == 0) return t;
  TrackingTemplates out = t;
  const int n = std::max(8, t.iplus.cols >> k);
  cv::resize(t.iplus, out.iplus, cv::Size(n, n), 0, 0, cv::INTER_AREA);
  cv::resize(t.iminus, out.iminus, cv::Size(n, n), 0, 0, cv::INTER_AREA);
  return out;
}

/// The start moved by the translation that best correlates (TM_CCOEFF_NORMED)
/// I+, drawn as it looks at the start pose, with `img` (one pyramid level;
/// quads in its px): ESM's basin is a fraction of the template, this one is
/// the whole crop. Rotation and scale are left to ESM. The middle half of the
/// quad's bounding box is used, which stays on the sheet at any turn.
Quad shiftByCorrelation(const cv::Mat& iplus, const cv::Mat& img, const Quad& start) {
  double x_lo = 1e9, y_lo = 1e9, x_hi = -1e9, y_hi = -1e9;
  for (const Vec2& p : start) {
    x_lo = std::min(x_lo, p.x()), y_lo = std::min(y_lo, p.y());
    x_hi = std::max(x_hi, p.x()), y_hi = std::max(y_hi, p.y());
  }
  const double w = x_hi - x_lo, h = y_hi - y_lo;
  const cv::Rect inner(static_cast<int>(std::lround(x_lo + w / 4)), static_cast<int>(std::lround(y_lo + h / 4)),
                       static_cast<int>(std::lround(w / 2)), static_cast<int>(std::lround(h / 2)));
  if (inner.width < 6 || inner.height < 6 || inner.width >= img.cols || inner.height >= img.rows) return start;
  // Template px -> level px at the start pose, then into the inner box.
  const int n = iplus.cols;
  std::vector<cv::Point2f> from = {{-0.5f, -0.5f}, {n - 0.5f, -0.5f}, {n - 0.5f, n - 0.5f}, {-0.5f, n - 0.5f}}, to;
  for (const Vec2& p : start) to.emplace_back(static_cast<float>(p.x() - inner.x), static_cast<float>(p.y() - inner.y));
  const cv::Mat H = cv::getPerspectiveTransform(from, to);
  cv::Mat drawn, drawn8, score;
  cv::warpPerspective(iplus, drawn, H, inner.size(), cv::INTER_AREA, cv::BORDER_REPLICATE);
  drawn.convertTo(drawn8, CV_8UC1);
  cv::matchTemplate(img, drawn8, score, cv::TM_CCOEFF_NORMED);
  cv::Point best;
  cv::minMaxLoc(score, nullptr, nullptr, nullptr, &best);
  const Vec2 shift(best.x - inner.x, best.y - inner.y);
  Quad out;
  for (int i = 0; i < 4; ++i) out[i] = start[i] + shift;
  return out;
}

}  // namespace

ReacquireResult reacquireNear(const TrackingTemplates& templates, const cv::Mat& white, const std::vector<Quad>& starts,
                              const NearSearchConfig& cfg) {
  ReacquireResult best;
  for (Vec2& p : best.corners) p.setZero();
  if (starts.empty() || !templates.valid() || white.empty() || white.type() != CV_8UC1 || cfg.levels < 1) return best;
  // 1. The crop.
  double x_lo = white.cols, y_lo = white.rows, x_hi = 0, y_hi = 0;
  for (const Quad& q : starts) {
    if (!allFinite(q)) return best;
    for (const Vec2& p : q) {
      x_lo = std::min(x_lo, p.x()), y_lo = std::min(y_lo, p.y());
      x_hi = std::max(x_hi, p.x()), y_hi = std::max(y_hi, p.y());
    }
  }
  const cv::Rect box = cv::Rect(cv::Point(static_cast<int>(std::floor(x_lo)) - cfg.margin_px,
                                          static_cast<int>(std::floor(y_lo)) - cfg.margin_px),
                                cv::Point(static_cast<int>(std::ceil(x_hi)) + cfg.margin_px + 1,
                                          static_cast<int>(std::ceil(y_hi)) + cfg.margin_px + 1)) &
                       cv::Rect(0, 0, white.cols, white.rows);
  best.failure = ReacquireFailure::kBadQuad;
  if (box.width < 16 || box.height < 16) return best;
  std::vector<cv::Mat> level(static_cast<size_t>(cfg.levels));
  level[0] = white(box);
  int levels = 1;
  for (; levels < cfg.levels && level[levels - 1].cols >= 32 && level[levels - 1].rows >= 32; ++levels)
    cv::pyrDown(level[levels - 1], level[levels]);
  std::vector<TrackingTemplates> tpl;
  std::vector<SurfaceTracker> esm;
  std::vector<FrameRoi> roi;
  SurfaceTrackerConfig tc;
  tc.pixel_selection = false;
  tc.gain = true;
  tc.iterations = cfg.iterations;
  for (int k = 0; k < levels; ++k) {
    tpl.push_back(templatesAt(templates, k));
    esm.emplace_back(tc);
    roi.emplace_back(level[k].cols, level[k].rows);
    if (!esm.back().setTemplates(tpl.back()) || !roi.back().buildFull(level[k])) return best;
  }
  // 2. Coarse to fine from each start; 3. the best verified one.
  for (const Quad& start : starts) {
    ReacquireResult res;
    res.corners = start;  // Eigen does not zero a Quad{}
    res.failure = ReacquireFailure::kDiverged;
    Quad est = fromLevel(shiftByCorrelation(tpl[levels - 1].iplus, level[levels - 1],
                                            toLevel(start, levels - 1, box.x, box.y)),
                         levels - 1, box.x, box.y);
    bool converged = false;
    for (int k = levels - 1; k >= 0; --k) {
      const Quad q = toLevel(est, k, box.x, box.y);
      const esm::Result r = esm[k].track(roi[k], Polarity::kF, q, q);
      converged = r.ok() && allFinite(r.corners) && checkQuad(r.corners) == QuadStatus::kOk;
      if (converged) est = fromLevel(r.corners, k, box.x, box.y);
    }
    if (converged) {
      res.corners = est;
      res.failure = ReacquireFailure::kBadQuad;
      if (plausibleReacquiredQuad(est, templates, white.cols, white.rows, cfg.min_area_ratio)) {
        res.ncc = reacquiredNcc(white, est, templates);
        res.failure = res.ncc >= cfg.min_ncc ? ReacquireFailure::kNone : ReacquireFailure::kLowNcc;
      }
    }
    const bool better = res.ok() ? !best.ok() || res.ncc > best.ncc
                                 : !best.ok() && static_cast<int>(res.failure) > static_cast<int>(best.failure);
    if (better) best = res;
  }
  return best;
}

bool warmUpReacquisition() {
  cv::Mat noise(240, 320, CV_8UC1), white;
  cv::RNG rng(1);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(noise, white, cv::Size(0, 0), 2.0);
  const Quad q = {Vec2(100, 60), Vec2(220, 60), Vec2(220, 180), Vec2(100, 180)};
  const auto t = makeTemplates(white, white, q, 112);
  if (!t) return false;
  const bool near = reacquireNear(*t, white, {q}).ok();
  const auto ref = makeReacquireReference(*t);
  return near && ref && reacquire(*ref, *t, white).ok();
}

}  // namespace stickies
