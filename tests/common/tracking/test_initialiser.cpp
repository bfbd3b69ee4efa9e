// Initialisation: the marker is found under perspective, ambient light and
// noise, its corners are ordered like the user rectangle, and a missing
// marker is a clean failure.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "rig/patterns.h"
#include "rig/renderer.h"
#include "rig/rig_config.h"
#include "rig/scene.h"
#include "synthetic.h"
#include "tracking/initialiser.h"

using namespace stickies;
using namespace stickies::testing;

namespace {
InitFrames renderInit(const cv::Mat& texture, const Quad& surface, const Quad& marker, double ambient, double noise,
                      uint64_t seed) {
  SceneSpec s;
  s.surface = surface;
  s.fiducial = marker;
  s.ambient = ambient;
  s.noise_sigma = noise;
  InitFrames f;
  s.noise_seed = seed + 1;
  s.light = Light::kAllOn;
  f.white = renderScene(texture, s);
  s.noise_seed = seed + 2;
  s.light = Light::kOff;
  f.black = renderScene(texture, s);
  s.noise_seed = seed + 3;
  s.aruco = true;
  f.aruco = renderScene(texture, s);
  s.noise_seed = seed + 4;
  s.aruco_inverted = true;
  f.aruco_inv = renderScene(texture, s);
  return f;
}
}  // namespace

TEST(Initialiser, FindsMarkerUnderPerspectiveAmbientAndNoise) {
  const Quad rect = rectQuad(412, 284, 200, 200);  // projector px
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    cv::RNG rng(seed);
    const cv::Mat tex = proceduralTexture(256, seed);
    const Quad surface = randomSurfaceQuad(rng, 320, 240, 160, 20.0);  // strong perspective jitter
    const Quad marker = randomSurfaceQuad(rng, 320 + rng.uniform(-5., 5.), 240, 130, 12.0);
    const double ambient = 30.0 + 10.0 * seed;
    const InitFrames f = renderInit(tex, surface, marker, ambient, 2.0, seed * 10);
    const InitResult r = initialise(f, rect, InitConfig{});
    ASSERT_TRUE(r.ok()) << "seed " << seed << ": " << toString(r.failure);
    // Corner order follows the rectangle: corner i of the marker is rect[i].
    EXPECT_LT(cornerRms(r.surface_corners, marker), 1.0) << "seed " << seed;
    const Quad mapped = applyH(r.H_pc, r.surface_corners);
    EXPECT_LT(cornerRms(mapped, rect), 1e-6);
    EXPECT_TRUE(r.templates.valid());
    EXPECT_GT(r.templates.iplus_mean, r.templates.iminus_mean);
  }
}

TEST(Initialiser, RotatedCameraKeepsCornerOrder) {
  // The camera sees the marker upside down: corner 0 still maps to rect[0].
  const Quad rect = rectQuad(100, 100, 300, 300);
  const cv::Mat tex = proceduralTexture(256, 4);
  const Quad upright = rectQuad(255, 175, 130, 130);
  const Quad rotated = {upright[2], upright[3], upright[0], upright[1]};
  const InitFrames f = renderInit(tex, upright, rotated, 60, 1.0, 77);
  const InitResult r = initialise(f, rect, InitConfig{});
  ASSERT_TRUE(r.ok()) << toString(r.failure);
  EXPECT_LT(cornerRms(r.surface_corners, rotated), 1.0);
}

TEST(Initialiser, FailsCleanlyWithoutMarker) {
  const cv::Mat tex = proceduralTexture(256, 2);
  const Quad q = rectQuad(255, 175, 130, 130);
  InitFrames f = renderInit(tex, q, q, 60, 1.0, 5);
  f.aruco = f.white.clone();
  f.aruco_inv = f.black.clone();
  EXPECT_EQ(initialise(f, rectQuad(0, 0, 100, 100), InitConfig{}).failure, InitFailure::kNoMarker);
  // Projector off for all four: nothing to threshold.
  InitFrames dark = f;
  dark.white = f.black.clone();
  dark.aruco = f.black.clone();
  dark.aruco_inv = f.black.clone();
  EXPECT_EQ(initialise(dark, rectQuad(0, 0, 100, 100), InitConfig{}).failure, InitFailure::kLowContrast);
  // Wrong marker id: not this marker.
  InitFrames ok = renderInit(tex, q, q, 60, 1.0, 6);
  InitConfig other;
  other.marker.marker_id = 7;
  EXPECT_EQ(initialise(ok, rectQuad(0, 0, 100, 100), other).failure, InitFailure::kNoMarker);
}

