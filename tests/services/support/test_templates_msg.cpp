// templates_t <-> TrackingTemplates (services/support/templates_msg.h): the
// conversion stickies-replay and the trackers share. I+ and I- survive the
// message bit for bit, so the trackers built from a message track exactly
// as the ones built from the initialiser's templates; malformed messages
// are rejected with a reason, never a crash.
#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "support/templates_msg.h"
#include "synthetic.h"
#include "tracking/fiducial_tracker.h"
#include "tracking/surface_tracker.h"

using namespace stickies;
using namespace stickies::testing;

namespace {

struct Fixture {
  TrackingCase c = makeCase(7, {.sigma_f = 1.5});
  TrackingTemplates t = *makeTemplates(c.white, c.black, c.surface_truth, 112);
  templates_t msg() const {
    templates_t m{};
    m.id = 42;
    m.seq = 3;
    EXPECT_TRUE(support::templatesToMessage(t, m));
    return m;
  }
};

bool sameBits(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.ptr(), b.ptr(), a.total() * a.elemSize()) == 0;
}

}  // namespace

TEST(TemplatesMsg, RoundTripIsBitExact) {
  Fixture f;
  const templates_t m = f.msg();
  EXPECT_EQ(m.size, 112);
  EXPECT_EQ(m.n, 112 * 112);
  EXPECT_EQ(m.id, 42);  // untouched
  std::string why;
  const auto back = support::templatesFromMessage(m, &why);
  ASSERT_TRUE(back) << why;
  EXPECT_TRUE(sameBits(back->iplus, f.t.iplus));
  EXPECT_TRUE(sameBits(back->iminus, f.t.iminus));
  EXPECT_EQ(back->iplus_mean, f.t.iplus_mean);
  EXPECT_EQ(back->iminus_mean, f.t.iminus_mean);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(back->surface_corners[i], f.t.surface_corners[i]);
  // The fine divisors are rebuilt at twice the size.
  EXPECT_EQ(back->iplus_fine.rows, 224);
  EXPECT_EQ(back->iminus_fine.cols, 224);
  EXPECT_TRUE(back->valid());
}

TEST(TemplatesMsg, TrackersFromTheMessageTrackIdentically) {
  Fixture f;
  const auto back = support::templatesFromMessage(f.msg());
  ASSERT_TRUE(back);
  SurfaceTracker s1, s2;
  FiducialTracker f1, f2;
  ASSERT_TRUE(s1.setTemplates(f.t));
  ASSERT_TRUE(s2.setTemplates(*back));
  ASSERT_TRUE(f1.setTemplates(f.t));
  ASSERT_TRUE(f2.setTemplates(*back));
  cv::RNG rng(11);
  const Quad start = perturb(f.c.surface_truth, 1.5, rng);
  FrameRoi roi(640, 480);
  ASSERT_TRUE(roi.build(f.c.lit, {&start, &f.c.fiducial_truth}, 24));
  const esm::Result a = s1.track(roi, f.c.polarity, start, f.c.fiducial_truth);
  const esm::Result b = s2.track(roi, f.c.polarity, start, f.c.fiducial_truth);
  ASSERT_TRUE(a.ok());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a.corners[i], b.corners[i]);
  const Quad fstart = perturb(f.c.fiducial_truth, 1.0, rng);
  const esm::Result fa = f1.track(roi, f.c.polarity, a.corners, fstart);
  const esm::Result fb = f2.track(roi, f.c.polarity, b.corners, fstart);
  ASSERT_TRUE(fa.ok());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(fa.corners[i], fb.corners[i]);
}

TEST(TemplatesMsg, MalformedMessagesAreRejected) {
  Fixture f;
  std::string why;
  {
    templates_t m = f.msg();
    m.n -= 1;
    EXPECT_FALSE(support::templatesFromMessage(m, &why));
    EXPECT_EQ(why, "template sizes do not match");
  }
  {
    templates_t m = f.msg();
    m.iminus.pop_back();
    EXPECT_FALSE(support::templatesFromMessage(m, &why));
  }
  {
    templates_t m = f.msg();
    m.size = 4;
    m.n = 16;
    EXPECT_FALSE(support::templatesFromMessage(m, &why));
  }
  {
    templates_t m = f.msg();
    m.iplus[100] = std::numeric_limits<float>::quiet_NaN();
    why.clear();
    EXPECT_FALSE(support::templatesFromMessage(m, &why));
    EXPECT_EQ(why, "non-finite or invalid templates");
  }
  {
    templates_t m = f.msg();
    m.iplus_mean = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(support::templatesFromMessage(m, nullptr));  // no reason wanted: no crash
  }
  {
    templates_t m = f.msg();
    for (auto& c : m.surface_corners) c[0] = c[1] = 5.0;  // degenerate quad
    EXPECT_FALSE(support::templatesFromMessage(m, &why));
  }
  {
    templates_t m{};  // all zero
    EXPECT_FALSE(support::templatesFromMessage(m, &why));
  }
  {
    templates_t m{};
    TrackingTemplates bad;  // empty
    EXPECT_FALSE(support::templatesToMessage(bad, m));
    EXPECT_EQ(m.n, 0);
  }
}
