// The virtual rig: camera models, plane homographies, trajectories, the
// renderer and its configuration. Every random draw is seeded; every
// tolerance is stated next to its assertion with the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "error_of.h"
#include "geometry/homography.h"
#include "rig/camera_model.h"
#include "rig/content.h"
#include "rig/patterns.h"
#include "rig/plane.h"
#include "rig/render_kernels.h"
#include "rig/renderer.h"
#include "rig/rig_config.h"
#include "rig/scene.h"
#include "rig/trajectory.h"
#include "tracking/aruco_marker.h"
#include "tracking/fiducial_pattern.h"
#include "tracking/initialiser.h"

namespace {

using namespace stickies;
using namespace stickies::rig;
namespace fs = std::filesystem;

constexpr double kPi = std::numbers::pi;

// A scratch directory per test binary run, removed at the end.
class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("stickies-rig-test-" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name, const std::string& content) const {
    const fs::path p = path_ / name;
    std::ofstream(p) << content;
    return p.string();
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

const TempDir& tmp() {
  static TempDir d;
  return d;
}

// Uniform white paper (reflectance 1), 800 x 640 texels.
cv::Mat whiteTexture(int cols = 800, int rows = 640) { return cv::Mat(rows, cols, CV_32FC1, cv::Scalar(1.0)); }

// Smooth random reflectance in [0.2, 1].
cv::Mat smoothTexture(int cols, int rows, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat t(rows, cols, CV_32FC1);
  rng.fill(t, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(t, t, cv::Size(0, 0), 3.0);
  cv::normalize(t, t, 0.2, 1.0, cv::NORM_MINMAX);
  return t;
}

RigidTransform restPlane() { return RigidTransform{Mat3::Identity(), Vec3(0, 0, 600)}; }

Scene makeScene(const cv::Mat& tex, double width_mm, const PinholeModel& cam = defaultCamera(),
                const RigidTransform& plane = restPlane()) {
  return Scene(TexturedPlane(tex, width_mm), plane, cam, defaultProjector());
}

RenderSettings clean() {  // no noise, no blur, nearest projector pixel: values are the model exactly
  RenderSettings s;
  s.noise = false;
  s.blur_sigma_px = 0.0;
  s.projector_samples = 1;
  return s;
}

cv::Size projSize() { return {1024, 768}; }

uint8_t at(const cv::Mat& img, const Vec2& p) {
  return img.at<uint8_t>(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x())));
}

std::string errorOf(const std::function<void()>& f) { return test::errorOf<std::exception>(f); }

// ---------------------------------------------------------------- camera

TEST(RigPose, RpyFromRotationInvertsRotationFromRpy) {
  for (const Vec3& rpy : {Vec3(0, 0, 0), Vec3(10, -20, 35), Vec3(-170, 80, 179), Vec3(45, -89, -90)}) {
    const Vec3 back = rpyDegFromRotation(rotationFromRpyDeg(rpy[0], rpy[1], rpy[2]));
    // 1e-6 deg: double round trip (asin near +-90 deg loses a few digits).
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], rpy[i], 1e-6) << "axis " << i << " of " << rpy.transpose();
  }
}

TEST(RigCamera, DefaultsMatchTheHardware) {
  const PinholeModel cam = defaultCamera();
  EXPECT_EQ(cam.intrinsics().width_px, 640);
  EXPECT_EQ(cam.intrinsics().height_px, 480);
  EXPECT_NEAR(cam.intrinsics().fx_px, 3.5 / 0.0048, 1e-9);  // 729.17 px
  // Toed in: the plane's rest centre is on the optical axis (1e-9 px: exact arithmetic).
  const auto c = cam.project(Vec3(0, 0, 600));
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->x(), 319.5, 1e-9);
  EXPECT_NEAR(c->y(), 239.5, 1e-9);
  EXPECT_NEAR(cam.centreWorld().x(), 100.0, 1e-12);
  // A 120 mm quad at 600 mm spans a sensible part of the projector (a third of its width).
  const PinholeModel proj = defaultProjector();
  const double span = proj.project(Vec3(60, 0, 600))->x() - proj.project(Vec3(-60, 0, 600))->x();
  EXPECT_NEAR(span, 320.0, 1e-9);
}

TEST(RigCamera, ProjectBackProjectRoundTrip) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-50, 690), uy(-50, 530), ud(100, 3000);
  for (const PinholeModel& dev :
       {defaultCamera(), defaultProjector(),
        PinholeModel(Intrinsics{800, 780, 300, 250, 640, 480},
                     RigidTransform{rotationFromRpyDeg(10, -20, 35), Vec3(-200, 30, 50)})}) {
    for (int i = 0; i < 200; ++i) {
      const Vec2 px(ux(rng), uy(rng));
      const Ray ray = dev.backProject(px);
      EXPECT_NEAR(ray.direction.norm(), 1.0, 1e-12);
      const Vec3 X = ray.at(ud(rng));
      const auto back = dev.project(X);
      ASSERT_TRUE(back);
      // Double precision through a few mm-scale transforms: 1e-8 px.
      EXPECT_NEAR(back->x(), px.x(), 1e-8);
      EXPECT_NEAR(back->y(), px.y(), 1e-8);
      EXPECT_FALSE(dev.project(ray.at(-10.0)));  // behind the device: no pixel
    }
  }
}

// ----------------------------------------------------------------- plane

TEST(RigPlane, HomographiesAgreeWithProjection) {
  const TexturedPlane plane(whiteTexture(), 200.0);
  const PinholeModel cam = defaultCamera(), proj = defaultProjector();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ua(-100, 100), ub(-80, 80);
  for (const RigidTransform& pose :
       {restPlane(), RigidTransform{rotationFromRpyDeg(15, -25, 10), Vec3(20, -15, 650)},
        RigidTransform{rotationFromRpyDeg(-30, 20, 90), Vec3(-30, 10, 500)}}) {
    const PlaneHomographies h = planeHomographies(plane, pose, cam, proj);
    ASSERT_TRUE(h.plane_visible);
    ASSERT_TRUE(h.projector_lights_visible_face);
    const Mat3 texel_from_mm = plane.texelFromPlaneMm();
    for (int i = 0; i < 100; ++i) {
      const Vec2 ab(ua(rng), ub(rng));
      const Vec3 X = TexturedPlane::toWorld(pose, ab);
      const Vec2 c = *cam.project(X), p = *proj.project(X);
      const Vec2 texel = applyH(texel_from_mm, ab);
      const Vec3 ht = h.cam_to_texel * Vec3(c.x(), c.y(), 1.0);
      const Vec3 hp = h.cam_to_projector * Vec3(c.x(), c.y(), 1.0);
      EXPECT_GT(ht.z(), 0.0);  // in front of the camera
      EXPECT_GT(hp.z(), 0.0);  // and of the projector
      // The brief's bound: 1e-6 px (double arithmetic gives ~1e-10).
      EXPECT_LT((Vec2(ht.x() / ht.z(), ht.y() / ht.z()) - texel).norm(), 1e-6);
      EXPECT_LT((Vec2(hp.x() / hp.z(), hp.y() / hp.z()) - p).norm(), 1e-6);
      EXPECT_LT((applyH(h.projector_to_cam, p) - c).norm(), 1e-6);
    }
  }
}