// ------------------------------------------------------------------ on the rig
// The four init frames rendered by the virtual rig (common/rig) at known
// geometry, against the rig's truth: the init rectangle (projector px)
// projected into the camera through the sheet at the ARUCO frame
// (services/rig_sim recordAnchor).
namespace {
struct RigInitCase {
  std::string texture = rig::kDefaultTexture;
  rig::Vec3 rpy_deg = rig::Vec3::Zero();
  rig::Vec3 position_mm = rig::Vec3(0, 0, 600);
  bool noise = true;
  double blur_sigma_px = 0.6;
  int projector_samples = 4;
  double speed_mm_s = 0.0;  ///< sheet motion during the four captures (400 fps), mm/s
  int motion_axis = 0;      ///< along world x (0), y (1) or z (2, depth)
  uint64_t seed = 1;
};

struct RigInitOutcome {
  InitResult result;
  Quad truth{};
  double rms = -1.0;
};

const char* kGraf = "/usr/share/doc/opencv-doc/examples/data/graf1.png";
const char* kBaboon = "/usr/share/doc/opencv-doc/examples/data/baboon.jpg";
const char* kFruits = "/usr/share/doc/opencv-doc/examples/data/fruits.jpg";

RigInitOutcome runRigInit(const RigInitCase& c, const InitConfig& icfg = {}) {
  using namespace stickies::rig;
  RigConfig cfg;
  cfg.texture_path = c.texture;
  cfg.plane_rest_to_world = RigidTransform{rotationFromRpyDeg(c.rpy_deg.x(), c.rpy_deg.y(), c.rpy_deg.z()),
                                           c.position_mm};
  cfg.render.noise = c.noise;
  cfg.render.blur_sigma_px = c.blur_sigma_px;
  cfg.render.projector_samples = c.projector_samples;
  cfg.render.seed = c.seed;
  if (c.speed_mm_s != 0.0) {
    PoseOffset end;
    end.translation_mm = Vec3::Zero();
    end.translation_mm[c.motion_axis] = c.speed_mm_s;
    cfg.plane_motion = Trajectory::fromSamples({TimedPose{0.0, {}}, TimedPose{1.0, end}});
  }
  const Scene scene = buildScene(cfg);
  Renderer renderer(scene, cfg.render);
  const Quad rect = rectQuad(351.5, 223.5, 320, 320);  // configs/sim.yaml projector.init_rect_px
  const cv::Size proj(1024, 768);
  InitFrames f;
  cv::Mat pattern;
  cv::Mat* dst[4] = {&f.white, &f.black, &f.aruco, &f.aruco_inv};
  RigInitOutcome out;
  for (int k = 0; k < 4; ++k) {
    const FrameGeometry g = scene.at(k / 400.0);
    switch (k) {
      case 0: makeWhite(pattern, proj); break;
      case 1: makeBlack(pattern, proj); break;
      default: makeAruco(pattern, proj, rect, icfg.marker, k == 3); break;
    }
    renderer.render(g, pattern, static_cast<uint64_t>(100 + k), *dst[k]);
    if (k == 2) out.truth = *projectorToCamera(g, rect);
  }
  out.result = initialise(f, rect, icfg);
  if (out.result.ok()) out.rms = cornerRms(out.result.surface_corners, out.truth);
  return out;
}
}  // namespace

// The surface corners from the init frames on the rig (graf1, the sim's
// operating point: noise, blur 0.6 px, 2x2 projector samples) lie within
// 0.3 px RMS of the rig's truth. ArUco's own corners (CORNER_REFINE_SUBPIX on
// the binarised, smoothed marker) were 0.8-1.7 px off here: the detector
// locates corners on a blurred, rounded binary corner (see docs/tracking.md).
TEST(InitialiserRig, SurfaceCornersMatchTheRigTruth) {
  const std::vector<std::pair<rig::Vec3, rig::Vec3>> poses = {{{0, 0, 0}, {0, 0, 600}}, {{8, -12, 20}, {5, 0, 600}}};
  for (const auto& [rpy, pos] : poses)
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      RigInitCase c;
      c.rpy_deg = rpy;
      c.position_mm = pos;
      c.seed = seed;
      const RigInitOutcome o = runRigInit(c);
      ASSERT_TRUE(o.result.ok()) << "seed " << seed << ": " << toString(o.result.failure);
      EXPECT_TRUE(o.result.edges_refined) << "seed " << seed;
      EXPECT_LT(o.rms, 0.3) << "pose " << rpy.transpose() << " seed " << seed;
      // H_pc still maps the corners onto the rectangle.
      EXPECT_LT(cornerRms(applyH(o.result.H_pc, o.result.surface_corners), rectQuad(351.5, 223.5, 320, 320)), 1e-6);
    }
  // Off: the detector's corners, as before.
  InitConfig off;
  off.refine_edges = false;
  const RigInitOutcome o = runRigInit(RigInitCase{}, off);
  ASSERT_TRUE(o.result.ok());
  EXPECT_FALSE(o.result.edges_refined);
  EXPECT_LT(cornerRms(o.result.surface_corners, o.result.aruco_corners), 1e-12);
}

