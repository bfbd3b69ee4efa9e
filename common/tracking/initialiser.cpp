#include "tracking/initialiser.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

namespace stickies {
namespace {

// The marker's outer border is lit in ARUCO_INV and dark in ARUCO; outside
// the quad both are dark. So across an outer edge D = ARUCO_INV - ARUCO steps
// from 0 to C = WHITE - BLACK (the texture cancels pixel by pixel). Per edge
// we fit D_i = C_i Phi(d_i / sigma), d_i the signed distance of pixel centre
// i to the edge line (inward positive), by Gauss-Newton in the line's offsets
// at its two ends (a, b) and the edge width sigma, on the pixels within a
// band around the current edge, away from the corners (the neighbouring
// edge's step is not in the model).
struct EdgeSample {
  double t, e, d, c;  // along the edge [0, 1], across (inward, px), D, C
};

std::optional<std::pair<Vec2, Vec2>> fitOuterEdge(const cv::Mat& D, const cv::Mat& C, const Vec2& p0, const Vec2& p1,
                                                   const Vec2& centre, std::vector<EdgeSample>& samples) {
  constexpr double kBand = 4.5, kTrim = 0.12;
  const Vec2 along = p1 - p0;
  const double len = along.norm();
  if (!(len > 8.0)) return std::nullopt;
  const Vec2 u = along / len;
  Vec2 n(-u.y(), u.x());
  if (n.dot(centre - p0) < 0) n = -n;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(p0.x(), p1.x()) - kBand - 1)));
  const int x1 = std::min(D.cols - 1, static_cast<int>(std::ceil(std::max(p0.x(), p1.x()) + kBand + 1)));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(p0.y(), p1.y()) - kBand - 1)));
  const int y1 = std::min(D.rows - 1, static_cast<int>(std::ceil(std::max(p0.y(), p1.y()) + kBand + 1)));
  samples.clear();
  for (int y = y0; y <= y1; ++y) {
    const float* dp = D.ptr<float>(y);
    const float* cp = C.ptr<float>(y);
    for (int x = x0; x <= x1; ++x) {
      const Vec2 r = Vec2(x, y) - p0;
      const double t = r.dot(u) / len, e = r.dot(n);
      if (t < kTrim || t > 1.0 - kTrim || std::abs(e) > kBand) continue;
      samples.push_back({t, e, dp[x], cp[x]});
    }
  }
  if (samples.size() < 32) return std::nullopt;
  double a = 0.0, b = 0.0, sigma = 1.0;
  constexpr double kInvSqrt2 = 0.70710678118654752, kInvSqrt2Pi = 0.39894228040143268;
  for (int it = 0; it < 20; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    for (const EdgeSample& s : samples) {
      const double d = s.e - ((1.0 - s.t) * a + s.t * b), z = d / sigma;
      const double Phi = 0.5 * std::erfc(-z * kInvSqrt2), phi = kInvSqrt2Pi * std::exp(-0.5 * z * z);
      const double res = s.d - s.c * Phi;
      // d(model)/d(a, b, sigma); model = C Phi(d / sigma), dd/da = -(1-t), dd/db = -t.
      const double g = s.c * phi / sigma;
      const Eigen::Vector3d J(-g * (1.0 - s.t), -g * s.t, -g * z);
      JtJ += J * J.transpose();
      Jtr += J * res;
    }
    JtJ.diagonal() *= 1.0 + 1e-9;
    const Eigen::Vector3d step = JtJ.ldlt().solve(Jtr);
    if (!step.allFinite()) return std::nullopt;
    a += std::clamp(step[0], -1.0, 1.0);
    b += std::clamp(step[1], -1.0, 1.0);
    sigma = std::clamp(sigma + std::clamp(step[2], -0.5, 0.5), 0.3, 4.0);
    if (step.head<2>().cwiseAbs().maxCoeff() < 1e-4) break;
  }
  if (!(std::abs(a) < kBand - 1.0 && std::abs(b) < kBand - 1.0)) return std::nullopt;
  return std::make_pair(Vec2(p0 + a * n), Vec2(p1 + b * n));
}

