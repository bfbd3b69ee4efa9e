// The observer view's projector image (rig::composeObserverPattern, warped
// and drawn only inside the boxes the content and the fiducial can reach)
// against the whole-image reference, on seeded random content placements:
// quads inside, partly or wholly outside the projector image, strongly
// perspective, and four random points (a pole over the content).
#include <gtest/gtest.h>

#include <random>

#include "geometry/homography.h"
#include "rig/content.h"
#include "random_quad.h"

namespace {

using namespace stickies;
using namespace stickies::rig;

const cv::Size kProjector(1024, 768);

// Placements of every kind (tests/support/random_quad.h), up to 300 px
// outside the projector image and up to 704 px on a side.
Quad randomQuad(std::mt19937_64& rng) { return test::randomQuad(rng, {1024, 768, 300, 4, 700}); }

struct Diff {
  int differing = 0;  ///< pixels that differ at all
  double max = 0;     ///< largest difference, levels
};

Diff diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  Diff r;
  r.differing = cv::countNonZero(d);
  cv::minMaxLoc(d, nullptr, &r.max);
  return r;
}

// 200 random placements, drawn one over the other into the same buffers (a
// box left from the previous call must not show): the result is the
// reference but for single levels where OpenCV's fixed-point position may
// round the other way (with OpenCV 4.6 every placement here is equal byte
// for byte, 2026-12-22).
TEST(RigObserverPattern, MatchesTheWholeImageReference) {
  std::mt19937_64 rng(20261222);
  const cv::Mat cards[2] = {makeTestCard({512, 512}), makeTestCard({640, 360})};
  cv::Mat scratch, out, ref_scratch, ref;
  int64_t differing = 0, lit = 0;
  int pole = 0, equal = 0;
  for (int i = 0; i < 200; ++i) {
    const cv::Mat& content = cards[i % 2];
    const Quad content_q = randomQuad(rng), fid = randomQuad(rng);
    const auto h = homographyFrom4(unitSquare(), content_q);
    if (!h) continue;
    const bool fid_visible = rng() % 4 != 0, content_visible = rng() % 6 != 0;
    const double share = (rng() % 3 == 0) ? 1.0 : 0.5;
    composeObserverPattern(content, *h, fid, fid_visible, share, kProjector, scratch, out, content_visible);
    composeObserverPatternReference(content, *h, fid, fid_visible, share, kProjector, ref_scratch, ref,
                                    content_visible);
    ASSERT_EQ(out.size(), kProjector);
    ASSERT_EQ(out.type(), CV_8UC1);
    const Diff d = diff(out, ref);
    EXPECT_LE(d.max, 1.0) << "placement " << i;
    differing += d.differing;
    lit += cv::countNonZero(ref);
    equal += d.differing == 0;
    Mat3 px_to_unit;  // content px -> unit square, pixel centres at (i + 0.5) / n
    px_to_unit << 1.0 / content.cols, 0, 0.5 / content.cols, 0, 1.0 / content.rows, 0.5 / content.rows, 0, 0, 1;
    const cv::Rect box = warpFootprint(content.size(), *h * px_to_unit, kProjector);
    pole += box == cv::Rect(0, 0, kProjector.width, kProjector.height);
  }
  EXPECT_GT(lit, 500000) << "the placements must light something";
  EXPECT_LE(static_cast<double>(differing), 1e-4 * static_cast<double>(lit)) << differing << " of " << lit;
  EXPECT_GT(equal, 150) << "most placements are equal byte for byte";
  EXPECT_GT(pole, 2) << "some placements must take the whole-image path";
}

// Without content the fiducial share alone: the same bytes as the reference.
TEST(RigObserverPattern, FiducialAloneIsExact) {
  std::mt19937_64 rng(7);
  const cv::Mat content = makeTestCard({512, 512});
  cv::Mat scratch, out, ref_scratch, ref;
  for (int i = 0; i < 200; ++i) {
    const Quad fid = randomQuad(rng);
    const Mat3 h = *homographyFrom4(unitSquare(), randomQuad(rng));
    composeObserverPattern(content, h, fid, true, 0.5, kProjector, scratch, out, false);
    composeObserverPatternReference(content, h, fid, true, 0.5, kProjector, ref_scratch, ref, false);
    ASSERT_EQ(diff(out, ref).differing, 0) << "placement " << i;
  }
}

// Preallocated buffers are reused (rig_sim allocates nothing per view).
TEST(RigObserverPattern, ReusesItsBuffers) {
  const cv::Mat content = makeTestCard({512, 512});
  const Quad q = {Vec2(300, 200), Vec2(700, 220), Vec2(680, 560), Vec2(320, 540)};
  const Mat3 h = *homographyFrom4(unitSquare(), q);
  cv::Mat scratch, out;
  composeObserverPattern(content, h, q, true, 0.5, kProjector, scratch, out);
  const uint8_t* a = out.data;
  const uint8_t* b = scratch.data;
  composeObserverPattern(content, h, q, true, 0.5, kProjector, scratch, out);
  EXPECT_EQ(out.data, a);
  EXPECT_EQ(scratch.data, b);
}

TEST(RigWarpFootprint, BoxOfAnAffineMap) {
  // A 100x50 image scaled by 2, its outer corner (-0.5, -0.5) at (300, 400):
  // grown by one source pixel it spans [298, 502] x [398, 502]; with the
  // margin of 2 and the far edge exclusive, [296, 505) x [396, 505).
  Mat3 h;
  h << 2, 0, 301, 0, 2, 401, 0, 0, 1;
  const cv::Rect box = warpFootprint({100, 50}, h, kProjector, 2);
  EXPECT_EQ(box, cv::Rect(cv::Point(296, 396), cv::Point(505, 505)));
}

TEST(RigWarpFootprint, PoleGivesTheWholeImageAndOutsideGivesNothing) {
  Mat3 pole;
  pole << 1, 0, 0, 0, 1, 0, -0.02, 0, 1;  // w = 0 at x = 50, inside the source
  EXPECT_EQ(warpFootprint({100, 100}, pole, kProjector), cv::Rect(0, 0, 1024, 768));
  Mat3 away;
  away << 1, 0, 5000, 0, 1, 0, 0, 0, 1;
  EXPECT_TRUE(warpFootprint({100, 100}, away, kProjector).empty());
  Mat3 nan = Mat3::Identity();
  nan(0, 2) = std::nan("");
  EXPECT_EQ(warpFootprint({100, 100}, nan, kProjector), cv::Rect(0, 0, 1024, 768));
  // All denominators negative (the same map times -1): the same box as the map itself.
  Mat3 h;
  h << 2, 0, 301, 0, 2, 401, 0, 0, 1;
  EXPECT_EQ(warpFootprint({100, 50}, Mat3(-h), kProjector), warpFootprint({100, 50}, h, kProjector));
}

}  // namespace