TEST(RigPlane, SheetSeenFromBehindTheProjectorIsNotLit) {
  const TexturedPlane plane(whiteTexture(), 200.0);
  // Camera behind the sheet (z = 1200 looking back at it): the projector lights the other face.
  const Vec3 eye(0, 0, 1200);
  const PinholeModel cam(Intrinsics::fromSensor(640, 480, 3.5, 4.8),
                         RigidTransform{lookAtRotation(eye, Vec3(0, 0, 600)), eye}.inverse());
  const PlaneHomographies h = planeHomographies(plane, restPlane(), cam, defaultProjector());
  EXPECT_TRUE(h.plane_visible);
  EXPECT_FALSE(h.projector_lights_visible_face);
}

TEST(RigPlane, LoadsAnyImageAsReflectance) {
  // 8-bit grey 128: sRGB-decoded reflectance 0.2158; linear 128/255.
  const std::string grey = tmp().path("grey.png");
  cv::imwrite(grey, cv::Mat(10, 12, CV_8UC1, cv::Scalar(128)));
  EXPECT_NEAR(loadReflectance(grey).at<float>(3, 4), 0.2158f, 1e-3);
  EXPECT_NEAR(loadReflectance(grey, TextureEncoding::kLinear).at<float>(3, 4), 128.0f / 255.0f, 1e-6);
  // Colour (BGR): pure green has luminance 0.7152 after decoding.
  const std::string green = tmp().path("green.png");
  cv::imwrite(green, cv::Mat(4, 4, CV_8UC3, cv::Scalar(0, 255, 0)));
  EXPECT_NEAR(loadReflectance(green).at<float>(1, 1), 0.7152f, 1e-4);
  // 16-bit white is 1.
  const std::string w16 = tmp().path("white16.png");
  cv::imwrite(w16, cv::Mat(4, 4, CV_16UC1, cv::Scalar(65535)));
  EXPECT_NEAR(loadReflectance(w16).at<float>(0, 0), 1.0f, 1e-6);
  EXPECT_NE(errorOf([] { loadReflectance("/nonexistent/tex.png"); }).find("/nonexistent/tex.png"), std::string::npos);
  // The default texture is installed and usable.
  const cv::Mat graf = loadReflectance(kDefaultTexture);
  EXPECT_EQ(graf.cols, 800);
  EXPECT_EQ(graf.rows, 640);
}

TEST(RigPlane, RejectsBadGeometry) {
  EXPECT_THROW(TexturedPlane(whiteTexture(), 0.0), std::invalid_argument);
  EXPECT_THROW(TexturedPlane(whiteTexture(), 200.0, RectMm{-60, -60, 0, 120}), std::invalid_argument);
  EXPECT_THROW(TexturedPlane(whiteTexture(), 200.0, RectMm{50, -60, 120, 120}), std::invalid_argument);  // off the sheet
  EXPECT_THROW(TexturedPlane(cv::Mat(), 200.0), std::invalid_argument);
}

// ------------------------------------------------------------ trajectory

TEST(RigTrajectory, CircularShakeSpinPeriodAndAmplitude) {
  const Trajectory c = Trajectory::circular(), s = Trajectory::shake(), sp = Trajectory::spin();
  for (double t = 0.0; t < 1.0; t += 0.0137) {
    // Periodic with 1/f (1e-9: the same sinusoid one period later).
    EXPECT_NEAR((c.at(t).translation_mm - c.at(t + 0.25).translation_mm).norm(), 0.0, 1e-9);
    EXPECT_NEAR(s.at(t).translation_mm.y(), s.at(t + 1.0 / 6.0).translation_mm.y(), 1e-9);
    EXPECT_NEAR(sp.at(t).pitch_deg, sp.at(t + 0.25).pitch_deg, 1e-9);
    // Circle of radius 20 mm in x-y; shake only along y; spin only about y.
    EXPECT_NEAR(c.at(t).translation_mm.head<2>().norm(), 20.0, 1e-9);
    EXPECT_EQ(c.at(t).translation_mm.z(), 0.0);
    EXPECT_EQ(s.at(t).translation_mm.x(), 0.0);
    EXPECT_EQ(sp.at(t).translation_mm.norm(), 0.0);
    EXPECT_EQ(sp.at(t).roll_deg, 0.0);
    EXPECT_EQ(sp.at(t).yaw_deg, 0.0);
  }
  // Peaks at a quarter period.
  EXPECT_NEAR(c.at(0.0).translation_mm.x(), 20.0, 1e-12);
  EXPECT_NEAR(c.at(1.0 / 16.0).translation_mm.y(), 20.0, 1e-9);
  EXPECT_NEAR(s.at(1.0 / 24.0).translation_mm.y(), 15.0, 1e-9);
  EXPECT_NEAR(sp.at(1.0 / 16.0).pitch_deg, 30.0, 1e-9);
  // Not periodic at half the period (catches a wrong frequency).
  EXPECT_GT((c.at(0.0).translation_mm - c.at(0.125).translation_mm).norm(), 39.0);
  // The offset moves the sheet about its centre: pitch turns it about the vertical.
  const RigidTransform moved = sp.at(1.0 / 16.0).applyTo(restPlane());
  EXPECT_NEAR((moved.t - restPlane().t).norm(), 0.0, 1e-12);
  EXPECT_NEAR(std::acos(moved.R.col(2).z()) * 180.0 / kPi, 30.0, 1e-9);
  EXPECT_NEAR(moved.R.col(1).y(), 1.0, 1e-12);  // the vertical axis stays put
}

