#pragma once
// Between the message fields (double[4][2] corners, double[3][3] matrices,
// PATTERN_* codes) and the library types. All pure and inline.
#include <cmath>

#include "geometry/homography.h"
#include "geometry/quad.h"
#include "stickies/frame_t.hpp"
#include "tracking/fiducial_pattern.h"
#include "tracking/frame_pattern.h"

namespace stickies::support {

// FramePattern is frame_t.pattern in common/ (no LCM there): the same numbers.
static_assert(codeOf(FramePattern::kF) == frame_t::PATTERN_F);
static_assert(codeOf(FramePattern::kNotF) == frame_t::PATTERN_NOT_F);
static_assert(codeOf(FramePattern::kWhite) == frame_t::PATTERN_WHITE);
static_assert(codeOf(FramePattern::kBlack) == frame_t::PATTERN_BLACK);
static_assert(codeOf(FramePattern::kAruco) == frame_t::PATTERN_ARUCO);
static_assert(codeOf(FramePattern::kArucoInv) == frame_t::PATTERN_ARUCO_INV);
static_assert(codeOf(FramePattern::kBlank) == frame_t::PATTERN_BLANK);
static_assert(codeOf(FramePattern::kObserver) == frame_t::PATTERN_OBSERVER);
static_assert(codeOf(FramePattern::kUnknown) == frame_t::PATTERN_UNKNOWN);

inline Quad toQuad(const double (&c)[4][2]) {
  Quad q;
  for (int i = 0; i < 4; ++i) q[i] = Vec2(c[i][0], c[i][1]);
  return q;
}
inline void fromQuad(const Quad& q, double (&c)[4][2]) {
  for (int i = 0; i < 4; ++i) c[i][0] = q[i].x(), c[i][1] = q[i].y();
}
inline Mat3 toMat3(const double (&m)[3][3]) {
  Mat3 h;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) h(r, c) = m[r][c];
  return h;
}
inline void fromMat3(const Mat3& h, double (&m)[3][3]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[r][c] = h(r, c);
}
using stickies::allFinite;  // geometry/quad.h
inline bool isFiducialPattern(int8_t pattern) {
  return pattern == frame_t::PATTERN_F || pattern == frame_t::PATTERN_NOT_F;
}
/// WHITE, BLACK, ARUCO or ARUCO_INV: a frame of an initialisation set.
inline bool isInitPattern(int8_t pattern) {
  return pattern >= frame_t::PATTERN_WHITE && pattern <= frame_t::PATTERN_ARUCO_INV;
}
inline Polarity polarityOf(int8_t pattern) {
  return pattern == frame_t::PATTERN_NOT_F ? Polarity::kNotF : Polarity::kF;
}
/// RMS over the four corners of a - b.
inline double cornerRmsOf(const Quad& a, const Quad& b) {
  double s = 0.0;
  for (int i = 0; i < 4; ++i) s += (a[i] - b[i]).squaredNorm();
  return std::sqrt(s / 4.0);
}

}  // namespace stickies::support
