// Tracking benchmarks (issue 2). One seeded synthetic case (procedural
// texture, fiducial lit, 1 px read noise); every iteration count is fixed
// (no early stop) so that the numbers compare like with like.
//   BM_SurfaceTrack   112x112, 8 iterations, pixel selection + gain, ROI build included
//   BM_FiducialTrack  48x48, 5 iterations, I- normalisation included
//   BM_TrackStep      one camera frame: ROI build, surface, fiducial
//   BM_PlainEsmScalar textbook scalar ESM, 112x112, 8 iterations, all pixels
//   BM_OpenCvEcc      cv::findTransformECC, MOTION_HOMOGRAPHY, the same 112x112
//                     template, 8 iterations, on the same ROI crop our tracker reads
//   BM_OpenCvEccFullFrame  the same on the whole 640x480 frame
#include <benchmark/benchmark.h>

#include <cstdlib>

#include <hwy/targets.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "naive_esm.h"
#include "synthetic.h"
#include "tracking/fiducial_tracker.h"
#include "tracking/surface_tracker.h"

using namespace stickies;
using namespace stickies::testing;

namespace {

struct Fixture {
  TrackingCase c = makeCase(4);
  TrackingTemplates templates = *makeTemplates(c.white, c.black, c.surface_truth, 112);
  Quad start;
  Fixture() {
    // STICKIES_HWY_NO_AVX512=1 compares the AVX2 kernels on the same machine.
    if (std::getenv("STICKIES_HWY_NO_AVX512")) hwy::DisableTargets(HWY_AVX3 | HWY_AVX3_DL);
    cv::RNG rng(9);
    start = perturb(c.surface_truth, 1.0, rng);
  }
  static const Fixture& get() {
    static const Fixture f;
    return f;
  }
};

SurfaceTrackerConfig benchSurfaceConfig() {
  SurfaceTrackerConfig cfg;
  cfg.iterations = 8;
  cfg.stop_step_px = 0.0;
  return cfg;
}

FiducialTrackerConfig benchFiducialConfig() {
  FiducialTrackerConfig cfg;
  cfg.iterations = 5;
  cfg.stop_step_px = 0.0;
  return cfg;
}

constexpr int kRoiMargin = 16;

void BM_SurfaceTrack(benchmark::State& state) {
  const Fixture& f = Fixture::get();
  SurfaceTracker st(benchSurfaceConfig());
  st.setTemplates(f.templates);
  FrameRoi roi(640, 480);
  double err = 0;
  for (auto _ : state) {
    roi.build(f.c.lit, {&f.start}, kRoiMargin);
    const esm::Result r = st.track(roi, f.c.polarity, f.start, f.start);
    benchmark::DoNotOptimize(r.corners);
    err = cornerRms(r.corners, f.c.surface_truth);
  }
  state.counters["final_rms_px"] = err;
  state.counters["pixels"] = st.selectedPixels();
}
BENCHMARK(BM_SurfaceTrack)->Unit(benchmark::kMicrosecond);

void BM_FiducialTrack(benchmark::State& state) {
  const Fixture& f = Fixture::get();
  FiducialTracker ft(benchFiducialConfig());
  ft.setTemplates(f.templates);
  FrameRoi roi(640, 480);
  roi.build(f.c.lit, {&f.start}, kRoiMargin);
  double err = 0;
  for (auto _ : state) {
    const esm::Result r = ft.track(roi, f.c.polarity, f.c.surface_truth, f.c.surface_truth);
    benchmark::DoNotOptimize(r.corners);
    err = cornerRms(r.corners, f.c.fiducial_truth);
  }
  state.counters["final_rms_px"] = err;
}
BENCHMARK(BM_FiducialTrack)->Unit(benchmark::kMicrosecond);

void BM_TrackStep(benchmark::State& state) {
  const Fixture& f = Fixture::get();
  SurfaceTracker st(benchSurfaceConfig());
  FiducialTracker ft(benchFiducialConfig());
  st.setTemplates(f.templates);
  ft.setTemplates(f.templates);
  FrameRoi roi(640, 480);
  for (auto _ : state) {
    roi.build(f.c.lit, {&f.start}, kRoiMargin);
    const esm::Result s = st.track(roi, f.c.polarity, f.start, f.start);
    const esm::Result fid = ft.track(roi, f.c.polarity, s.corners, f.start);
    benchmark::DoNotOptimize(fid.corners);
  }
}
BENCHMARK(BM_TrackStep)->Unit(benchmark::kMicrosecond);

void BM_PlainEsmScalar(benchmark::State& state) {
  const Fixture& f = Fixture::get();
  cv::Mat warped(112, 112, CV_32FC1), valid(112, 112, CV_8UC1);
  for (auto _ : state) {
    const Quad q = naiveEsm(f.templates.iplus, f.c.white, f.start, 8, warped, valid);
    benchmark::DoNotOptimize(q);
  }
}
BENCHMARK(BM_PlainEsmScalar)->Unit(benchmark::kMicrosecond);

// ECC's warp maps template pixels to input pixels: the same template-pixel ->
// camera homography our pose gives, shifted into the crop.
cv::Mat eccWarp(const Quad& start, double dx, double dy) {
  const Mat3 M = *esm::poseFromCorners(start) * templatePixelToCentred(112);
  Mat3 T = Mat3::Identity();
  T(0, 2) = -dx;
  T(1, 2) = -dy;
  const Mat3 W = T * M;
  cv::Mat w(3, 3, CV_32F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) w.at<float>(r, c) = static_cast<float>(W(r, c) / W(2, 2));
  return w;
}

void runEcc(benchmark::State& state, bool full_frame) {
  const Fixture& f = Fixture::get();
  cv::Rect box(0, 0, 640, 480);
  if (!full_frame) {
    FrameRoi roi(640, 480);
    roi.build(f.c.white, {&f.start}, kRoiMargin);
    box = cv::Rect(roi.x0(), roi.y0(), roi.width(), roi.height());
  }
  // Preallocated inputs: float template and input, the warp matrix.
  cv::Mat input;
  f.c.white(box).convertTo(input, CV_32F);
  const cv::Mat tpl = f.templates.iplus;
  cv::Mat warp(3, 3, CV_32F);
  const cv::Mat warp0 = eccWarp(f.start, box.x, box.y);
  const cv::TermCriteria crit(cv::TermCriteria::COUNT, 8, 0.0);
  for (auto _ : state) {
    warp0.copyTo(warp);
    try {
      cv::findTransformECC(tpl, input, warp, cv::MOTION_HOMOGRAPHY, crit, cv::noArray(), 1);
    } catch (const cv::Exception&) {
      // ECC throws when its correlation degenerates; the time still counts.
    }
    benchmark::DoNotOptimize(warp.data);
  }
}

void BM_OpenCvEcc(benchmark::State& state) { runEcc(state, false); }
BENCHMARK(BM_OpenCvEcc)->Unit(benchmark::kMicrosecond);

void BM_OpenCvEccFullFrame(benchmark::State& state) { runEcc(state, true); }
BENCHMARK(BM_OpenCvEccFullFrame)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
