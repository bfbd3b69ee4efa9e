#include "tracking/initialiser.h"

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
  res.binary.create(f.white.size(), CV_8UC1);
  int lit_pixels = 0;
  for (int y = 0; y < f.white.rows; ++y) {
    const uint8_t* w = f.white.ptr<uint8_t>(y);
    const uint8_t* b = f.black.ptr<uint8_t>(y);
    const uint8_t* a = f.aruco.ptr<uint8_t>(y);
    const uint8_t* ai = f.aruco_inv.ptr<uint8_t>(y);
    uint8_t* out = res.binary.ptr<uint8_t>(y);
    for (int x = 0; x < f.white.cols; ++x) {
      out[x] = 255;
      if (w[x] - b[x] < cfg.min_contrast) continue;
      ++lit_pixels;
      const int thr2 = w[x] + b[x];  // 2 x threshold
      if (2 * a[x] < thr2 && 2 * ai[x] > thr2) out[x] = 0;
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
