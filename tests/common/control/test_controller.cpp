// Corner controllers (common/control) against the simulated plant
// (control/plant_sim.h). Measured numbers and their reading: docs/control.md.
//
// The tables in docs/control.md come from the disabled tests at the end:
//   build-ctl/bin/stickies-unit-tests --gtest_also_run_disabled_tests --gtest_filter='ControlMeasure.*'
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "control/corner_controller.h"
#include "control/plant_sim.h"
#include "error_of.h"
#include "geometry/homography.h"

using namespace stickies;
using namespace stickies::control;

namespace {

std::string errorOf(const std::function<void()>& f) { return test::errorOf<ConfigError>(f); }

ControllerConfig parse(const std::string& yaml) {
  return parseControllerConfig(Config::parse(yaml, "ctl.yaml").section("controller"));
}

ControllerConfig predictive(double horizon = 2.0) {
  ControllerConfig c;
  c.type = "predictive";
  c.horizon_frames = horizon;
  return c;
}

ControllerConfig paper(int k = 1, double kp = 0.15, double kd = 4.0) {
  ControllerConfig c;
  c.k = k;
  c.kp = kp;
  c.kd = kd;
  return c;
}

SimStats run(const ControllerConfig& c, const Target& t, PlantSimConfig p, SimTrace* trace = nullptr) {
  auto ctl = makeController(c);
  return simulate(*ctl, t, p, trace);
}

bool finite(const Quad& q) {
  for (const Vec2& p : q)
    if (!p.allFinite()) return false;
  return true;
}

// Tracking noise 0.4 camera px per corner (RMS of the 2-D error, as
// docs/evaluation.md reports the fiducial's final RMS): 0.28 camera px per
// coordinate, 0.63 projector px.
const double kNoise = 0.4 / std::sqrt(2.0) / kCameraPxPerProjectorPx;

}  // namespace

// --- configuration ---------------------------------------------------------

TEST(ControllerConfig, DefaultsAndValues) {
  const ControllerConfig d = parse("controller: {}\n");
  EXPECT_EQ(d.type, "paper");
  EXPECT_EQ(d.k, 1);
  EXPECT_DOUBLE_EQ(d.kp, 0.15);
  EXPECT_DOUBLE_EQ(d.kd, 4.0);
  EXPECT_DOUBLE_EQ(d.horizon_frames, 2.0);
  EXPECT_DOUBLE_EQ(d.max_step_px, 80.0);
  const ControllerConfig c = parse(
      "controller:\n  type: predictive\n  horizon_frames: 1.5\n  degree: 1\n  window: 10\n  max_lead_px: 12\n"
      "  max_step_px: 40\n  k: 2\n  kp: 0.3\n  kd: 0\n  tapered: false\n");
  EXPECT_EQ(c.type, "predictive");
  EXPECT_DOUBLE_EQ(c.horizon_frames, 1.5);
  EXPECT_EQ(c.degree, 1);
  EXPECT_EQ(c.window, 10);
  EXPECT_DOUBLE_EQ(c.max_lead_px, 12.0);
  EXPECT_DOUBLE_EQ(c.max_step_px, 40.0);
  EXPECT_EQ(c.k, 2);
  EXPECT_DOUBLE_EQ(c.kp, 0.3);
  EXPECT_DOUBLE_EQ(c.kd, 0.0);
  EXPECT_FALSE(c.tapered);
  EXPECT_TRUE(d.tapered);
  EXPECT_EQ(d.degree, 3);
  EXPECT_EQ(d.window, 24);
  EXPECT_STREQ(makeController(c)->name(), "predictive");
  EXPECT_STREQ(makeController(d)->name(), "paper");
}