TEST(RigTrajectory, SmoothRandomIsSeededBoundedAndSmooth) {
  RandomMotionSpec spec;
  const Trajectory a = Trajectory::smoothRandom(spec), b = Trajectory::smoothRandom(spec);
  spec.seed = 2;
  const Trajectory c = Trajectory::smoothRandom(spec);
  double diff = 0.0, peak = 0.0;
  for (double t = 0.0; t < 5.0; t += 0.01) {
    EXPECT_EQ(a.at(t).translation_mm, b.at(t).translation_mm);
    EXPECT_EQ(a.at(t).yaw_deg, b.at(t).yaw_deg);
    diff = std::max(diff, (a.at(t).translation_mm - c.at(t).translation_mm).norm());
    const PoseOffset o = a.at(t);
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(o.translation_mm[i]), spec.amplitude_mm[i] + 1e-9);
    EXPECT_LE(std::abs(o.roll_deg), spec.amplitude_deg[0] + 1e-9);
    peak = std::max(peak, o.translation_mm.norm());
    // Smooth: speed bounded by 2 pi f_max A (here 2 pi 2 Hz * 15 mm = 188 mm/s).
    const double v = (a.at(t + 1e-4).translation_mm.x() - o.translation_mm.x()) / 1e-4;
    EXPECT_LE(std::abs(v), 2 * kPi * spec.max_frequency_hz * spec.amplitude_mm.x() + 1e-6);
  }
  EXPECT_GT(diff, 1.0);  // another seed, another motion
  EXPECT_GT(peak, 3.0);  // and it does move
}

const char* kHeader = "t_s,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg\n";

TEST(RigTrajectory, CsvInterpolatesAndClamps) {
  const std::string path = tmp().file("motion.csv", std::string(kHeader) +
                                                        "0.0,0,0,0,0,0,0\n"
                                                        "0.5,10,-20,4,2,-4,6\r\n"
                                                        "\n"
                                                        "1.0, 10, 0, 0, 0, 0, 0\n");
  const Trajectory t = Trajectory::fromCsv(path);
  ASSERT_EQ(t.samples().size(), 3u);
  const PoseOffset q = t.at(0.25);  // halfway between rows 1 and 2 (exact in binary)
  EXPECT_DOUBLE_EQ(q.translation_mm.x(), 5.0);
  EXPECT_DOUBLE_EQ(q.translation_mm.y(), -10.0);
  EXPECT_DOUBLE_EQ(q.translation_mm.z(), 2.0);
  EXPECT_DOUBLE_EQ(q.roll_deg, 1.0);
  EXPECT_DOUBLE_EQ(q.pitch_deg, -2.0);
  EXPECT_DOUBLE_EQ(q.yaw_deg, 3.0);
  EXPECT_DOUBLE_EQ(t.at(0.75).translation_mm.y(), -10.0);
  EXPECT_DOUBLE_EQ(t.at(-3.0).translation_mm.x(), 0.0);   // clamped before
  EXPECT_DOUBLE_EQ(t.at(42.0).translation_mm.x(), 10.0);  // and after
}

TEST(RigTrajectory, CsvErrorsNameFileAndLine) {
  const std::string h = kHeader;
  struct Case {
    std::string name, content, expect;
  };
  const std::vector<Case> cases = {
      {"empty.csv", "", "empty.csv: the file is empty"},
      {"header.csv", "t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n", "header.csv:1: wrong header"},
      {"nodata.csv", h, "nodata.csv: no poses"},
      {"text.csv", h + "0,0,0,0,0,0,0\n0.1,abc,0,0,0,0,0\n", "text.csv:3: cell 2 'abc' is not a number"},
      {"inf.csv", h + "0,0,0,inf,0,0,0\n", "inf.csv:2: cell 4 'inf' is not finite"},
      {"nan.csv", h + "0,0,0,0,0,0,nan\n", "nan.csv:2: cell 7 'nan' is not finite"},
      {"order.csv", h + "0,0,0,0,0,0,0\n0.2,0,0,0,0,0,0\n0.2,1,0,0,0,0,0\n", "order.csv:4: time 0.2"},
      {"short.csv", h + "0,0,0,0,0,0\n", "short.csv:2: expected 7 comma-separated cells, got 6"},
      {"long.csv", h + "0,0,0,0,0,0,0,0\n", "long.csv:2: expected 7 comma-separated cells, got more"},
      {"trail.csv", h + "0,0,0,0,0,0,0x\n", "trail.csv:2: cell 7 '0x' is not a number"},
  };
  for (const Case& c : cases) {
    const std::string path = tmp().file(c.name, c.content);
    const std::string msg = errorOf([&] { Trajectory::fromCsv(path); });
    EXPECT_NE(msg.find(tmp().path(c.expect)), std::string::npos) << c.name << ": " << msg;
    EXPECT_THROW(Trajectory::fromCsv(path), TrajectoryError);
  }
  const std::string missing = tmp().path("missing.csv");
  EXPECT_NE(errorOf([&] { Trajectory::fromCsv(missing); }).find(missing + ": cannot open"), std::string::npos);
}

// -------------------------------------------------------------- renderer