std::optional<Vec2> intersect(const std::pair<Vec2, Vec2>& l, const std::pair<Vec2, Vec2>& m) {
  const Vec2 r = l.second - l.first, s = m.second - m.first;
  const double den = r.x() * s.y() - r.y() * s.x();
  if (!(std::abs(den) > 1e-9 * r.norm() * s.norm())) return std::nullopt;
  const Vec2 q = m.first - l.first;
  const double k = (q.x() * s.y() - q.y() * s.x()) / den;
  return l.first + k * r;
}

// Two passes: the band of the second is centred on the first's lines.
std::optional<Quad> refineOuterCorners(const cv::Mat& D, const cv::Mat& C, const Quad& start) {
  Quad q = start;
  std::vector<EdgeSample> samples;
  for (int pass = 0; pass < 2; ++pass) {
    const Vec2 centre = 0.25 * (q[0] + q[1] + q[2] + q[3]);
    std::array<std::pair<Vec2, Vec2>, 4> lines;
    for (int k = 0; k < 4; ++k) {
      const auto l = fitOuterEdge(D, C, q[k], q[(k + 1) % 4], centre, samples);
      if (!l) return std::nullopt;
      lines[k] = *l;
    }
    Quad next;
    for (int k = 0; k < 4; ++k) {
      const auto p = intersect(lines[(k + 3) % 4], lines[k]);  // the edges into and out of corner k
      if (!p || !p->allFinite()) return std::nullopt;
      next[k] = *p;
    }
    q = next;
  }
  for (int k = 0; k < 4; ++k)
    if ((q[k] - start[k]).norm() > 3.0) return std::nullopt;
  return q;
}

cv::Mat warped(const cv::Mat& src32, const Mat3& dst_to_src) {
  cv::Mat h, out;
  cv::eigen2cv(dst_to_src, h);
  cv::warpPerspective(src32, out, h, src32.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  return out;
}

// The marker of a moving sheet on the normalised captures: its corners and
// whether the edge fit refined them; nullopt when it is not found.
std::optional<std::pair<Quad, bool>> detectMovingMarker(const cv::Mat& a32, const cv::Mat& ai32, const cv::Mat& w32,
                                                        const cv::Mat& b32, const InitMotion& m,
                                                        const InitConfig& cfg, cv::Mat& binary) {
  const Mat3 I = Mat3::Identity();
  const cv::Mat w2 = warped(w32, m.aruco_to_white), b2 = warped(b32, I + 0.5 * (m.aruco_to_white - I));
  const cv::Mat w3 = warped(w32, m.aruco_inv_to_white), b3 = warped(b32, m.arucoInvToBlack());
  cv::Mat c2 = w2 - b2, c3 = w3 - b3;
  const float min_c = static_cast<float>(cfg.min_contrast);
  cv::Mat n2 = (a32 - b2) / cv::max(c2, min_c), n3 = (ai32 - b3) / cv::max(c3, min_c);
  cv::Mat valid;
  cv::min(c2, c3, valid);
  valid = (valid >= min_c) / 255;  // CV_8U 0 / 1
  valid.convertTo(valid, CV_32F);
  cv::Mat d_raw = (n3 - n2).mul(valid), c_raw = valid;
  cv::Mat d, c;
  cv::GaussianBlur(d_raw, d, cv::Size(0, 0), 1.5);
  cv::GaussianBlur(c_raw, c, cv::Size(0, 0), 1.5);
  binary.create(a32.size(), CV_8UC1);
  for (int y = 0; y < a32.rows; ++y) {
    const float* dp = d.ptr<float>(y);
    const float* cp = c.ptr<float>(y);
    uint8_t* out = binary.ptr<uint8_t>(y);
    for (int x = 0; x < a32.cols; ++x) out[x] = (cp[x] > 0.25f && dp[x] > 0.5f * cp[x]) ? 0 : 255;
  }
  const auto corners = detectAruco(binary, cfg.marker);
  if (!corners) return std::nullopt;
  if (cfg.refine_edges)
    if (const auto r = refineOuterCorners(d_raw, c_raw, *corners)) return std::make_pair(*r, true);
  return std::make_pair(*corners, false);
}

// The bounding box of the pixels where ARUCO and ARUCO_INV differ by more
// than min_contrast (the marker's lit cells either way), opened to drop
// texture speckle; nullopt when it is too small to hold a marker.
std::optional<Quad> litRegion(const cv::Mat& a32, const cv::Mat& ai32, const InitConfig& cfg) {
  cv::Mat diff = cv::abs(ai32 - a32), lit;
  lit = diff > cfg.min_contrast;
  cv::morphologyEx(lit, lit, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5)));
  std::vector<cv::Point> pts;
  cv::findNonZero(lit, pts);
  if (pts.size() < 256) return std::nullopt;
  const cv::Rect r = cv::boundingRect(pts);
  if (r.width < 24 || r.height < 24) return std::nullopt;
  return rectQuad(r.x, r.y, r.width - 1, r.height - 1);
}

}  // namespace