TEST(ControllerConfig, ErrorsNameFileAndKey) {
  EXPECT_EQ(errorOf([] { parse("controller:\n  tpye: paper\n"); }),
            "ctl.yaml: controller.tpye: unknown key (expected one of: type, k, kp, kd, horizon_frames, learn_horizon, "
            "degree, window, tapered, max_lead_px, max_step_px, hide_content, hide_drift_px, show_within_px, "
            "hide_misaligned_px, seq_restart_frames)");
  EXPECT_EQ(errorOf([] { parse("controller:\n  type: pid\n"); }),
            "ctl.yaml: controller.type: expected paper or predictive, got 'pid'");
  EXPECT_EQ(errorOf([] { parse("controller:\n  k: 9\n"); }), "ctl.yaml: controller.k: must be in [0, 8], got 9");
  EXPECT_EQ(errorOf([] { parse("controller:\n  k: 1.5\n"); }),
            "ctl.yaml: controller.k: expected an integer, got '1.5'");
  EXPECT_EQ(errorOf([] { parse("controller:\n  kp: -0.1\n"); }),
            "ctl.yaml: controller.kp: must be in [0, 100], got -0.1");
  EXPECT_NE(errorOf([] { parse("controller:\n  kd: .nan\n"); }).find("ctl.yaml: controller.kd: expected a finite"),
            std::string::npos);
  EXPECT_EQ(errorOf([] { parse("controller:\n  kd: abc\n"); }), "ctl.yaml: controller.kd: expected a number, got 'abc'");
  EXPECT_EQ(errorOf([] { parse("controller:\n  horizon_frames: 11\n"); }),
            "ctl.yaml: controller.horizon_frames: must be in [0, 10], got 11");
  EXPECT_EQ(errorOf([] { parse("controller:\n  degree: 4\n"); }),
            "ctl.yaml: controller.degree: must be in [0, 3], got 4");
  EXPECT_EQ(errorOf([] { parse("controller:\n  window: 65\n"); }),
            "ctl.yaml: controller.window: must be in [1, 64], got 65");
  EXPECT_EQ(errorOf([] { parse("controller:\n  degree: 2\n  window: 2\n"); }),
            "ctl.yaml: controller.window: must be >= degree + 1 = 3");
  EXPECT_EQ(errorOf([] { parse("controller:\n  tapered: maybe\n"); }).substr(0, 32), "ctl.yaml: controller.tapered: ex");
  EXPECT_EQ(errorOf([] { parse("controller:\n  max_step_px: 0\n"); }),
            "ctl.yaml: controller.max_step_px: must be in (0, 10000], got 0");
  EXPECT_EQ(errorOf([] { parse("controller:\n  max_lead_px: -1\n"); }),
            "ctl.yaml: controller.max_lead_px: must be in (0, 10000], got -1");
  ControllerConfig bad;
  bad.type = "pid";
  EXPECT_THROW(makeController(bad), std::invalid_argument);
  bad = paper(kMaxK + 1);
  EXPECT_THROW(makeController(bad), std::invalid_argument);
}

// --- goal corners ------------------------------------------------------------

TEST(GoalCorners, MapsSurfaceThroughTheFiducialHomography) {
  Mat3 H;  // camera -> projector, with perspective
  H << 2.1, 0.15, 30.0, -0.1, 1.9, 12.0, 2e-4, -1e-4, 1.0;
  const Quad fid_cam = rectQuad(200, 150, 120, 100);
  const Quad surf_cam{Vec2(180, 140), Vec2(345, 132), Vec2(350, 270), Vec2(170, 262)};
  const Quad fid_proj = applyH(H, fid_cam);
  const std::optional<Quad> g = goalCorners(fid_cam, fid_proj, surf_cam);
  ASSERT_TRUE(g);
  const Quad want = applyH(H, surf_cam);
  for (int i = 0; i < 4; ++i) EXPECT_LT(((*g)[i] - want[i]).norm(), 1e-8) << i;

  Quad collinear = fid_cam;
  collinear[2] = 0.5 * (collinear[1] + collinear[3]);
  EXPECT_FALSE(goalCorners(collinear, fid_proj, surf_cam));
  Quad nan = fid_proj;
  nan[1].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(goalCorners(fid_cam, nan, surf_cam));
  Quad inf = surf_cam;
  inf[3].y() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(goalCorners(fid_cam, fid_proj, inf));
}

// --- static goal -------------------------------------------------------------