TEST(RigRenderer, WhitePaperOperatingPoint) {
  // A 600 mm sheet is wider than the projector's field (384 mm at 600 mm):
  // part of it is lit, part only ambient, and beyond it is background.
  const Scene scene = makeScene(whiteTexture(), 600.0);
  Renderer r(scene, clean());
  const FrameGeometry g = scene.at(0.0);
  cv::Mat white, black, img(480, 640, CV_8UC1);
  makeWhite(white, projSize());
  makeBlack(black, projSize());
  r.render(g, black, 0, img);
  // No noise, no blur: 60 exactly on paper (8-bit rounding of 60.0; 16-bit texels add < 0.01).
  EXPECT_EQ(img.at<uint8_t>(240, 320), 60);
  r.render(g, white, 0, img);
  EXPECT_EQ(img.at<uint8_t>(240, 320), 150);
  int lit = 0, ambient = 0, other = 0;
  for (int y = 0; y < 480; y += 7)
    for (int x = 0; x < 640; x += 7) {
      const uint8_t v = img.at<uint8_t>(y, x);
      // Where does this pixel's light come from? (independent double-precision geometry)
      const Ray ray = g.camera.backProject(Vec2(x, y));
      const double s = (600.0 - ray.origin_mm.z()) / ray.direction.z();
      const auto p = g.projector.project(ray.at(s));
      const bool reached = p && g.projector.inImage(*p);
      if (reached && std::abs(p->x() - 511.5) < 511 && std::abs(p->y() - 383.5) < 383) {
        EXPECT_EQ(v, 150) << x << "," << y;
        ++lit;
      } else if (!reached) {
        EXPECT_EQ(v, 60) << x << "," << y;
        ++ambient;
      } else {
        ++other;  // within a pixel of the projector's border: either
      }
    }
  EXPECT_GT(lit, 1000);
  EXPECT_GT(ambient, 1000);
  EXPECT_LT(other, 50);

  // A small sheet: background around it.
  const Scene small(TexturedPlane(whiteTexture(), 100.0, RectMm{-30, -30, 60, 60}), restPlane(), defaultCamera(),
                    defaultProjector());
  Renderer rs(small, clean());
  rs.render(small.at(0.0), white, 0, img);
  EXPECT_EQ(img.at<uint8_t>(10, 10), 10);       // background_dn
  EXPECT_EQ(img.at<uint8_t>(240, 320), 150);    // the sheet
  rs.setGain(0.5);                              // gain scales everything
  rs.render(small.at(0.0), white, 0, img);
  EXPECT_EQ(img.at<uint8_t>(240, 320), 75);
  EXPECT_EQ(img.at<uint8_t>(10, 10), 5);
}

TEST(RigRenderer, SaturatesAt255AndBlurKeepsFlatAreas) {
  RenderSettings s = clean();
  s.gain = 2.0;  // 300 DN lit: saturates
  const Scene scene = makeScene(whiteTexture(), 300.0);
  Renderer r(scene, s);
  cv::Mat white, img;
  makeWhite(white, projSize());
  r.render(scene.at(0.0), white, 0, img);
  EXPECT_EQ(img.at<uint8_t>(240, 320), 255);
  s.gain = 1.0;
  s.blur_sigma_px = 1.5;
  Renderer rb(scene, s);
  rb.render(scene.at(0.0), white, 0, img);
  EXPECT_EQ(img.at<uint8_t>(240, 320), 150);  // normalised kernel: flat stays flat
}

TEST(RigRenderer, AgreesWithAnIndependentRayTracedReference) {
  // A coarse texture (2.5 mm texels, coarser than a camera pixel) so that the
  // renderer uses pyramid level 0, which the reference samples too.
  const cv::Mat tex = smoothTexture(80, 64, 3);
  const RigidTransform pose{rotationFromRpyDeg(10, -20, 5), Vec3(10, -5, 620)};
  const Scene scene = makeScene(tex, 200.0, defaultCamera(), pose);
  Renderer r(scene, clean());
  const FrameGeometry g = scene.at(0.0);
  cv::Mat pattern, img;
  makeFiducial(pattern, projSize(), rectQuad(400, 300, 260, 200), Polarity::kF);
  r.render(g, pattern, 0, img);
  EXPECT_EQ(r.lastTextureLevel(), 0);
  const Mat3 texel_from_mm = scene.plane().texelFromPlaneMm();
  const Vec3 n = pose.R.col(2);
  int compared = 0, off = 0;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      const Ray ray = g.camera.backProject(Vec2(x, y));
      const double s = n.dot(pose.t - ray.origin_mm) / n.dot(ray.direction);
      const Vec3 X = ray.at(s);
      const Vec3 local = pose.R.transpose() * (X - pose.t);
      double expected = 10.0;  // background
      if (std::abs(local.x()) < 100 && std::abs(local.y()) < 80) {
        const Vec2 texel = applyH(texel_from_mm, Vec2(local.x(), local.y()));
        const double rho = scene.plane().reflectanceAt(texel);
        const auto p = g.projector.project(X);
        double light = 60.0;
        if (p && g.projector.inImage(*p))
          light += 90.0 * pattern.at<uint8_t>(static_cast<int>(std::lround(p->y())), static_cast<int>(std::lround(p->x()))) / 255.0;
        expected = rho * light;
      }
      ++compared;
      // 1 DN: rounding of the 8-bit output. Pixels at the sheet's border or a
      // projected edge may flip by float-vs-double rounding of the lookup.
      if (std::abs(img.at<uint8_t>(y, x) - expected) > 1.0) ++off;
    }
  EXPECT_LT(off, compared / 500) << off << " of " << compared;  // < 0.2 %
}

TEST(RigRenderer, SimdKernelMatchesScalarReference) {
  const cv::Mat tex = smoothTexture(400, 320, 5);
  const TexturedPlane plane(tex, 200.0);
  const RigidTransform pose{rotationFromRpyDeg(5, 25, -10), Vec3(-10, 5, 580)};
  const PlaneHomographies h = planeHomographies(plane, pose, defaultCamera(), defaultProjector());
  cv::Mat pattern;
  makeFiducial(pattern, projSize(), rectQuad(380, 260, 280, 240), Polarity::kNotF);
  const TextureLevel& lvl = plane.level(1);
  Mat3 m = Mat3::Identity();
  m(0, 0) = m(1, 1) = lvl.scale;
  m(0, 2) = m(1, 2) = TextureLevel::kPad;
  const Mat3 ht = m * h.cam_to_texel, hp = h.cam_to_projector;
  std::vector<int32_t> si(5 * 704, -1);
  std::vector<float> sf(2 * 704);
  kernels::GeometryScratch scratch{si.data(), sf.data(), sf.data() + 704,
                                   {si.data() + 704, si.data() + 2 * 704, si.data() + 3 * 704, si.data() + 4 * 704}};
  for (int samples : {1, 4}) {
    int compared = 0, differ = 0;
    for (int y = 0; y < 480; y += 3) {
      kernels::GeometryRow p;
      p.tu = static_cast<float>(ht(0, 1) * y + ht(0, 2));
      p.tv = static_cast<float>(ht(1, 1) * y + ht(1, 2));
      p.tw = static_cast<float>(ht(2, 1) * y + ht(2, 2));
      p.du = static_cast<float>(ht(0, 0));
      p.dv = static_cast<float>(ht(1, 0));
      p.dw = static_cast<float>(ht(2, 0));
      for (int k = 0; k < 2; ++k) {
        const double ys = samples == 4 ? y + (k == 0 ? -0.25 : 0.25) : y;
        p.pu[k] = static_cast<float>(hp(0, 1) * ys + hp(0, 2));
        p.pv[k] = static_cast<float>(hp(1, 1) * ys + hp(1, 2));
        p.pw[k] = static_cast<float>(hp(2, 1) * ys + hp(2, 2));
      }
      p.dpu = static_cast<float>(hp(0, 0));
      p.dpv = static_cast<float>(hp(1, 0));
      p.dpw = static_cast<float>(hp(2, 0));
      p.umin = p.vmin = static_cast<float>(-0.5 * lvl.scale + TextureLevel::kPad);
      p.umax = static_cast<float>((400 - 0.5) * lvl.scale + TextureLevel::kPad);
      p.vmax = static_cast<float>((320 - 0.5) * lvl.scale + TextureLevel::kPad);
      p.quads = lvl.quads.ptr<uint64_t>(0);
      p.quad_stride = lvl.quads.cols;
      p.pat_words = reinterpret_cast<const uint32_t*>(pattern.data);
      p.pat_stride = pattern.cols;
      p.pat_w = 1024;
      p.pat_h = 768;
      p.lit = true;
      p.samples = samples;
      p.unlit = 60.0f / 65535.0f;
      p.per_level = 90.0f / (255.0f * 65535.0f);
      p.background = 10.0f;
      p.scratch = &scratch;
      std::vector<float> simd(640), ref(640);
      kernels::geometryRow(p, simd.data(), 640);
      kernels::geometryRowReference(p, ref.data(), 640);
      for (int x = 0; x < 640; ++x) {
        ++compared;
        // 1e-3 DN: float rounding of the same formula (reciprocal estimate +
        // Newton vs division, FMA contraction). A projected edge or the
        // sheet's border may still switch pixel for a coordinate within an
        // ulp of the boundary: allowed for very few pixels.
        if (std::abs(simd[static_cast<size_t>(x)] - ref[static_cast<size_t>(x)]) > 1e-3f) ++differ;
      }
    }
    EXPECT_LE(differ, compared / 2000) << "samples " << samples << ": " << differ << " of " << compared;
  }
}

