// FramePattern (common/tracking/frame_pattern.h): frame_t.pattern's codes as
// a library type. services/support/convert.h static_asserts the values
// against frame_t::PATTERN_*; this checks the conversions around them.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "tracking/frame_pattern.h"

namespace {

using namespace stickies;

TEST(FramePattern, EveryWireCodeRoundTripsAndOthersAreRefused) {
  std::set<std::string> names;
  for (int code = 0; code <= 8; ++code) {
    const std::optional<FramePattern> p = framePatternOf(static_cast<int8_t>(code));
    ASSERT_TRUE(p) << code;
    EXPECT_EQ(codeOf(*p), code);
    names.insert(toString(*p));
  }
  EXPECT_EQ(names.size(), 9u) << "one name per pattern";
  for (int code : {-128, -1, 9, 127}) EXPECT_FALSE(framePatternOf(static_cast<int8_t>(code))) << code;
}

TEST(FramePattern, OnlyFAndNotFAreFiducialFramesWithAPolarity) {
  EXPECT_TRUE(isFiducial(FramePattern::kF));
  EXPECT_TRUE(isFiducial(FramePattern::kNotF));
  EXPECT_EQ(polarityOf(FramePattern::kF), Polarity::kF);
  EXPECT_EQ(polarityOf(FramePattern::kNotF), Polarity::kNotF);
  for (FramePattern p : {FramePattern::kWhite, FramePattern::kBlack, FramePattern::kAruco, FramePattern::kArucoInv,
                         FramePattern::kBlank, FramePattern::kObserver, FramePattern::kUnknown}) {
    EXPECT_FALSE(isFiducial(p)) << toString(p);
    EXPECT_FALSE(polarityOf(p)) << toString(p);
  }
}

}  // namespace
