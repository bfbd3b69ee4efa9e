// Tracking benchmarks. One seeded synthetic case (procedural
// texture, fiducial lit, 1 px read noise); every iteration count is fixed
// (no early stop) so that the numbers compare like with like.
//   BM_SurfaceTrack   112x112, 8 iterations, pixel selection + gain, ROI build included
//   BM_FiducialTrack  48x48, 5 iterations, I- normalisation included
//   BM_TrackStep      one camera frame: ROI build, surface, fiducial
//   BM_PlainEsmScalar textbook scalar ESM, 112x112, 8 iterations, all pixels
//   BM_PlainEsmSimd   the SIMD ESM of BM_SurfaceTrack without selection or gain:
//                     112x112, 8 iterations, all pixels, ROI build included
//   BM_OpenCvEcc      cv::findTransformECC, MOTION_HOMOGRAPHY, the same 112x112
//                     template, 8 iterations, on the same ROI crop our tracker reads
//   BM_OpenCvEccMasked  the same with inputMask = BM_SurfaceTrack's pixel selection
//   BM_OpenCvEccFullFrame  the same as BM_OpenCvEcc on the whole 640x480 frame
// The "pixels" counter is how many template pixels each one ran on.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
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

// BM_SurfaceTrack's engine with both of its policies off: the input is the
// all-on capture (the one BM_PlainEsmScalar and BM_OpenCvEcc read), since
// without selection the fiducial's cells would be residual.
void BM_PlainEsmSimd(benchmark::State& state) {
  const Fixture& f = Fixture::get();
  SurfaceTrackerConfig cfg = benchSurfaceConfig();
  cfg.pixel_selection = false;
  cfg.gain = false;
  SurfaceTracker st(cfg);
  st.setTemplates(f.templates);
  FrameRoi roi(640, 480);
  double err = 0;
  int pixels = 0;
  for (auto _ : state) {
    roi.build(f.c.white, {&f.start}, kRoiMargin);
    const esm::Result r = st.track(roi, f.c.polarity, f.start, f.start);
    benchmark::DoNotOptimize(r.corners);
    err = cornerRms(r.corners, f.c.surface_truth);
    pixels = r.pixels;
  }
  state.counters["final_rms_px"] = err;
  state.counters["pixels"] = pixels;
}
BENCHMARK(BM_PlainEsmSimd)->Unit(benchmark::kMicrosecond);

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
  state.counters["pixels"] = 112 * 112;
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

// The template pixels BM_SurfaceTrack's tracker selects (same case, start,
// polarity and config), as a CV_8U mask in template pixel coordinates: the
// tracker's own selection, mapped back through templatePixelToCentred.
cv::Mat surfaceSelectionMask(const Fixture& f, int& selected) {
  SurfaceTracker st(benchSurfaceConfig());
  st.setTemplates(f.templates);
  FrameRoi roi(640, 480);
  roi.build(f.c.lit, {&f.start}, kRoiMargin);
  st.track(roi, f.c.polarity, f.start, f.start);
  const esm::TemplatePoints& sel = st.selected();
  const Mat3 to_pixel = templatePixelToCentred(112).inverse();
  cv::Mat mask = cv::Mat::zeros(112, 112, CV_8U);
  for (int i = 0; i < sel.count; ++i) {
    const Eigen::Vector3d p = to_pixel * Eigen::Vector3d(double{sel.u[i]}, double{sel.v[i]}, 1.0);
    const int x = static_cast<int>(std::lround(p.x() / p.z()));
    const int y = static_cast<int>(std::lround(p.y() / p.z()));
    if (x >= 0 && x < 112 && y >= 0 && y < 112) mask.at<uint8_t>(y, x) = 1;
  }
  selected = sel.count;
  return mask;
}