// The fiducial ground truth coincides with the lit pattern in the image.
TEST(RigRenderer, TruthFiducialCornersAreWhereThePatternEdgesAre) {
  for (int samples : {1, 4}) {
    RenderSettings s = clean();
    s.projector_samples = samples;
    const RigidTransform pose{rotationFromRpyDeg(8, -12, 20), Vec3(5, 0, 600)};
    const Scene scene = makeScene(whiteTexture(), 200.0, defaultCamera(), pose);
    Renderer r(scene, s);
    const FrameGeometry g = scene.at(0.0);
    const Quad fid_proj = {Vec2(390, 270), Vec2(650, 280), Vec2(640, 500), Vec2(380, 490)};
    const auto truth = projectorToCamera(g, fid_proj);
    ASSERT_TRUE(truth);
    cv::Mat pattern, img;
    const FiducialLayout layout;
    makeFiducial(pattern, projSize(), fid_proj, Polarity::kF, layout);
    r.render(g, pattern, 0, img);
    // Quad-normalised (s, t) -> camera px through the truth corners.
    const Mat3 H = *homographyFrom4(unitSquare(), *truth);
    auto cam = [&](double si, double ti) { return applyH(H, Vec2(si, ti)); };
    // 2.5 camera px inside / outside each outer corner along the diagonal, and
    // around the interior grid corner (1/6, 1/6): cell (0,0) lit, (1,0) and
    // (0,1) unlit, (1,1) lit. 2.5 px covers the nearest-pixel rounding
    // (0.7 px) and the projector's pixel grid (0.5 projector px = 0.23 camera px).
    const double d = 2.5 / (cam(1, 0) - cam(0, 0)).norm();  // 2.5 px in s units (~0.017)
    const std::vector<std::pair<Vec2, bool>> probes = {
        {cam(d, d), true},          {cam(-d, -d), false},        {cam(1 - d, d), false},  // cell (3,0): unlit in F
        {cam(1 + d, -d), false},    {cam(1 - d, 1 - d), true},   {cam(d, 1 - d), false},
        {cam(1.0 / 6 - d, 1.0 / 6 - d), true}, {cam(1.0 / 6 + d, 1.0 / 6 - d), false},
        {cam(1.0 / 6 - d, 1.0 / 6 + d), false}, {cam(1.0 / 6 + d, 1.0 / 6 + d), true},
    };
    for (const auto& [p, lit] : probes) EXPECT_EQ(at(img, p), lit ? 150 : 60) << p.transpose() << " samples " << samples;

    // The left edge of the fiducial (s = 0) along image rows through the
    // first cell: where the row crosses the 105 DN midpoint must be the truth
    // edge. Nearest sampling: within 0.5 px (the pixel grid: a point-sampled
    // step crosses midway between two pixel centres) + 0.23 px (the
    // projector's pixel grid, 0.5 projector px); 2x2 supersampling:
    // 0.25 + 0.23 px.
    double worst = 0.0;
    for (double t = 0.02; t < 1.0 / 6 - 0.02; t += 0.01) {
      const Vec2 e = cam(0, t);
      const int y = static_cast<int>(std::lround(e.y()));
      // Truth crossing on this exact row: intersect the edge line with y.
      const Vec2 a = cam(0, 0), b = cam(0, 1.0 / 6);
      const double xe = a.x() + (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y());
      const uint8_t* row = img.ptr<uint8_t>(y);
      int x = static_cast<int>(xe) - 4;
      while (x < static_cast<int>(xe) + 4 && row[x + 1] < 105) ++x;
      // Between x (< 105) and x+1 (>= 105): linear interpolation of the crossing.
      const double xc = x + (105.0 - row[x]) / std::max(1.0, static_cast<double>(row[x + 1] - row[x]));
      worst = std::max(worst, std::abs(xc - xe));
    }
    EXPECT_LT(worst, samples == 4 ? 0.5 : 0.75) << "samples " << samples;
  }
}

