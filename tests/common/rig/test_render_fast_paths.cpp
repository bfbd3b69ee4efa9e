// The fast paths of rig_sim's camera frame against their references, on
// seeded random scenes: PatternCanvas (span-drawn fiducial, dirty-area
// clearing) must give the same bytes as patterns.h's make* functions, and
// the renderer's background-row shortcut the same bytes as every row
// through every kernel (RenderSettings::background_shortcut = false).
#include <gtest/gtest.h>

#include <random>

#include "geometry/homography.h"
#include "rig/camera_model.h"
#include "rig/pattern_canvas.h"
#include "rig/patterns.h"
#include "rig/plane.h"
#include "rig/renderer.h"
#include "rig/rig_config.h"
#include "rig/scene.h"
#include "tracking/aruco_marker.h"
#include "tracking/fiducial_pattern.h"
#include "random_quad.h"

namespace {

using namespace stickies;
using namespace stickies::rig;

const cv::Size kProjector(1024, 768);

// A random quad around (sometimes partly or wholly outside) the projector
// image (tests/support/random_quad.h); one in eight is four independent
// points, often non-convex: the homography's pole then crosses rows of the
// box, the per-pixel fallback.
Quad randomQuad(std::mt19937_64& rng) { return test::randomQuad(rng, {1024, 768, 200, 2, 500}); }

int differingPixels(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::compare(a, b, d, cv::CMP_NE);
  return cv::countNonZero(d);
}

// 600 random patterns in a random order, so that each is drawn over what
// the previous one left (the dirty-area clearing is exercised): exactly equal.
TEST(RigPatternCanvas, MatchesThePatternFunctionsExactly) {
  std::mt19937_64 rng(20261214);
  const FiducialLayout layouts[2] = {FiducialLayout(), FiducialLayout({0.0, 0.1, 0.3, 0.45, 0.5, 0.7, 0.9, 1.0})};
  const ArucoSpec spec;
  PatternCanvas canvas(kProjector);
  cv::Mat ref;
  int fiducials = 0, non_empty = 0;
  for (int i = 0; i < 600; ++i) {
    const int kind = static_cast<int>(rng() % 16);
    const Quad q = randomQuad(rng);
    if (kind == 0) {
      canvas.white();
      makeWhite(ref, kProjector);
    } else if (kind == 1) {
      canvas.black();
      makeBlack(ref, kProjector);
    } else if (kind == 2) {
      const bool inv = rng() % 2 == 0;
      EXPECT_EQ(canvas.aruco(q, spec, inv), makeAruco(ref, kProjector, q, spec, inv));
    } else {
      const Polarity p = rng() % 2 == 0 ? Polarity::kF : Polarity::kNotF;
      const FiducialLayout& layout = layouts[rng() % 4 == 0 ? 1 : 0];
      canvas.fiducial(q, p, layout);
      makeFiducial(ref, kProjector, q, p, layout);
      ++fiducials;
      non_empty += cv::countNonZero(ref) > 0;
    }
    ASSERT_EQ(differingPixels(canvas.image(), ref), 0) << "pattern " << i << " kind " << kind;
  }
  // The scenes are not trivial: most fiducials land (partly) in the image.
  EXPECT_GT(fiducials, 400);
  EXPECT_GT(non_empty, fiducials / 2);
}

// Quads whose grid lines pass exactly through pixel centres (integer
// corners of an axis-aligned square with lines at multiples of 1/6 of a
// side of 6k px): the spans' boundary pixels are exactly on a line, where
// only the reference's own arithmetic decides.
TEST(RigPatternCanvas, LinesThroughPixelCentresMatchTheReference) {
  PatternCanvas canvas(kProjector);
  cv::Mat ref;
  for (int k = 1; k <= 60; ++k) {
    const Quad q = rectQuad(100 + k, 50 + 2 * k, 6.0 * k, 6.0 * k);
    for (const Polarity p : {Polarity::kF, Polarity::kNotF}) {
      canvas.fiducial(q, p, FiducialLayout());
      makeFiducial(ref, kProjector, q, p);
      ASSERT_EQ(differingPixels(canvas.image(), ref), 0) << "side " << 6 * k;
    }
  }
}

// 40 seeded random scenes: sheet pose (some partly outside the image or
// seen at a grazing angle), camera size (odd widths exercise the kernels'
// scalar tails), blur, noise, projector samples, gain, a fiducial on a
// random quad; the shortcut changes no byte. Per scene the share of
// background-only rows is checked to be non-trivial overall.
TEST(RigRendererShortcut, BackgroundRowsGiveTheSameBytes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  cv::RNG cvrng(11);
  cv::Mat tex(240, 300, CV_32FC1);
  cvrng.fill(tex, cv::RNG::UNIFORM, 0.0, 1.0);
  const double blurs[3] = {0.0, 0.6, 1.5};
  const cv::Size cams[3] = {{640, 480}, {333, 251}, {650, 470}};
  int background_rows = 0, rows = 0;
  for (int i = 0; i < 40; ++i) {
    const cv::Size cs = cams[i % 3];
    const Vec3 centre(100.0, 0.0, 0.0);
    const RigidTransform device_to_world{lookAtRotation(centre, Vec3(0.0, 0.0, 600.0)), centre};
    const PinholeModel cam(Intrinsics::fromSensor(cs.width, cs.height, 3.5, 4.8 * 640.0 / cs.width),
                           device_to_world.inverse());
    const RigidTransform pose{rotationFromRpyDeg(-40 + 80 * u(rng), -60 + 120 * u(rng), 360 * u(rng)),
                              Vec3(-120 + 240 * u(rng), -90 + 180 * u(rng), 450 + 300 * u(rng))};
    const Scene scene(TexturedPlane(tex, 160 + 150 * u(rng)), pose, cam, defaultProjector());
    RenderSettings s;
    s.blur_sigma_px = blurs[rng() % 3];
    s.noise = rng() % 4 != 0;
    s.projector_samples = rng() % 2 == 0 ? 1 : 4;
    s.seed = rng();
    RenderSettings ref_s = s;
    ref_s.background_shortcut = false;
    Renderer fast(scene, s), ref(scene, ref_s);
    if (rng() % 3 == 0) {
      const double gain = 0.5 + 2.0 * u(rng);
      fast.setGain(gain);
      ref.setGain(gain);
    }
    std::mt19937_64 qrng(rng());
    cv::Mat pattern, a, b;
    makeFiducial(pattern, kProjector, randomQuad(qrng), Polarity::kF);
    const FrameGeometry g = scene.at(0.0);
    for (uint64_t seq : {uint64_t{0}, uint64_t{9}}) {
      fast.render(g, pattern, seq, a);
      ref.render(g, pattern, seq, b);
      ASSERT_EQ(differingPixels(a, b), 0) << "scene " << i << " seq " << seq;
    }
    // Background-only rows: constant apart from noise; count rows without any
    // value off the background's range to see that the shortcut was taken.
    cv::Mat clean_img;
    RenderSettings c = s;
    c.noise = false;
    Renderer(scene, c).render(g, pattern, 0, clean_img);
    for (int y = 0; y < clean_img.rows; ++y) {
      double lo = 0, hi = 0;
      cv::minMaxLoc(clean_img.row(y), &lo, &hi);
      background_rows += lo == hi;
      ++rows;
    }
  }
  EXPECT_GT(background_rows, rows / 5) << "the scenes hardly have background rows: the test tests little";
  EXPECT_LT(background_rows, rows * 9 / 10);
}

// The ring's background rows are kept from frame to frame (not copied
// again): over a moving sheet (rows change between sheet and background)
// and a gain change halfway (the background row changes), each frame is
// still the reference's, byte for byte.
TEST(RigRendererShortcut, BackgroundRowsKeptAcrossFramesGiveTheSameBytes) {
  const Config c = Config::parse("plane: {motion: {type: circular, frequency_hz: 2, radius_mm: 120}}\n");
  const RigConfig cfg = parseRigConfig(c);
  const Scene scene = buildScene(cfg);
  RenderSettings ref_s = cfg.render;
  ref_s.background_shortcut = false;
  Renderer fast(scene, cfg.render), ref(scene, ref_s);
  cv::Mat pattern, a, b;
  makeWhite(pattern, kProjector);
  int changed_rows = 0;
  std::vector<int> last_sheet_rows;
  for (int f = 0; f < 24; ++f) {
    if (f == 12) {
      fast.setGain(1.7);
      ref.setGain(1.7);
    }
    const FrameGeometry g = scene.at(0.02 * f);
    fast.render(g, pattern, static_cast<uint64_t>(f), a);
    ref.render(g, pattern, static_cast<uint64_t>(f), b);
    ASSERT_EQ(differingPixels(a, b), 0) << "frame " << f;
    // Which rows show the sheet (noise-free render, rows not constant).
    RenderSettings clean = cfg.render;
    clean.noise = false;
    cv::Mat img;
    Renderer(scene, clean).render(g, pattern, 0, img);
    std::vector<int> sheet_rows;
    for (int y = 0; y < img.rows; ++y) {
      double lo = 0, hi = 0;
      cv::minMaxLoc(img.row(y), &lo, &hi);
      if (lo != hi) sheet_rows.push_back(y);
    }
    if (f > 0 && sheet_rows != last_sheet_rows) ++changed_rows;
    last_sheet_rows = sheet_rows;
  }
  EXPECT_GT(changed_rows, 10) << "the sheet must move across rows between frames";
}

}  // namespace
