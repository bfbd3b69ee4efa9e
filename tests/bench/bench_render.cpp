// The virtual rig's camera: one full 640x480 frame with the default config
// (configs/rig.yaml defaults: graf1 texture, blur 0.6 px, noise on), lit by
// the fiducial F placed at the true surface corners. Budget: <= 1 ms on one
// core, so that the rig can keep up with a 400 Hz loop with time to spare.
#include <benchmark/benchmark.h>
#include <time.h>

#include <functional>

#include "geometry/homography.h"
#include "rig/content.h"
#include "rig/pattern_canvas.h"
#include "rig/patterns.h"
#include "rig/renderer.h"
#include "rig/rig_config.h"

namespace {

using namespace stickies;
using namespace stickies::rig;

// Thread CPU time, us: the machine is shared, wall time is not ours.
double threadCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

// CPU us per call of f(i), over enough calls for ~50 ms.
double referenceUs(const std::function<void(int64_t)>& f) {
  int64_t n = 0;
  const double t0 = threadCpuUs();
  double t = t0;
  while (t - t0 < 50000.0 || n < 10) {
    f(n++);
    t = threadCpuUs();
  }
  return (t - t0) / static_cast<double>(n);
}

// `ref_us` / `speedup`: the same frame with RenderSettings::background_shortcut
// off (every row through every kernel, the previous renderer), measured in
// the same run.
void renderFrame(benchmark::State& state, int projector_samples, double sheet_width_mm = 0.0) {
  RigConfig cfg = parseRigConfig(Config{});
  cfg.render.projector_samples = projector_samples;
  if (sheet_width_mm > 0) cfg.plane_width_mm = sheet_width_mm;
  const Scene scene = buildScene(cfg);
  Renderer renderer(scene, cfg.render);
  const FrameGeometry g = scene.at(0.0);
  const auto fid = cameraToProjector(g, g.surface_cam);
  if (!fid) {
    state.SkipWithError("surface not lit by the projector");
    return;
  }
  const auto& pk = scene.projector().intrinsics();
  cv::Mat pattern, out(480, 640, CV_8UC1);
  makeFiducial(pattern, cv::Size(pk.width_px, pk.height_px), *fid, Polarity::kF);
  RenderSettings ref_s = cfg.render;
  ref_s.background_shortcut = false;
  Renderer reference(scene, ref_s);
  const double ref = referenceUs([&](int64_t i) { reference.render(g, pattern, static_cast<uint64_t>(i), out); });
  uint64_t seq = 0;
  const double t0 = threadCpuUs();
  for (auto _ : state) {
    renderer.render(g, pattern, seq++, out);
    benchmark::DoNotOptimize(out.data);
    benchmark::ClobberMemory();
  }
  const double us = (threadCpuUs() - t0) / static_cast<double>(std::max<uint64_t>(1, seq));
  state.SetItemsProcessed(state.iterations() * 640 * 480);
  state.counters["ref_us"] = ref;
  state.counters["speedup"] = ref / us;
}

// The default config (2x2 projector supersampling).
void BM_RenderFrame(benchmark::State& state) { renderFrame(state, 4); }
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMicrosecond);

// The same with the nearest projector pixel (render.projector_samples: 1).
void BM_RenderFrameNearest(benchmark::State& state) { renderFrame(state, 1); }
BENCHMARK(BM_RenderFrameNearest)->Unit(benchmark::kMicrosecond);

// Worst case: a 600 mm sheet fills the whole camera image, so every pixel
// does the full lookup (the default sheet covers ~15 % of the image and the
// background is nearly free).
void BM_RenderFrameFullSheet(benchmark::State& state) { renderFrame(state, 1, 600.0); }
BENCHMARK(BM_RenderFrameFullSheet)->Unit(benchmark::kMicrosecond);

void BM_RenderFrameFullSheetSupersampled(benchmark::State& state) { renderFrame(state, 4, 600.0); }
BENCHMARK(BM_RenderFrameFullSheetSupersampled)->Unit(benchmark::kMicrosecond);

// Geometry of one frame (pose, homographies, truth): once per frame as well.
void BM_SceneAt(benchmark::State& state) {
  const Scene scene = buildScene(parseRigConfig(Config{}));
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(scene.at(t));
    t += 0.0025;
  }
}
BENCHMARK(BM_SceneAt);

// rig_sim's camera frame before the render: the projector image of the
// exposed binary frame. Tracking alternates F and ~F and the controller moves
// the quad every frame, so each iteration draws a new quad (0.01 px steps).
// The previous path (rig::makeFiducial: clear 1024x768, classify every pixel
// of the box) is measured in the same run: `ref_us` (thread CPU time per
// pattern) and `speedup` = ref_us / this benchmark's CPU time per pattern.
struct PatternScene {
  Scene scene = buildScene(parseRigConfig(Config{}));
  FrameGeometry g = scene.at(0.0);
  Quad fid = *cameraToProjector(g, g.surface_cam);
  cv::Size size{scene.projector().intrinsics().width_px, scene.projector().intrinsics().height_px};
  Quad at(int64_t i) const {
    Quad q = fid;
    for (Vec2& p : q) p += Vec2(0.01 * static_cast<double>(i % 100), 0.007 * static_cast<double>(i % 100));
    return q;
  }
  static Polarity polarity(int64_t i) { return i % 2 == 0 ? Polarity::kF : Polarity::kNotF; }
};