// OpenCV 4.6's findTransformECC takes its mask on the input image and warps
// it into the template with INTER_NEAREST at every iteration. So the
// selection is drawn into the crop: densely (nearest template pixel of each
// crop pixel), then every crop pixel that ECC's start warp reads for a
// template pixel is set to that template pixel's value, so that at the start
// ECC sees the selection itself (only two template pixels reading one crop
// pixel can differ; they are counted).
cv::Mat selectionInCrop(const cv::Mat& tpl_mask, const cv::Mat& warp0, cv::Size crop) {
  cv::Mat in_mask;
  cv::warpPerspective(tpl_mask, in_mask, warp0, crop, cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
  double m[9];
  for (int i = 0; i < 9; ++i) m[i] = warp0.at<float>(i / 3, i % 3);
  for (int y = 0; y < tpl_mask.rows; ++y)
    for (int x = 0; x < tpl_mask.cols; ++x) {
      const double w = 1.0 / (m[6] * x + m[7] * y + m[8]);
      const long cx = std::lrint((m[0] * x + m[1] * y + m[2]) * w);
      const long cy = std::lrint((m[3] * x + m[4] * y + m[5]) * w);
      if (cx >= 0 && cx < crop.width && cy >= 0 && cy < crop.height)
        in_mask.at<uint8_t>(static_cast<int>(cy), static_cast<int>(cx)) = tpl_mask.at<uint8_t>(y, x);
    }
  return in_mask;
}

// The template pixels ECC uses under `warp`: its own mask warp.
cv::Mat eccTemplateMask(const cv::Mat& in_mask, const cv::Mat& warp) {
  cv::Mat m;
  cv::warpPerspective(in_mask, m, warp, cv::Size(112, 112), cv::INTER_NEAREST | cv::WARP_INVERSE_MAP);
  return m;
}

// Corners of the template (centred +-1, i.e. pixel -0.5 and 111.5) under an
// ECC warp, in camera px.
Quad eccCorners(const cv::Mat& warp, const cv::Rect& box) {
  Quad q;
  const double e[4][2] = {{-0.5, -0.5}, {111.5, -0.5}, {111.5, 111.5}, {-0.5, 111.5}};
  for (int k = 0; k < 4; ++k) {
    double h[3];
    for (int r = 0; r < 3; ++r)
      h[r] = warp.at<float>(r, 0) * e[k][0] + warp.at<float>(r, 1) * e[k][1] + warp.at<float>(r, 2);
    q[k] = Vec2(h[0] / h[2] + box.x, h[1] / h[2] + box.y);
  }
  return q;
}

enum class EccInput { kRoi, kRoiMasked, kFullFrame };

void runEcc(benchmark::State& state, EccInput which) {
  const Fixture& f = Fixture::get();
  cv::Rect box(0, 0, 640, 480);
  if (which != EccInput::kFullFrame) {
    FrameRoi roi(640, 480);
    roi.build(f.c.white, {&f.start}, kRoiMargin);
    box = cv::Rect(roi.x0(), roi.y0(), roi.width(), roi.height());
  }
  // Preallocated inputs: float template and input, the warp matrix, the mask.
  cv::Mat input;
  f.c.white(box).convertTo(input, CV_32F);
  const cv::Mat tpl = f.templates.iplus;
  cv::Mat warp(3, 3, CV_32F);
  const cv::Mat warp0 = eccWarp(f.start, box.x, box.y);
  cv::Mat in_mask = cv::Mat::ones(box.size(), CV_8U);
  if (which == EccInput::kRoiMasked) {
    int selected = 0;
    const cv::Mat tpl_mask = surfaceSelectionMask(f, selected);
    const int drawn = cv::countNonZero(tpl_mask);
    if (drawn != selected) {
      state.SkipWithError("the selection mask does not have the tracker's pixel count");
      return;
    }
    in_mask = selectionInCrop(tpl_mask, warp0, box.size());
    cv::Mat diff;
    cv::compare(eccTemplateMask(in_mask, warp0), tpl_mask, diff, cv::CMP_NE);
    state.counters["selected"] = selected;
    state.counters["mask_mismatch_px"] = cv::countNonZero(diff);
  }
  const cv::TermCriteria crit(cv::TermCriteria::COUNT, 8, 0.0);
  // An empty mask is ECC's no-mask path (noArray()).
  const cv::Mat mask_arg = which == EccInput::kRoiMasked ? in_mask : cv::Mat();
  int threw = 0;
  for (auto _ : state) {
    warp0.copyTo(warp);
    try {
      cv::findTransformECC(tpl, input, warp, cv::MOTION_HOMOGRAPHY, crit, mask_arg, 1);
    } catch (const cv::Exception&) {
      // ECC throws when its correlation degenerates; the time still counts.
      ++threw;
    }
    benchmark::DoNotOptimize(warp.data);
  }
  // ECC's mask is fixed on the input, so this is its template pixel count at the start warp.
  state.counters["pixels"] = cv::countNonZero(eccTemplateMask(in_mask, warp0));
  state.counters["start_rms_px"] = cornerRms(eccCorners(warp0, box), f.c.surface_truth);
  state.counters["final_rms_px"] = cornerRms(eccCorners(warp, box), f.c.surface_truth);
  state.counters["threw"] = threw;
}

void BM_OpenCvEcc(benchmark::State& state) { runEcc(state, EccInput::kRoi); }
BENCHMARK(BM_OpenCvEcc)->Unit(benchmark::kMicrosecond);

void BM_OpenCvEccMasked(benchmark::State& state) { runEcc(state, EccInput::kRoiMasked); }
BENCHMARK(BM_OpenCvEccMasked)->Unit(benchmark::kMicrosecond);

void BM_OpenCvEccFullFrame(benchmark::State& state) { runEcc(state, EccInput::kFullFrame); }
BENCHMARK(BM_OpenCvEccFullFrame)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