TEST(RigRenderer, FiducialAtSurfaceCornersHasTruthAtSurfaceCorners) {
  const Scene scene(TexturedPlane(whiteTexture(), 200.0), restPlane(), defaultCamera(), defaultProjector(),
                    Trajectory::circular());
  for (double t : {0.0, 0.03, 0.11}) {
    const FrameGeometry g = scene.at(t);
    ASSERT_TRUE(g.surface_valid);
    // The controller's view: H_pc from the plane, fiducial corners = H_pc(surface corners).
    const Mat3 H_cp = g.homographies.cam_to_projector;
    Quad fid_proj;
    for (int i = 0; i < 4; ++i) fid_proj[i] = applyH(H_cp, g.surface_cam[i]);
    const auto truth = projectorToCamera(g, fid_proj);
    ASSERT_TRUE(truth);
    // Double round trip through two homographies: 1e-6 px.
    EXPECT_LT(cornerRms(*truth, g.surface_cam), 1e-6);
    // And the helper gives the same projector corners.
    EXPECT_LT(cornerRms(*cameraToProjector(g, g.surface_cam), fid_proj), 1e-6);
  }
}

TEST(RigRenderer, SameSeedSameImageOtherSeedOtherImage) {
  const Scene scene = buildScene(RigConfig{});
  RenderSettings s;  // defaults: noise on
  Renderer a(scene, s), b(scene, s);
  s.seed = 2;
  Renderer c(scene, s);
  const FrameGeometry g = scene.at(0.0);
  cv::Mat pattern, ia, ib, ic, ia2;
  makeFiducial(pattern, projSize(), *cameraToProjector(g, g.surface_cam), Polarity::kF);
  a.render(g, pattern, 5, ia);
  b.render(g, pattern, 5, ib);
  c.render(g, pattern, 5, ic);
  a.render(g, pattern, 6, ia2);
  EXPECT_EQ(cv::norm(ia, ib, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(ia, ic, cv::NORM_L1), 1e5);   // noise of ~2 DN on 307200 pixels
  EXPECT_GT(cv::norm(ia, ia2, cv::NORM_L1), 1e5);  // the next frame has new noise
  // A pattern that is a view into a bigger image (not continuous, odd
  // address) renders the same: the renderer copies it into aligned words.
  cv::Mat big(800, 1100, CV_8UC1, cv::Scalar(0)), view_img;
  cv::Mat view = big(cv::Rect(3, 5, 1024, 768));
  pattern.copyTo(view);
  ASSERT_FALSE(view.isContinuous());
  a.render(g, view, 5, view_img);
  EXPECT_EQ(cv::norm(ia, view_img, cv::NORM_INF), 0.0);
  // Preallocated output is reused, never reallocated.
  const uint8_t* data = ia.data;
  a.render(g, pattern, 7, ia);
  EXPECT_EQ(ia.data, data);
}

TEST(RigRenderer, NoiseHasTheModelledMeanAndVariance) {
  RenderSettings s;
  s.blur_sigma_px = 0.0;  // blur would shrink the pixel-independent noise
  const Scene scene = makeScene(whiteTexture(), 300.0);
  Renderer r(scene, s);
  cv::Mat white, img;
  makeWhite(white, projSize());
  r.render(scene.at(0.0), white, 1, img);
  const cv::Mat roi = img(cv::Rect(220, 160, 200, 160));  // all lit white paper
  cv::Scalar mean, sd;
  cv::meanStdDev(roi, mean, sd);
  const double expect_sd = std::sqrt(s.shot_noise_dn_per_electron * 150.0 + s.read_noise_dn * s.read_noise_dn);
  // 32000 samples: the mean to 0.1 DN, the sd to 5 % (+ quantisation).
  EXPECT_NEAR(mean[0], 150.0, 0.1);
  EXPECT_NEAR(sd[0], std::sqrt(expect_sd * expect_sd + 1.0 / 12.0), 0.05 * expect_sd);
}

TEST(RigRenderer, DefaultSceneUsesTheMatchingPyramidLevel) {
  // graf1 over 200 mm: 0.25 mm texels; a camera pixel at 600 mm is 0.82 mm:
  // 3.3 texels per pixel, log2 = 1.7: level 2.
  const Scene scene = buildScene(RigConfig{});
  Renderer r(scene, RenderSettings{});
  cv::Mat pattern, img;
  makeBlack(pattern, projSize());
  r.render(scene.at(0.0), pattern, 0, img);
  EXPECT_EQ(r.lastTextureLevel(), 2);
}

TEST(RigRenderer, CameraElsewhereStillRendersWithCorrectTruth) {
  // 200 mm to the left of the projector, looking at the sheet, rolled 10 deg.
  const Vec3 eye(-200, -30, 50);
  const PinholeModel cam(Intrinsics::fromSensor(640, 480, 3.5, 4.8),
                         RigidTransform{lookAtRotation(eye, Vec3(0, 0, 600), 10.0), eye}.inverse());
  const Scene scene = makeScene(whiteTexture(), 200.0, cam);
  Renderer r(scene, clean());
  const FrameGeometry g = scene.at(0.0);
  ASSERT_TRUE(g.surface_valid);
  QuadLimits lim;
  lim.image_width = 640;
  lim.image_height = 480;
  EXPECT_EQ(checkQuad(g.surface_cam, lim), QuadStatus::kOk);
  // The surface corners are the projections of the content corners.
  const Quad mm = scene.plane().contentCornersMm();
  for (int i = 0; i < 4; ++i)
    EXPECT_LT((*cam.project(Vec3(mm[i].x(), mm[i].y(), 600)) - g.surface_cam[i]).norm(), 1e-9);
  const auto fid = cameraToProjector(g, g.surface_cam);
  ASSERT_TRUE(fid);
  EXPECT_LT(cornerRms(*projectorToCamera(g, *fid), g.surface_cam), 1e-6);
  cv::Mat pattern, img;
  makeFiducial(pattern, projSize(), *fid, Polarity::kF);
  r.render(g, pattern, 0, img);
  const Mat3 H = *homographyFrom4(unitSquare(), g.surface_cam);
  EXPECT_EQ(at(img, applyH(H, Vec2(1.0 / 12, 1.0 / 12))), 150);  // centre of cell (0,0): lit
  EXPECT_EQ(at(img, applyH(H, Vec2(1.0 / 3, 1.0 / 12))), 60);    // cell (1,0): unlit
  EXPECT_EQ(at(img, applyH(H, Vec2(0.5 - 0.1, 0.5 - 0.1))), 150);  // cell (1,1): lit
  EXPECT_EQ(img.at<uint8_t>(5, 5), 10);  // far corner of the image: background
}

// The initialisation path end to end: WHITE, BLACK, ARUCO, ARUCO_INV with
// the marker over the projector rectangle that lands on the surface corners,
// through the tracking core's initialiser.
// (A texture in [0.2, 1]: the sRGB-decoded graf1 has 10 % of its content
// darker than 0.017, where WHITE - BLACK is under the initialiser's 8 DN
// contrast floor; see docs/rig.md.)
TEST(RigRenderer, InitialiserFindsTheSurfaceInRenderedInitFrames) {
  const Scene scene = makeScene(smoothTexture(800, 640, 9), 200.0);
  Renderer r(scene, RenderSettings{});
  const FrameGeometry g = scene.at(0.0);
  const auto rect = cameraToProjector(g, g.surface_cam);
  ASSERT_TRUE(rect);
  InitFrames f;
  cv::Mat pattern;
  makeWhite(pattern, projSize());
  r.render(g, pattern, 0, f.white);
  makeBlack(pattern, projSize());
  r.render(g, pattern, 1, f.black);
  ASSERT_TRUE(makeAruco(pattern, projSize(), *rect, ArucoSpec{}, false));
  r.render(g, pattern, 2, f.aruco);
  ASSERT_TRUE(makeAruco(pattern, projSize(), *rect, ArucoSpec{}, true));
  r.render(g, pattern, 3, f.aruco_inv);
  const InitResult res = initialise(f, *rect, InitConfig{});

  ASSERT_TRUE(res.ok()) << toString(res.failure);
  // A textured, noisy capture: the detector's corners within 1 px of the truth.
  EXPECT_LT(cornerRms(res.surface_corners, g.surface_cam), 1.0);
}

TEST(RigPatterns, ContentFrameLandsOnItsQuad) {
  cv::Mat content(100, 200, CV_8UC1, cv::Scalar(200)), out;
  const Quad q = rectQuad(300, 200, 400, 200);
  const auto H = contentHomography(content.size(), q);
  ASSERT_TRUE(H);
  EXPECT_LT((applyH(*H, Vec2(-0.5, -0.5)) - q[0]).norm(), 1e-9);
  makeContent(out, projSize(), content, *H);
  EXPECT_EQ(out.size(), projSize());
  EXPECT_EQ(out.at<uint8_t>(300, 500), 200);  // inside
  EXPECT_EQ(out.at<uint8_t>(100, 100), 0);    // outside
  EXPECT_EQ(std::string(toString(PatternKind::kArucoInv)), "ARUCO_INV");
}

// ---------------------------------------------------------------- config

TEST(RigConfig, DefaultsAndTheShippedFileAgree) {
  const RigConfig d = parseRigConfig(Config{});
  EXPECT_EQ(d.texture_path, kDefaultTexture);
  EXPECT_NEAR(d.camera.intrinsics().fx_px, 729.1667, 1e-3);
  const Config file = Config::load(std::string(STICKIES_SOURCE_DIR) + "/configs/rig.yaml");
  const RigConfig f = parseRigConfig(file.section("rig"));
  EXPECT_EQ(f.texture_path, d.texture_path);
  EXPECT_NEAR(f.camera.intrinsics().fx_px, d.camera.intrinsics().fx_px, 1e-9);
  EXPECT_NEAR(f.projector.intrinsics().fx_px, d.projector.intrinsics().fx_px, 1e-9);
  EXPECT_LT((f.camera.centreWorld() - d.camera.centreWorld()).norm(), 1e-9);
  EXPECT_LT((f.camera.worldToDevice().R - d.camera.worldToDevice().R).norm(), 1e-12);
  EXPECT_EQ(f.plane_width_mm, d.plane_width_mm);
  EXPECT_EQ(f.content.width_mm, d.content.width_mm);
  EXPECT_EQ(f.render.ambient_dn, d.render.ambient_dn);
  EXPECT_EQ(f.render.projector_dn, d.render.projector_dn);
  EXPECT_EQ(f.render.blur_sigma_px, d.render.blur_sigma_px);
  EXPECT_EQ(f.render.shot_noise_dn_per_electron, d.render.shot_noise_dn_per_electron);
  EXPECT_EQ(f.render.projector_samples, d.render.projector_samples);
  EXPECT_EQ(f.plane_motion.kind(), Trajectory::Kind::kStatic);
}

TEST(RigConfig, ParsesEveryMotionAndDevice) {
  const Config c = Config::parse(R"(
rig:
  camera:
    fx_px: 800
    cx_px: 300
    position_mm: [-200, 0, 0]
    rotation_deg: [0, 15, 0]
    motion: {type: shake, frequency_hz: 3, amplitude_mm: 5}
  projector: {focal_mm: 16, pixel_um: 10.8}
  plane:
    width_mm: 250
    content_rect_mm: [-50, -40, 100, 80]
    motion: {type: random, seed: 4, amplitude_deg: [1, 2, 3]}
  render: {noise: false, projector_samples: 4, gain: 1.5}
)", "inline.yaml");
  const RigConfig r = parseRigConfig(c.section("rig"));
  EXPECT_EQ(r.camera.intrinsics().fx_px, 800);
  EXPECT_EQ(r.camera.intrinsics().fy_px, 800);
  EXPECT_EQ(r.camera.intrinsics().cx_px, 300);
  EXPECT_NEAR(r.camera.centreWorld().x(), -200, 1e-12);
  EXPECT_NEAR(r.projector.intrinsics().fx_px, 16.0 / 0.0108, 1e-9);
  EXPECT_EQ(r.camera_motion.kind(), Trajectory::Kind::kShake);
  EXPECT_NEAR(r.camera_motion.at(1.0 / 12).translation_mm.y(), 5.0, 1e-9);
  EXPECT_EQ(r.plane_motion.kind(), Trajectory::Kind::kRandom);
  EXPECT_EQ(r.plane_width_mm, 250);
  EXPECT_EQ(r.content.height_mm, 80);
  EXPECT_FALSE(r.render.noise);
  EXPECT_EQ(r.render.projector_samples, 4);
  EXPECT_EQ(r.render.gain, 1.5);
  // A moving camera moves the image of a static sheet.
  const Scene scene = buildScene(r);
  EXPECT_GT(cornerRms(scene.at(0.0).surface_cam, scene.at(1.0 / 12).surface_cam), 3.0);

  const std::string csv = tmp().file("cfg_motion.csv", std::string(kHeader) + "0,0,0,0,0,0,0\n1,10,0,0,0,0,0\n");
  const RigConfig rc = parseRigConfig(Config::parse("plane:\n  motion: {type: csv, path: " + csv + "}\n", "x.yaml"));
  EXPECT_DOUBLE_EQ(rc.plane_motion.at(0.5).translation_mm.x(), 5.0);
}

TEST(RigConfig, BadValuesNameTheKey) {
  struct Case {
    std::string yaml, expect;
  };
  const std::vector<Case> cases = {
      {"camera: {width_px: 0}", "rig.yaml: camera.width_px: must be in [1, 16384]"},
      {"camera: {width_px: abc}", "rig.yaml: camera.width_px: expected an integer"},
      {"camera: {focal_mm: -1}", "rig.yaml: camera.focal_mm: must be > 0"},
      {"camera: {fx_px: 700, focal_mm: 3}", "rig.yaml: camera.fx_px: give either"},
      {"camera: {look_at_mm: [1, 2]}", "rig.yaml: camera.look_at_mm: expected a list of 3"},
      {"camera: {position_mm: [0, 0, 600], look_at_mm: [0, 0, 600]}", "rig.yaml: camera.look_at_mm: look-at: eye and target"},
      {"camera: {rotation_deg: [0, 0, 0], look_at_mm: [0, 0, 600]}", "rig.yaml: camera.rotation_deg: give either"},
      {"camera: {lens: 3}", "rig.yaml: camera.lens: unknown key"},
      {"projector: {motion: {type: static}}", "rig.yaml: projector.motion: unknown key"},
      {"projector: {focal_mm: 16}", "rig.yaml: projector.pixel_um: missing"},
      {"plane: {width_mm: 0}", "rig.yaml: plane.width_mm: must be > 0"},
      {"plane: {texture_encoding: gamma}", "rig.yaml: plane.texture_encoding: expected srgb or linear"},
      {"plane: {content_rect_mm: [0, 0, 10]}", "rig.yaml: plane.content_rect_mm: expected [x_mm"},
      {"plane: {motion: {type: wobble}}", "rig.yaml: plane.motion.type: unknown motion 'wobble'"},
      {"plane: {motion: {type: circular, amplitude_mm: 3}}", "rig.yaml: plane.motion.amplitude_mm: unknown key"},
      {"plane: {motion: {type: spin, amplitude_deg: 95}}", "rig.yaml: plane.motion.amplitude_deg: must be < 90"},
      {"plane: {motion: {type: shake, frequency_hz: -6}}", "rig.yaml: plane.motion.frequency_hz: must be >= 0"},
      {"plane: {motion: {type: random, components: 0}}", "rig.yaml: plane.motion.components: must be in [1, 64]"},
      {"plane: {motion: {type: csv, path: /nonexistent/m.csv}}", "rig.yaml: plane.motion.path: /nonexistent/m.csv: cannot open"},
      {"render: {blur_sigma_px: -1}", "rig.yaml: render.blur_sigma_px: must be >= 0"},
      {"render: {gain: 0}", "rig.yaml: render.gain: must be > 0"},
      {"render: {projector_samples: 3}", "rig.yaml: render.projector_samples: must be 1 or 4"},
      {"render: {noise: maybe}", "rig.yaml: render.noise: expected true or false"},
      {"render: {nosie: false}", "rig.yaml: render.nosie: unknown key"},
      {"render: {seed: -3}", "rig.yaml: render.seed: must be >= 0"},
  };
  for (const Case& c : cases) {
    const std::string msg = errorOf([&] { parseRigConfig(Config::parse(c.yaml, "rig.yaml")); });
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.yaml << " -> " << msg;
    EXPECT_THROW(parseRigConfig(Config::parse(c.yaml, "rig.yaml")), ConfigError) << c.yaml;
  }
  // Errors only buildScene can see (the texture's size decides the sheet's height).
  const RigConfig missing = parseRigConfig(Config::parse("plane: {texture: /nonexistent/t.png}", "rig.yaml"));
  EXPECT_NE(errorOf([&] { buildScene(missing); }).find("rig.yaml: plane.texture: /nonexistent/t.png: cannot read"),
            std::string::npos);
  EXPECT_THROW(buildScene(missing), ConfigError);
  // graf1 at 200 mm is 160 mm tall: a 170 mm content height does not fit.
  const RigConfig tall = parseRigConfig(Config::parse("plane: {content_rect_mm: [-60, -85, 120, 170]}", "rig.yaml"));
  EXPECT_NE(errorOf([&] { buildScene(tall); }).find("rig.yaml: plane.content_rect_mm: the content rectangle must lie"),
            std::string::npos);
  // A CSV error names the key, the file and the line.
  const std::string bad = tmp().file("bad_cfg.csv", std::string(kHeader) + "0,0,0,0,0,0,0\n0,1,0,0,0,0,0\n");
  EXPECT_NE(errorOf([&] { parseRigConfig(Config::parse("plane: {motion: {type: csv, path: " + bad + "}}", "rig.yaml")); })
                .find("rig.yaml: plane.motion.path: " + bad + ":3:"),
            std::string::npos);
}

// Bug (found by tests/fuzz, fuzz.content_image): an image whose header
// promises more than OpenCV's 2^30 pixels made imread throw cv::Exception,
// which is not a std::runtime_error and names no file: the service died
// with "Assertion failed: pixels <= CV_IO_MAX_IMAGE_PIXELS".
TEST(Content, HugeImageHeaderIsAnErrorNamingTheFile) {
  TempDir dir;
  const std::string path = dir.file("huge.pgm", "P5\n99999 99999\n255\n");
  for (int which = 0; which < 2; ++which) {
    try {
      if (which == 0) rig::loadContent(path, cv::Size(64, 48));
      else rig::loadReflectance(path);
      ADD_FAILURE() << "no error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

// Bug (found by scripts/fuzz, libFuzzer content_image): 128 bytes, then
// "DICM" made OpenCV pass the file to libgdcm, whose reader failed the
// assertion `is.good()` and aborted the process (projector or rig_sim).
TEST(Content, MalformedDicomIsAnErrorNotAnAbort) {
  TempDir dir;
  std::string bytes = "P5";
  bytes.resize(124, '\0');
  bytes += "T\n3cDICM";
  const std::string path = dir.file("bad.dcm", bytes);
  EXPECT_TRUE(rig::isDicomFile(path));
  for (int which = 0; which < 2; ++which) {
    try {
      if (which == 0) rig::loadContent(path, cv::Size(64, 48));
      else rig::loadReflectance(path);
      ADD_FAILURE() << "no error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