std::string_view toString(InitFailure f) {
  switch (f) {
    case InitFailure::kNone: return "none";
    case InitFailure::kBadInput: return "bad input";
    case InitFailure::kLowContrast: return "low contrast";
    case InitFailure::kNoMarker: return "no marker";
    case InitFailure::kBadQuad: return "bad quad";
    case InitFailure::kMoving: return "sheet motion during the init frames not measured";
  }
  return "unknown";
}

InitResult initialise(const InitFrames& f, const Quad& rect, const InitConfig& cfg) {
  InitResult res;
  const cv::Mat* all[] = {&f.white, &f.black, &f.aruco, &f.aruco_inv};
  for (const cv::Mat* m : all)
    if (m->empty() || m->type() != CV_8UC1 || m->size() != f.white.size()) return res;
  if (checkQuad(rect) != QuadStatus::kOk) return res;
  // A pixel is marker-black when ARUCO_INV is brighter than ARUCO by a fair
  // half of the local projector contrast (WHITE - BLACK; half: the outer
  // border, lit-off against unlit, then keeps its place). Both differences
  // are smoothed first: on dark ink the contrast is a few DN, of the order
  // of the noise, and a per-pixel decision there speckles the marker until
  // the detector rejects it (measured in the closed loop on Graffiti: the
  // per-pixel (WHITE + BLACK) / 2 threshold found the marker in 1 of 5
  // static attempts and in none of 100 on the 4 Hz circle). Comparing ARUCO
  // with ARUCO_INV (one frame apart) rather than with the WHITE / BLACK
  // mean also tolerates motion between the four captures.
  // Scratch kept per thread: 7 MB of fresh float images per call cost page
  // faults on every re-initialisation (first touches are slow on these VMs).
  thread_local cv::Mat a32, ai32, w32, b32, d, c;
  f.aruco.convertTo(a32, CV_32F);
  f.aruco_inv.convertTo(ai32, CV_32F);
  f.white.convertTo(w32, CV_32F);
  f.black.convertTo(b32, CV_32F);
  cv::subtract(ai32, a32, d);
  cv::subtract(w32, b32, c);
  cv::GaussianBlur(d, d, cv::Size(0, 0), 1.5);
  cv::GaussianBlur(c, c, cv::Size(0, 0), 1.5);
  res.binary.create(f.white.size(), CV_8UC1);
  int lit_pixels = 0;
  const float min_c = static_cast<float>(cfg.min_contrast);
  for (int y = 0; y < f.white.rows; ++y) {
    const float* dp = d.ptr<float>(y);
    const float* cp = c.ptr<float>(y);
    uint8_t* out = res.binary.ptr<uint8_t>(y);
    for (int x = 0; x < f.white.cols; ++x) {
      if (cp[x] >= min_c) ++lit_pixels;
      out[x] = (cp[x] > 0.25f * min_c && dp[x] > 0.5f * cp[x]) ? 0 : 255;
    }
  }
  if (lit_pixels < 64) {
    res.failure = InitFailure::kLowContrast;
    return res;
  }
  auto corners = detectAruco(res.binary, cfg.marker);
  if (!corners) {
    // Not found on the raw captures: on a moving sheet the texture that
    // moved between ARUCO and ARUCO_INV speckles the marker. Its lit region
    // (where the two differ) still shows where it is: the motion measured
    // there compensates the captures, and the marker is looked for again.
    if (const auto box = litRegion(a32, ai32, cfg)) {
      const InitMotion m = measureInitMotion(f.white, f.black, f.aruco, f.aruco_inv, *box, cfg.motion);
      cv::Mat binary;
      if (m.ok() && !m.still)
        if (const auto q = detectMovingMarker(a32, ai32, w32, b32, m, cfg, binary); q && q->second) corners = q->first;
    }
  }
  if (!corners) {
    res.failure = InitFailure::kNoMarker;
    return res;
  }
  res.aruco_corners = *corners;
  Quad surface = *corners;
  QuadLimits lim;
  lim.image_width = f.white.cols;
  lim.image_height = f.white.rows;
  if (checkQuad(surface, lim) != QuadStatus::kOk) {
    res.failure = InitFailure::kBadQuad;
    return res;
  }
  res.motion = measureInitMotion(f.white, f.black, f.aruco, f.aruco_inv, surface, cfg.motion);
  if (!res.motion.ok()) {
    res.failure = InitFailure::kMoving;
    return res;
  }
  if (!res.motion.still) {
    // A moving sheet: WHITE and BLACK moved onto ARUCO's and ARUCO_INV's
    // sheet points (tracking/init_motion.h) make both marker captures
    // texture-free, (ARUCO - BLACK) / (WHITE - BLACK) in [0, 1]; their
    // difference is the marker without the texture that moved between
    // them. The marker is found again on it: on the raw differences its
    // corners were 2.8 px RMS off at 3 px of motion (measured in the loop)
    // and the edge fit gave up.
    // Unrefined corners of a moving marker were 2.8 px off (above): not a
    // placement to track from, the attempt fails instead.
    const auto q = detectMovingMarker(a32, ai32, w32, b32, res.motion, cfg, res.binary);
    if (!q || (cfg.refine_edges && !q->second)) {
      res.failure = InitFailure::kMoving;
      return res;
    }
    surface = q->first;
    res.edges_refined = q->second;
  } else if (cfg.refine_edges) {
    thread_local cv::Mat d_raw, c_raw;
    cv::subtract(ai32, a32, d_raw);
    cv::subtract(w32, b32, c_raw);
    if (const auto r = refineOuterCorners(d_raw, c_raw, *corners)) {
      surface = *r;
      res.edges_refined = true;
    }
  }
  const auto H = homographyFrom4(surface, rect);
  if (checkQuad(surface, lim) != QuadStatus::kOk || !H) {
    res.failure = InitFailure::kBadQuad;
    return res;
  }
  if (!res.motion.still) {
    // The sheet points under the refined corners at ARUCO's time, in WHITE and BLACK.
    res.motion.white_corners = applyH(res.motion.aruco_to_white, surface);
    for (int k = 0; k < 4; ++k) res.motion.black_corners[k] = 0.5 * (surface[k] + res.motion.white_corners[k]);
  } else {
    res.motion.white_corners = res.motion.black_corners = surface;
  }
  auto templates = makeTemplates(f.white, res.motion.white_corners, f.black, res.motion.black_corners, surface,
                                 cfg.template_size);
  if (!templates) {
    res.failure = InitFailure::kBadQuad;
    return res;
  }
  res.surface_corners = surface;
  res.H_pc = *H;
  res.templates = std::move(*templates);
  res.failure = InitFailure::kNone;
  return res;
}

}  // namespace stickies
