#include "rig/pattern_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace stickies::rig {
namespace {

// Uncertain intervals per row: two per grid line (s and t). Layouts with more lines
// than this (none in use: the default has 5) are classified per pixel.
constexpr size_t kMaxCrossings = 64;

}  // namespace

void fiducialRow(const Mat3& H, const FiducialLayout& layout, Polarity polarity, int y, int x0, int x1,
                 uint8_t* row) {
  if (x1 < x0) return;
  // Exactly renderInto's classification of one pixel centre.
  auto classify = [&](int x) -> uint8_t {
    const Vec2 st = applyH(H, Vec2(x, y));
    return layout.lit(st.x(), st.y(), polarity) ? 255 : 0;
  };
  const std::vector<double>& lines = layout.lines();
  const double yd = y;
  const double as = H(0, 0), bs = H(0, 1) * yd + H(0, 2);
  const double at = H(1, 0), bt = H(1, 1) * yd + H(1, 2);
  const double aw = H(2, 0), bw = H(2, 1) * yd + H(2, 2);
  const double w0 = aw * x0 + bw, w1 = aw * x1 + bw;
  // s(x) = (as x + bs) / (aw x + bw) is monotone on [x0, x1] when the
  // denominator keeps its sign there (no pole in between).
  if (!(w0 * w1 > 0.0) || !H.allFinite() || 2 * lines.size() > kMaxCrossings) {
    for (int x = x0; x <= x1; ++x) row[x] = classify(x);
    return;
  }
  // Per grid line l and coordinate, g(x) = w(x) (s(x) - l) = m x + b is
  // linear; its sign (with w's) says on which side of l pixel x is. Where
  // |g| is within `tol` of zero the reference's own rounding decides (a row
  // exactly on a line of an axis-aligned pattern has |g| ~ 1e-17 along the
  // whole row and the reference flips pixel by pixel): those pixels, plus
  // 1 px, are classified one by one. Elsewhere g keeps its sign between
  // two such intervals, so the value is constant: one classification, one fill.
  struct Interval {
    int a, b;
  };
  Interval iv[kMaxCrossings];
  size_t n = 0;
  const double X = std::max(std::abs(x0), std::abs(x1)) + 1.0;
  auto add = [&](double m, double b, double scale) {
    const double tol = 1e-9 * scale;  // >> the reference's rounding (~1e-16 scale)
    double lo, hi;
    if (m == 0.0) {
      if (std::abs(b) > tol) return;
      lo = x0;
      hi = x1;
    } else {
      lo = (-b - tol) / m;
      hi = (-b + tol) / m;
      if (lo > hi) std::swap(lo, hi);
      if (!(hi >= x0 - 1.0 && lo <= x1 + 1.0)) return;  // NaN: handled by the caller's finiteness check
    }
    const int a = static_cast<int>(std::max<double>(x0, std::floor(lo) - 1.0));
    const int e = static_cast<int>(std::min<double>(x1, std::ceil(hi) + 1.0));
    iv[n++] = Interval{a, e};
  };
  // The scale of the terms before they cancel (b = H01 y + H02 may be ~0).
  auto terms = [&](int r) { return std::abs(H(r, 0)) * X + std::abs(H(r, 1) * yd) + std::abs(H(r, 2)); };
  const double ss = terms(0), st = terms(1), sw = terms(2);
  for (const double l : lines) {
    add(as - l * aw, bs - l * bw, ss + std::abs(l) * sw);
    add(at - l * aw, bt - l * bw, st + std::abs(l) * sw);
  }
  std::sort(iv, iv + n, [](const Interval& p, const Interval& q) { return p.a < q.a; });
  int pos = x0;
  for (size_t k = 0; k < n; ++k) {
    if (iv[k].a > pos) {
      std::memset(row + pos, classify(pos), static_cast<size_t>(iv[k].a - pos));
      pos = iv[k].a;
    }
    for (; pos <= iv[k].b; ++pos) row[pos] = classify(pos);
  }
  if (pos <= x1) std::memset(row + pos, classify(pos), static_cast<size_t>(x1 - pos + 1));
}

PatternCanvas::PatternCanvas(cv::Size size) : image_(size, CV_8UC1, cv::Scalar(0)) {}

void PatternCanvas::clear() {
  if (dirty_.empty()) return;
  if (dirty_.x0 == 0 && dirty_.y0 == 0 && dirty_.x1 == image_.cols - 1 && dirty_.y1 == image_.rows - 1) {
    image_.setTo(0);
  } else {
    for (int y = dirty_.y0; y <= dirty_.y1; ++y)
      std::memset(image_.ptr<uint8_t>(y) + dirty_.x0, 0, static_cast<size_t>(dirty_.x1 - dirty_.x0 + 1));
  }
  dirty_ = PixelBox{};
}

void PatternCanvas::black() { clear(); }

void PatternCanvas::white() {
  image_.setTo(255);
  dirty_ = PixelBox{0, 0, image_.cols - 1, image_.rows - 1};
}

void PatternCanvas::fiducial(const Quad& corners, Polarity polarity, const FiducialLayout& layout) {
  clear();
  // The same homographies and box as FiducialLayout::renderInto.
  const auto H = homographyFrom4(corners, unitSquare());  // projector px -> (s, t)
  const auto Hinv = homographyFrom4(unitSquare(), corners);
  if (!H || !Hinv) return;
  const std::vector<double>& l = layout.lines();
  const Quad extent = applyH(*Hinv, rectQuad(l.front(), l.front(), l.back() - l.front(), l.back() - l.front()));
  const PixelBox box = pixelBox(extent, image_.cols, image_.rows);
  if (box.empty()) return;
  for (int y = box.y0; y <= box.y1; ++y) fiducialRow(*H, layout, polarity, y, box.x0, box.x1, image_.ptr<uint8_t>(y));
  dirty_ = box;
}

bool PatternCanvas::aruco(const Quad& corners, const ArucoSpec& spec, bool inverted) {
  clear();
  // Init frames only (a few per initialisation): the reference drawing, and
  // the whole image counts as written.
  const bool ok = renderArucoInto(image_, corners, spec, inverted);
  dirty_ = PixelBox{0, 0, image_.cols - 1, image_.rows - 1};
  return ok;
}

}  // namespace stickies::rig
