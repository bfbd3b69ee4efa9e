// No heap allocation per frame: after set-up, a full tracking step (ROI,
// surface, fiducial) allocates nothing. Counts every global operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "synthetic.h"
#include "tracking/fiducial_tracker.h"
#include "tracking/surface_tracker.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace stickies;
using namespace stickies::testing;

TEST(Allocations, TrackingStepAllocatesNothing) {
  const TrackingCase c = makeCase(4);
  const auto templates = makeTemplates(c.white, c.black, c.surface_truth, 112);
  ASSERT_TRUE(templates);
  SurfaceTracker st;
  FiducialTracker ft;
  ASSERT_TRUE(st.setTemplates(*templates));
  ASSERT_TRUE(ft.setTemplates(*templates));
  FrameRoi roi(640, 480);
  cv::RNG rng(3);
  const Quad start = perturb(c.surface_truth, 1.0, rng);
  // Warm-up call (first touches), then count.
  roi.build(c.lit, {&start}, 16);
  st.track(roi, c.polarity, start, start);
  const long before = g_allocations.load();
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(roi.build(c.lit, {&start}, 16));
    const esm::Result s = st.track(roi, c.polarity, start, start);
    const esm::Result f = ft.track(roi, c.polarity, s.corners, start);
    ASSERT_TRUE(s.ok());
    ASSERT_TRUE(f.ok());
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  // The counter works: an allocation is seen.
  auto* p = new int(1);
  EXPECT_EQ(g_allocations.load() - before, 1);
  delete p;
}