// Before / after the edge refinement over poses, textures, noise and blur,
// and under motion between the four captures: the table of docs/tracking.md
// ("Initialiser corner accuracy"). Run with --gtest_also_run_disabled_tests.
TEST(InitialiserRig, DISABLED_CornerAccuracyTable) {
  struct Pose { const char* name; rig::Vec3 rpy, pos; };
  const std::vector<Pose> poses = {{"rest", {0, 0, 0}, {0, 0, 600}},
                                   {"tilt", {8, -12, 20}, {5, 0, 600}},
                                   {"yaw", {-6, 10, -15}, {-8, 6, 620}}};
  const std::vector<std::pair<const char*, const char*>> textures = {{"graf1", kGraf}, {"baboon", kBaboon},
                                                                     {"fruits", kFruits}};
  // RMS over seeds of the corner RMS, and the mean TL offset, for refine off / on.
  auto stats = [](const std::vector<RigInitCase>& cases, bool refine) {
    InitConfig icfg;
    icfg.refine_edges = refine;
    double sum2 = 0.0, worst = 0.0;
    int n = 0, fails = 0, fallback = 0;
    Vec2 tl = Vec2::Zero();
    for (const RigInitCase& c : cases) {
      const RigInitOutcome o = runRigInit(c, icfg);
      if (!o.result.ok()) {
        ++fails;
        continue;
      }
      if (refine && !o.result.edges_refined) ++fallback;
      sum2 += o.rms * o.rms;
      worst = std::max(worst, o.rms);
      ++n;
      tl += o.result.surface_corners[0] - o.truth[0];
    }
    if (n) tl /= n;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.3f (max %.3f) TL %+.2f %+.2f%s%s", n ? std::sqrt(sum2 / n) : -1.0, worst, tl.x(),
                  tl.y(), fails ? (" FAIL " + std::to_string(fails)).c_str() : "",
                  fallback ? (" fallback " + std::to_string(fallback)).c_str() : "");
    return std::string(buf);
  };
  std::printf("%-7s %-5s %-5s %-4s | %-40s | %s\n", "texture", "pose", "noise", "blur", "ArUco corners: rms px",
              "edge fit: rms px");
  for (const auto& [tname, tpath] : textures)
    for (const Pose& p : poses)
      for (bool noise : {false, true})
        for (double blur : {0.0, 0.6}) {
          std::vector<RigInitCase> cases;
          for (uint64_t seed = 1; seed <= (noise ? 5u : 1u); ++seed) {
            RigInitCase c;
            c.texture = tpath;
            c.rpy_deg = p.rpy;
            c.position_mm = p.pos;
            c.noise = noise;
            c.blur_sigma_px = blur;
            c.seed = seed;
            cases.push_back(c);
          }
          std::printf("%-7s %-5s %-5d %-4.1f | %-40s | %s\n", tname, p.name, noise, blur, stats(cases, false).c_str(),
                      stats(cases, true).c_str());
        }
  std::printf("motion during the four captures (graf1, tilt pose, noise, blur 0.6, 5 seeds):\n");
  for (int axis : {0, 2})
    for (double v : {0.0, 10.0, 25.0, 50.0, 100.0, 200.0, 400.0}) {
      std::vector<RigInitCase> cases;
      for (uint64_t seed = 1; seed <= 5; ++seed) {
        RigInitCase c;
        c.rpy_deg = poses[1].rpy;
        c.position_mm = poses[1].pos;
        c.speed_mm_s = v;
        c.motion_axis = axis;
        c.seed = seed;
        cases.push_back(c);
      }
      std::printf("  %c %5.0f mm/s | %-40s | %s\n", "xyz"[axis], v, stats(cases, false).c_str(),
                  stats(cases, true).c_str());
    }
}
