#include "tracking/frame_pattern.h"

namespace stickies {

const char* toString(FramePattern p) {
  switch (p) {
    case FramePattern::kF: return "F";
    case FramePattern::kNotF: return "~F";
    case FramePattern::kWhite: return "WHITE";
    case FramePattern::kBlack: return "BLACK";
    case FramePattern::kAruco: return "ARUCO";
    case FramePattern::kArucoInv: return "ARUCO_INV";
    case FramePattern::kBlank: return "BLANK";
    case FramePattern::kObserver: return "OBSERVER";
    case FramePattern::kUnknown: return "UNKNOWN";
  }
  return "?";
}

}  // namespace stickies