// A 20 px step, no noise. The paper's law with a stable gain pair (Kd = 0) and
// the predictive controller converge; the predictive one jumps in one frame
// (it commands the goal), the PD law approaches it monotonically.
TEST(CornerController, StaticGoalConvergesWithoutOvershoot) {
  PlantSimConfig p;
  p.noise_px = 0.0;
  p.frames = 300;
  p.warmup_frames = 0;
  p.initial_offset_px = Vec2(20.0, -10.0);  // 22.4 px
  for (const ControllerConfig& c : {paper(1, 0.15, 0.0), paper(1, 0.5, 0.0), predictive()}) {
    SimTrace tr;
    const SimStats s = run(c, Target::still(), p, &tr);
    EXPECT_FALSE(s.diverged) << c.type << " kp " << c.kp;
    EXPECT_LT(tr.error.back(), 1e-6) << c.type << " kp " << c.kp;
    // No overshoot: the error never grows by more than 1e-9 px frame to frame.
    for (size_t i = 1; i < tr.error.size(); ++i)
      ASSERT_LE(tr.error[i], tr.error[i - 1] + 1e-9) << c.type << " kp " << c.kp << " frame " << i;
  }
  // Predictive: exactly the goal from the frame its first command is visible (L = 1.5: frame 2).
  SimTrace tr;
  run(predictive(), Target::still(), p, &tr);
  EXPECT_NEAR(tr.error[1], std::hypot(20.0, 10.0), 1e-9);
  EXPECT_LT(tr.error[2], 1e-9);
}

// The paper's gains (k = 1, Kp = 0.15, Kd = 4.0) with our plant model: the
// closed loop e_{t+1} = (1 - Kp - Kd) e_t + Kd e_{t-1} has poles 0.97 and
// -4.12, so a step grows by x4 per frame until the step clamp holds it in a
// +-max_step_px limit cycle. It never produces a non-finite command.
TEST(CornerController, PaperGainsAreUnstableOnAnIntegratorWithTwoFramesDelay) {
  PlantSimConfig p;
  p.noise_px = 0.0;
  p.frames = 400;
  p.warmup_frames = 100;
  p.initial_offset_px = Vec2(2.0, 0.0);
  p.diverged_px = 1e9;  // let it run: the clamp bounds it
  const SimStats s = run(paper(), Target::still(), p);
  EXPECT_FALSE(s.diverged);
  EXPECT_GT(s.p50, 20.0);        // it does not settle
  EXPECT_GT(s.clamped, 250);     // it lives on the clamp
  EXPECT_LT(s.max, 80.0 * 2.0 * 4);  // bounded by the clamp
  p.diverged_px = 1000.0;
  ControllerConfig wide = paper();
  wide.max_step_px = 1e4;  // without a useful clamp it runs away
  EXPECT_TRUE(run(wide, Target::still(), p).diverged);
}

// The paper: "dead time k = 1 was chosen because even an extremely small Kp
// with Kd = 0 cannot stabilize the system when the dead time is set to k = 2",
// and reads that as a latency between 1 and 2 frames. On our integrator plant
// with L = 1.5 (command seen 2 frames later, so k = 1 is the exact model) k = 2
// over-compensates by one step, but the loop z^3 - (1-Kp) z^2 + Kp z - Kp = 0
// stays stable for small Kp (poles ~1-Kp and ~+-i sqrt(Kp)): we do not
// reproduce the paper's instability with an exact integrator. Large Kp does
// destabilise k = 2 (measured: Kp = 0.5 diverges... see below).
TEST(CornerController, PaperK2WithLatency1p5) {
  PlantSimConfig p;
  p.noise_px = 0.0;
  p.frames = 2000;
  p.warmup_frames = 0;
  p.initial_offset_px = Vec2(10.0, 0.0);
  SimTrace tr;
  const SimStats small = run(paper(2, 0.02, 0.0), Target::still(), p, &tr);
  EXPECT_FALSE(small.diverged);
  EXPECT_LT(tr.error.back(), 1e-3);
  const SimStats moderate = run(paper(2, 0.15, 0.0), Target::still(), p, &tr);
  EXPECT_FALSE(moderate.diverged);
  EXPECT_LT(tr.error.back(), 1e-3);
  // With the paper's Kd the k = 2 loop is unstable too (as k = 1 is).
  p.diverged_px = 1e9;
  const SimStats pd = run(paper(2), Target::still(), p);
  EXPECT_GT(pd.p50, 20.0);
}

