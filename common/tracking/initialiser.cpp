#include "tracking/initialiser.h"

#include <opencv2/imgproc.hpp>

namespace stickies {

std::string_view toString(InitFailure f) {
  switch (f) {
    case InitFailure::kNone: return "none";
    case InitFailure::kBadInput: return "bad input";
    case InitFailure::kLowContrast: return "low contrast";
    case InitFailure::kNoMarker: return "no marker";
    case InitFailure::kBadQuad: return "bad quad";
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
  cv::Mat a32, ai32, w32, b32;
  f.aruco.convertTo(a32, CV_32F);
  f.aruco_inv.convertTo(ai32, CV_32F);
  f.white.convertTo(w32, CV_32F);
  f.black.convertTo(b32, CV_32F);
  cv::Mat d = ai32 - a32, c = w32 - b32;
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
  const auto corners = detectAruco(res.binary, cfg.marker);
  if (!corners) {
    res.failure = InitFailure::kNoMarker;
    return res;
  }
  QuadLimits lim;
  lim.image_width = f.white.cols;
  lim.image_height = f.white.rows;
  const auto H = homographyFrom4(*corners, rect);
  auto templates = makeTemplates(f.white, f.black, *corners, cfg.template_size);
  if (checkQuad(*corners, lim) != QuadStatus::kOk || !H || !templates) {
    res.failure = InitFailure::kBadQuad;
    return res;
  }
  res.surface_corners = *corners;
  res.H_pc = *H;
  res.templates = std::move(*templates);
  res.failure = InitFailure::kNone;
  return res;
}

}  // namespace stickies
