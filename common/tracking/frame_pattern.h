#pragma once
// What the projector showed during a camera exposure: frame_t.pattern
// (lcmtypes/frame_t.lcm) as a library type. The values are the wire codes;
// services/support/convert.h static_asserts each one against
// frame_t::PATTERN_*, the one place both are visible (common/ has no LCM).
#include <cstdint>
#include <optional>

#include "tracking/fiducial_pattern.h"

namespace stickies {

enum class FramePattern : int8_t {
  kF = 0,         ///< the fiducial F (tracking)
  kNotF = 1,      ///< its complement ~F (tracking)
  kWhite = 2,     ///< init frame 1: all on (I+)
  kBlack = 3,     ///< init frame 2: all off (I-)
  kAruco = 4,     ///< init frame 3: the marker over the init rectangle
  kArucoInv = 5,  ///< init frame 4: the inverted marker
  kBlank = 6,     ///< nothing shown (blank mode, or no command yet)
  kObserver = 7,  ///< not a camera exposure: the rig's observer view
  kUnknown = 8,   ///< the devices' reports do not say what was shown: never tracked, never initialised from
};

const char* toString(FramePattern p);

/// F or ~F: a frame the fiducial tracker uses.
constexpr bool isFiducial(FramePattern p) { return p == FramePattern::kF || p == FramePattern::kNotF; }

/// The polarity drawn in a fiducial frame; nullopt for any other pattern.
constexpr std::optional<Polarity> polarityOf(FramePattern p) {
  if (p == FramePattern::kF) return Polarity::kF;
  if (p == FramePattern::kNotF) return Polarity::kNotF;
  return std::nullopt;
}

/// A wire code as a FramePattern; nullopt for a code frame_t does not define.
constexpr std::optional<FramePattern> framePatternOf(int8_t code) {
  if (code < 0 || code > static_cast<int8_t>(FramePattern::kUnknown)) return std::nullopt;
  return static_cast<FramePattern>(code);
}

/// The wire code of `p` (frame_t.pattern).
constexpr int8_t codeOf(FramePattern p) { return static_cast<int8_t>(p); }

}  // namespace stickies