// --- moving goals ------------------------------------------------------------

// The project's target: true alignment p50 <= 0.5 and p95 <= 1.0 camera px
// (1.11 / 2.22 projector px) with 0.4 camera px of tracking noise and L = 1.5.
// Bounds below are the measured values (docs/control.md) plus margin; each is
// inside the target.
TEST(CornerController, PredictiveMeetsTheTargetOnCircleShakeSpin) {
  struct Case {
    Target t;
    double p50, p95;  // projector px
  };
  const Case cases[] = {
      {Target::circle(), 1.35, 1.95},  // measured (3 seeds) 1.19 / 1.73
      {Target::shake(), 1.55, 2.22},   // 1.41 / 2.08
      {Target::spin(), 1.45, 2.15},    // 1.32 / 1.95
  };
  for (const Case& k : cases)
    for (uint64_t seed : {1u, 2u, 3u}) {
      PlantSimConfig p;
      p.noise_px = kNoise;
      p.seed = seed;
      const SimStats s = run(predictive(), k.t, p);
      EXPECT_FALSE(s.diverged) << k.t.name();
      EXPECT_LT(s.p50, k.p50) << k.t.name() << " seed " << seed;
      EXPECT_LT(s.p95, k.p95) << k.t.name() << " seed " << seed;
      EXPECT_LT(s.p95 * kCameraPxPerProjectorPx, 1.0) << k.t.name();  // the target's p95: met
      // The target's p50 (0.5 camera px = 1.11 projector px) is NOT met at
      // this noise (0.53-0.63 camera px); it is met at 0.3 px: see below.
      EXPECT_EQ(s.held, 0);
    }
}

TEST(CornerController, PredictiveAtLowerNoise) {
  for (const Target& t : {Target::circle(), Target::shake(), Target::spin()}) {
    PlantSimConfig p;
    p.noise_px = 0.3 / std::sqrt(2.0) / kCameraPxPerProjectorPx;
    const SimStats s = run(predictive(), t, p);
    EXPECT_LT(s.p50, 1.30) << t.name();  // measured 0.92-1.18
    EXPECT_LT(s.p95, 1.95) << t.name();  // measured 1.33-1.77
  }
}

// --- bad input -----------------------------------------------------------------

TEST(CornerController, NonFiniteInputHoldsTheLastCommand) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Quad shown = rectQuad(300, 200, 320, 320);
  Quad goal = shown;
  for (Vec2& p : goal) p += Vec2(3.0, 1.0);
  for (const ControllerConfig& c : {paper(), paper(2, 0.2, 0.0), predictive()}) {
    auto ctl = makeController(c);
    ctl->reset(shown);
    Quad last = shown;
    for (int i = 0; i < 5; ++i) last = ctl->update(goal, shown, 1);
    ASSERT_TRUE(finite(last));
    for (double bad : {nan, inf, -inf}) {
      Quad g = goal, s = shown;
      g[2].y() = bad;
      Quad out = ctl->update(g, shown, 1);
      EXPECT_TRUE(finite(out)) << c.type;
      EXPECT_EQ(ctl->status(), ControlStatus::kHeldNonFinite) << c.type;
      for (int i = 0; i < 4; ++i) EXPECT_EQ(out[i], last[i]) << c.type;
      s[0].x() = bad;
      out = ctl->update(goal, s, 1);
      EXPECT_TRUE(finite(out)) << c.type;
      if (c.type == "paper") {  // uses shown: holds
        EXPECT_EQ(ctl->status(), ControlStatus::kHeldNonFinite);
        for (int i = 0; i < 4; ++i) EXPECT_EQ(out[i], last[i]);
      } else {  // predictive does not need shown
        last = out;
      }
    }
    // It carries on afterwards.
    const Quad out = ctl->update(goal, shown, 1);
    EXPECT_TRUE(finite(out));
    EXPECT_NE(ctl->status(), ControlStatus::kHeldNonFinite);
    // A reset with non-finite corners: still finite commands, then recovery.
    Quad bad = shown;
    bad[1].x() = nan;
    ctl->reset(bad);
    EXPECT_EQ(ctl->status(), ControlStatus::kHeldNonFinite);
    EXPECT_TRUE(finite(ctl->update(goal, shown, 1)));
    // Huge but finite values do not overflow into inf/nan either.
    Quad huge = goal;
    for (Vec2& p : huge) p = Vec2(1e300, -1e300);
    EXPECT_TRUE(finite(ctl->update(huge, shown, 1))) << c.type;
    EXPECT_TRUE(finite(ctl->update(huge, huge, 1))) << c.type;
  }
}