void BM_FiducialPatternReference(benchmark::State& state) {
  const PatternScene ps;
  cv::Mat pattern;
  int64_t i = 0;
  for (auto _ : state) {
    makeFiducial(pattern, ps.size, ps.at(i), PatternScene::polarity(i));
    benchmark::DoNotOptimize(pattern.data);
    ++i;
  }
}
BENCHMARK(BM_FiducialPatternReference)->Unit(benchmark::kMicrosecond);

void BM_FiducialPatternCanvas(benchmark::State& state) {
  const PatternScene ps;
  cv::Mat pattern;
  const double ref = referenceUs([&](int64_t i) { makeFiducial(pattern, ps.size, ps.at(i), PatternScene::polarity(i)); });
  PatternCanvas canvas(ps.size);
  int64_t i = 0;
  const double t0 = threadCpuUs();
  for (auto _ : state) {
    canvas.fiducial(ps.at(i), PatternScene::polarity(i), FiducialLayout());
    benchmark::DoNotOptimize(canvas.image().data);
    ++i;
  }
  const double us = (threadCpuUs() - t0) / static_cast<double>(std::max<int64_t>(1, i));
  state.counters["ref_us"] = ref;
  state.counters["speedup"] = ref / us;
}
BENCHMARK(BM_FiducialPatternCanvas)->Unit(benchmark::kMicrosecond);

// The whole camera frame of rig_sim without LCM: pattern + render (default
// config: 4 projector samples, blur, noise). Reference: the previous path,
// makeFiducial + the render without the background shortcut, measured in the
// same run (`ref_us`, `speedup`); `frames_per_s`
// = 1e6 / CPU us per frame, the single-threaded render throughput.
void BM_CameraFrame(benchmark::State& state) {
  PatternScene ps;
  RigConfig cfg = parseRigConfig(Config{});
  Renderer renderer(ps.scene, cfg.render);
  RenderSettings ref_s = cfg.render;
  ref_s.background_shortcut = false;
  Renderer reference(ps.scene, ref_s);
  cv::Mat pattern, out(480, 640, CV_8UC1);
  const double ref = referenceUs([&](int64_t i) {
    makeFiducial(pattern, ps.size, ps.at(i), PatternScene::polarity(i));
    reference.render(ps.g, pattern, static_cast<uint64_t>(i), out);
  });
  PatternCanvas canvas(ps.size);
  int64_t i = 0;
  const double t0 = threadCpuUs();
  for (auto _ : state) {
    canvas.fiducial(ps.at(i), PatternScene::polarity(i), FiducialLayout());
    renderer.render(ps.g, canvas.image(), static_cast<uint64_t>(i), out);
    benchmark::DoNotOptimize(out.data);
    ++i;
  }
  const double us = (threadCpuUs() - t0) / static_cast<double>(std::max<int64_t>(1, i));
  state.counters["ref_us"] = ref;
  state.counters["speedup"] = ref / us;
  state.counters["frames_per_s"] = 1e6 / us;
}
BENCHMARK(BM_CameraFrame)->Unit(benchmark::kMicrosecond);

// Process CPU time, us: OpenCV's warp runs on its thread pool, whose
// threads' time a thread clock would miss.
double processCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

// CPU us per call of f(i) by the process clock, over enough calls for ~50 ms.
double referenceProcessUs(const std::function<void(int64_t)>& f) {
  int64_t n = 0;
  const double t0 = processCpuUs();
  double t = t0;
  while (t - t0 < 50000.0 || n < 10) {
    f(n++);
    t = processCpuUs();
  }
  return (t - t0) / static_cast<double>(n);
}

// The observer view's projector image: the time-averaged content warp and
// fiducial share, drawn in their boxes (composeObserverPattern) against the
// whole-image warpPerspective and mask (composeObserverPatternReference)
// measured in the same run: `ref_us` / `speedup` by the process's CPU clock
// (cv threads as the process has them, the default pool).
void observerPattern(benchmark::State& state, bool render) {
  PatternScene ps;
  RigConfig cfg = parseRigConfig(Config{});
  RenderSettings s = cfg.render;
  s.noise = false;
  Renderer renderer(ps.scene, s);
  const cv::Mat content = makeTestCard({512, 512});
  const Mat3 content_h = *homographyFrom4(unitSquare(), ps.fid);
  cv::Mat scratch, pattern, out(480, 640, CV_8UC1);
  const double ref = referenceProcessUs([&](int64_t i) {
    composeObserverPatternReference(content, content_h, ps.at(i), true, 0.5, ps.size, scratch, pattern);
    if (render) renderer.render(ps.g, pattern, static_cast<uint64_t>(i), out);
  });
  int64_t i = 0;
  const double t0 = processCpuUs();
  for (auto _ : state) {
    composeObserverPattern(content, content_h, ps.at(i), true, 0.5, ps.size, scratch, pattern);
    if (render) renderer.render(ps.g, pattern, static_cast<uint64_t>(i), out);
    benchmark::DoNotOptimize(out.data);
    benchmark::DoNotOptimize(pattern.data);
    ++i;
  }
  const double us = (processCpuUs() - t0) / static_cast<double>(std::max<int64_t>(1, i));
  state.counters["cpu_us"] = us;
  state.counters["ref_us"] = ref;
  state.counters["speedup"] = ref / us;
}

void BM_ObserverPattern(benchmark::State& state) { observerPattern(state, false); }
BENCHMARK(BM_ObserverPattern)->Unit(benchmark::kMicrosecond);

// rig_sim's observer view (every rig.observer_every-th frame): the
// projector image above and a noise-free render.
void BM_ObserverView(benchmark::State& state) { observerPattern(state, true); }
BENCHMARK(BM_ObserverView)->Unit(benchmark::kMicrosecond);

}  // namespace
