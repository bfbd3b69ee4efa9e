// The virtual rig's camera: one full 640x480 frame with the default config
// (configs/rig.yaml defaults: graf1 texture, blur 0.6 px, noise on), lit by
// the fiducial F placed at the true surface corners. Budget: <= 1 ms on one
// core, so that the rig can keep up with a 400 Hz loop with time to spare.
#include <benchmark/benchmark.h>

#include "rig/patterns.h"
#include "rig/renderer.h"
#include "rig/rig_config.h"

namespace {

using namespace stickies;
using namespace stickies::rig;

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
  uint64_t seq = 0;
  for (auto _ : state) {
    renderer.render(g, pattern, seq++, out);
    benchmark::DoNotOptimize(out.data);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * 640 * 480);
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

}  // namespace