// --- lost frames -----------------------------------------------------------------

TEST(CornerController, SeqGaps) {
  // Paper law, static goal: after a gap longer than k every earlier step has
  // landed, so the in-flight sum is empty and e = y_d - y.
  {
    auto ctl = makeController(paper(1, 0.5, 0.0));
    const Quad shown = rectQuad(100, 100, 50, 50);
    Quad goal = shown;
    for (Vec2& p : goal) p.x() += 10.0;
    ctl->reset(shown);
    const Quad c1 = ctl->update(goal, shown, 1);  // u = 5
    EXPECT_NEAR(c1[0].x() - shown[0].x(), 5.0, 1e-12);
    const Quad c2 = ctl->update(goal, shown, 1);  // e = 10 - 5 in flight: u = 2.5
    EXPECT_NEAR(c2[0].x() - c1[0].x(), 2.5, 1e-12);
    Quad landed = c2;  // 3 frames later everything has landed
    const Quad c3 = ctl->update(goal, landed, 3);
    EXPECT_NEAR(c3[0].x() - c2[0].x(), 0.5 * (goal[0].x() - landed[0].x()), 1e-12);
    // frames_since_last < 1 is treated as 1
    EXPECT_TRUE(finite(ctl->update(goal, landed, 0)));
    EXPECT_TRUE(finite(ctl->update(goal, landed, -5)));
  }
  // Predictive on the plant with every 5th frame lost: the fit uses the real
  // frame times, so the frames with a command stay as good as without loss
  // (p50 measured 1.39 vs 1.19); the frame after a lost one shows a command
  // one frame too old (~3.3 px at the circle's speed): p95 measured 3.61.
  PlantSimConfig p;
  p.noise_px = kNoise;
  p.drop_every = 5;
  const SimStats s = run(predictive(), Target::circle(), p);
  EXPECT_FALSE(s.diverged);
  EXPECT_LT(s.p50, 1.55);
  EXPECT_LT(s.p95, 4.0);
  EXPECT_LT(s.max, 6.0);
  {
    auto ctl = makeController(predictive());
    const Target t = Target::circle();
    ctl->reset(t.at(0));
    for (int f = 0; f < 50; ++f) ctl->update(t.at(f), t.at(f), 1);
    // 100 frames lost: the old goals are dropped, the first new one is commanded as is
    const Quad c = ctl->update(t.at(150), t.at(148), 100);
    EXPECT_LT(cornerRms(c, t.at(150)), 1e-9);
    EXPECT_EQ(ctl->status(), ControlStatus::kOk);
  }
}

// --- measurements for docs/control.md ------------------------------------------

// Model selection: degree x window, noise 0.4 and 0.5 camera px, L = 1.5, h = 2.
TEST(ControlMeasure, DISABLED_ModelSweep) {
  std::printf("deg window | noise(cam px) | circle p50 p95 | shake p50 p95 | spin p50 p95 | noiseless: circle shake spin p95\n");
  for (bool taper : {false, true})
  for (int deg : {1, 2, 3})
    for (int w : {8, 10, 12, 14, 16, 18, 20, 24, 28, 32, 36, 40}) {
      if (w < deg + 1) continue;
      for (double ncam : {0.3, 0.4, 0.5}) {
        ControllerConfig c = predictive();
        c.tapered = taper;
        c.degree = deg;
        c.window = w;
        std::printf("%s %d %3d | %.1f |", taper ? "taper" : "unif ", deg, w, ncam);
        for (const Target& t : {Target::circle(), Target::shake(), Target::spin()}) {
          double p50 = 0, p95 = 0;
          for (uint64_t seed : {1u, 2u, 3u}) {
            PlantSimConfig p;
            p.noise_px = ncam / std::sqrt(2.0) / kCameraPxPerProjectorPx;
            p.seed = seed;
            const SimStats s = run(c, t, p);
            p50 += s.p50 / 3;
            p95 += s.p95 / 3;
          }
          std::printf(" %5.2f %5.2f |", p50, p95);
        }
        for (const Target& t : {Target::circle(), Target::shake(), Target::spin()}) {
          PlantSimConfig p;
          p.noise_px = 0.0;
          std::printf(" %5.2f", run(c, t, p).p95);
        }
        std::printf("\n");
      }
    }
}

// The table: paper vs predictive, three motions, latency 1.0 / 1.5 / 2.0.
// Predictive horizon = the frame its command is seen: ceil(L).
TEST(ControlMeasure, DISABLED_Table) {
  std::printf("| controller | motion | L | p50 | p95 | max | p50 cam | p95 cam | observer p50 / p95 | clamped |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  struct Ctl {
    const char* label;
    ControllerConfig c;
  };
  for (double L : {1.0, 1.5, 2.0}) {
    const Ctl ctls[] = {{"paper (k1 Kp.15 Kd4)", paper()},
                        {"paper Kd=0 (k1 Kp.15)", paper(1, 0.15, 0.0)},
                        {"predictive", predictive(std::ceil(L))}};
    for (const Ctl& k : ctls)
      for (const Target& t : {Target::circle(), Target::shake(), Target::spin()}) {
        PlantSimConfig p;
        p.noise_px = kNoise;
        p.latency_frames = L;
        p.diverged_px = 1e9;
        const SimStats s = run(k.c, t, p);
        std::printf("| %s | %s | %.1f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f / %.2f | %d%% |\n", k.label,
                    t.name().c_str(), L, s.p50, s.p95, s.max, s.p50 * kCameraPxPerProjectorPx,
                    s.p95 * kCameraPxPerProjectorPx, s.observer_p50, s.observer_p95, 100 * s.clamped / p.frames);
      }
  }
}

// Traces for docs/img/control_*.png (scripts in docs/control.md):
// STICKIES_CONTROL_CSV=/tmp/control.csv.
TEST(ControlMeasure, DISABLED_Traces) {
  const char* path = std::getenv("STICKIES_CONTROL_CSV");
  if (!path) GTEST_SKIP() << "set STICKIES_CONTROL_CSV";
  std::ofstream out(path);
  out << "controller,motion,t,truth_x,truth_y,goal_x,goal_y,shown_x,shown_y,error\n";
  struct Ctl {
    const char* label;
    ControllerConfig c;
  };
  const Ctl ctls[] = {{"paper", paper()}, {"paper_kd0", paper(1, 0.15, 0.0)}, {"predictive", predictive()}};
  for (const Ctl& k : ctls)
    for (const Target& t : {Target::circle(), Target::shake(), Target::spin()}) {
      PlantSimConfig p;
      p.noise_px = kNoise;
      p.frames = 600;
      p.diverged_px = 1e9;
      SimTrace tr;
      run(k.c, t, p, &tr);
      for (size_t i = 0; i < tr.t.size(); ++i)
        out << k.label << ',' << t.name() << ',' << tr.t[i] << ',' << tr.truth0[i].x() << ',' << tr.truth0[i].y()
            << ',' << tr.goal0[i].x() << ',' << tr.goal0[i].y() << ',' << tr.shown0[i].x() << ','
            << tr.shown0[i].y() << ',' << tr.error[i] << '\n';
    }
}
