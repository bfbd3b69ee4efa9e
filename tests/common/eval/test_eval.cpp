// A small, honest version of the paper's evaluation: one procedural texture
// (not a stand-in), few trials. Asserts the paper's point (proposed beats
// baseline under fiducial interference) and determinism.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include <opencv2/imgcodecs.hpp>

#include "eval/protocol.h"
#include "eval/report.h"
#include "tracking/esm.h"
#include "synthetic.h"

using namespace stickies;

namespace {
std::string writeTexture(uint64_t seed) {
  const cv::Mat tex = stickies::testing::proceduralTexture(512, seed);
  cv::Mat out;
  tex.convertTo(out, CV_8UC1, 255.0);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("stickies_eval_tex_" + std::to_string(seed) + ".png")).string();
  cv::imwrite(path, out);
  return path;
}

eval::Protocol smallProtocol(const std::string& tex) {
  eval::Protocol p;
  p.textures = {{"procedural", tex}};
  p.sigma_f = {2};
  p.sigma_s = {2};
  p.trials = 24;
  p.captures = 8;
  p.threads = 2;
  return p;
}

const eval::ResultRow* find(const std::vector<eval::ResultRow>& rows, eval::Method m, const std::string& pol) {
  for (const auto& r : rows)
    if (r.method == m && r.polarity == pol) return &r;
  return nullptr;
}
}  // namespace

TEST(Eval, ProposedBeatsBaselineUnderInterference) {
  const eval::Protocol p = smallProtocol(writeTexture(21));
  const auto rows = eval::run(p, rig::RigConfig{});
  ASSERT_EQ(rows.size(), 2u * (1 + 2));  // methods x (no-interference + F + ~F)
  for (const char* pol : {"F", "~F"}) {
    const auto* base = find(rows, eval::Method::kBaseline, pol);
    const auto* prop = find(rows, eval::Method::kProposed, pol);
    ASSERT_TRUE(base && prop);
    std::printf("%s: surface converged baseline %.2f proposed %.2f; fiducial proposed %.2f (median %.2f px)\n", pol,
                base->surface.converged, prop->surface.converged, prop->fiducial->converged,
                prop->fiducial->final_rms_median);
    EXPECT_GE(prop->surface.converged, 0.9);
    EXPECT_GE(prop->surface.converged, base->surface.converged + 0.2);
    EXPECT_GE(prop->fiducial->converged, 0.8);
    ASSERT_EQ(prop->surface.rms_by_iteration.size(), 16u);
    EXPECT_LT(prop->surface.rms_by_iteration.back(), prop->surface.rms_by_iteration.front());
  }
  // Without interference both methods track (the paper's first figures).
  const auto* base_none = find(rows, eval::Method::kBaseline, "none");
  ASSERT_TRUE(base_none);
  EXPECT_GE(base_none->surface.converged, 0.9);
  EXPECT_FALSE(base_none->fiducial.has_value());
}

TEST(Eval, SameSeedSameResults) {
  eval::Protocol p = smallProtocol(writeTexture(22));
  p.trials = 6;
  p.methods = {eval::Method::kProposed};
  const auto a = eval::run(p, rig::RigConfig{});
  p.threads = 1;  // and independent of the thread count
  const auto b = eval::run(p, rig::RigConfig{});
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].surface.rms_by_iteration, b[i].surface.rms_by_iteration);
    EXPECT_EQ(a[i].surface.converged, b[i].surface.converged);
  }
}

TEST(Eval, BadInputIsAClearError) {
  eval::Protocol p = smallProtocol("/nonexistent/texture.png");
  try {
    eval::run(p, rig::RigConfig{});
    FAIL() << "no error for a missing texture";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/texture.png"), std::string::npos) << e.what();
  }
  p = smallProtocol(writeTexture(23));
  p.trials = 0;
  EXPECT_THROW(eval::run(p, rig::RigConfig{}), std::runtime_error);
}

TEST(Eval, SummaryStatistics) {
  // Two trials: one converges (3 -> 0.5), one diverges (2 -> 4).
  const auto s = eval::summarise({{{3.0, 1.0, 0.5}}, {{2.0, 3.0, 4.0}}}, 1.0);
  EXPECT_EQ(s.trials, 2);
  EXPECT_DOUBLE_EQ(s.converged, 0.5);
  EXPECT_DOUBLE_EQ(s.diverged, 0.5);
  ASSERT_EQ(s.rms_by_iteration.size(), 3u);
  EXPECT_DOUBLE_EQ(s.rms_by_iteration[2], 0.5);  // the diverged trial is not averaged
  EXPECT_DOUBLE_EQ(s.final_rms_median, 2.25);
}

namespace {
// What a tracker that stops at once returns: its start corners at every
// iteration, with the given status.
esm::Result stoppedAtStart(const Quad& start, esm::Status status) {
  esm::Result r;
  r.status = status;
  r.corners = start;
  r.corners_by_iteration.fill(start);
  return r;
}
Quad square(double x0, double y0) {
  return {Vec2(x0, y0), Vec2(x0 + 100, y0), Vec2(x0 + 100, y0 + 100), Vec2(x0, y0 + 100)};
}
}  // namespace

TEST(Eval, BailOutIsNotConverged) {
  // The start is 0.3 px from the truth: below both thresholds, and the final
  // error equals the initial one (not worse), so counting corners alone would
  // call these trials converged and not diverged.
  const Quad truth = square(100, 100), start = square(100.3, 100);
  for (const esm::Status st : {esm::Status::kInvalid, esm::Status::kDiverged}) {
    const eval::TrialCurve c = eval::trialCurve(stoppedAtStart(start, st), truth, 15);
    EXPECT_TRUE(c.bailed_out) << esm::toString(st);
    ASSERT_EQ(c.rms.size(), 16u);
    EXPECT_NEAR(c.rms.back(), 0.3, 1e-9);
    const auto s = eval::summarise({c}, 1.0);
    EXPECT_DOUBLE_EQ(s.converged, 0.0) << esm::toString(st);
    EXPECT_DOUBLE_EQ(s.diverged, 1.0) << esm::toString(st);
    EXPECT_DOUBLE_EQ(s.bailed_out, 1.0) << esm::toString(st);
  }
  // The same corners from a tracker that ran: converged.
  const eval::TrialCurve ok = eval::trialCurve(stoppedAtStart(start, esm::Status::kConverged), truth, 15);
  EXPECT_FALSE(ok.bailed_out);
  EXPECT_DOUBLE_EQ(eval::summarise({ok}, 1.0).converged, 1.0);
}

TEST(Eval, FiducialConvergenceDividesByAllTrials) {
  // Four trials: two surfaces diverge (the fiducial is not tracked), one
  // surface bails out at its start (not tracked either), one tracks and its
  // fiducial converges.
  auto curve = [](double first, double last, bool bailed_out) {
    eval::TrialCurve c;
    c.rms = {first, last};
    c.bailed_out = bailed_out;
    return c;
  };
  eval::Trial good, lost, bailed;
  good.surface = curve(3.0, 0.5, false);
  good.fiducial = curve(2.0, 0.4, false);
  lost.surface = curve(3.0, 5.0, false);
  bailed.surface = curve(0.4, 0.4, true);
  const auto st = eval::summariseCondition({good, lost, lost, bailed}, true, 1.0, 1.5);
  EXPECT_EQ(st.surface.trials, 4);
  EXPECT_DOUBLE_EQ(st.surface.converged, 0.25);
  EXPECT_DOUBLE_EQ(st.surface.diverged, 0.75);
  EXPECT_DOUBLE_EQ(st.surface.bailed_out, 0.25);
  ASSERT_TRUE(st.fiducial.has_value());
  EXPECT_EQ(st.fiducial->trials, 4);
  EXPECT_EQ(st.fiducial->tracked, 1);
  EXPECT_DOUBLE_EQ(st.fiducial->converged, 0.25);  // the headline: over all trials
  EXPECT_DOUBLE_EQ(st.fiducial->converged_given_surface, 1.0);
  EXPECT_FALSE(eval::summariseCondition({lost}, false, 1.0, 1.5).fiducial.has_value());
}

TEST(Eval, TrackersThatBailOutCountAsFailures) {
  // The real trackers, made to stop at once (more pixels required than any
  // template has): each returns its start corners. With sigma_s = sigma_f =
  // 0.3 px those starts are within the convergence thresholds.
  eval::Protocol p = smallProtocol(writeTexture(24));
  p.sigma_f = {0.3};
  p.sigma_s = {0.3};
  p.trials = 8;
  p.captures = 2;
  p.methods = {eval::Method::kBaseline, eval::Method::kProposed, eval::Method::kRefined};
  p.surface.min_pixels = 1 << 30;
  for (const auto& r : eval::run(p, rig::RigConfig{})) {
    SCOPED_TRACE(std::string(eval::toString(r.method)) + " " + r.polarity);
    EXPECT_EQ(r.surface.trials, 8);
    EXPECT_DOUBLE_EQ(r.surface.converged, 0.0);
    EXPECT_DOUBLE_EQ(r.surface.bailed_out, 1.0);
    EXPECT_DOUBLE_EQ(r.surface.diverged, 1.0);
    if (r.fiducial) {
      EXPECT_EQ(r.fiducial->tracked, 0);  // no surface: the fiducial is not tracked
      EXPECT_DOUBLE_EQ(r.fiducial->converged, 0.0);
    }
  }
  // The surface tracks, the fiducial tracker bails out.
  p = smallProtocol(writeTexture(24));
  p.sigma_f = {0.3};
  p.sigma_s = {0.3};
  p.trials = 8;
  p.captures = 2;
  p.methods = {eval::Method::kProposed};
  p.no_interference = false;
  p.fiducial.min_pixels = 1 << 30;
  for (const auto& r : eval::run(p, rig::RigConfig{})) {
    SCOPED_TRACE(r.polarity);
    ASSERT_TRUE(r.fiducial.has_value());
    EXPECT_GT(r.surface.converged, 0.5);
    EXPECT_GT(r.fiducial->tracked, 0);
    EXPECT_DOUBLE_EQ(r.fiducial->converged, 0.0);
    EXPECT_DOUBLE_EQ(r.fiducial->converged_given_surface, 0.0);
    EXPECT_DOUBLE_EQ(r.fiducial->bailed_out * r.fiducial->trials, r.fiducial->tracked);
  }
}

TEST(Eval, HeadlineMeansOverAllTrials) {
  // Two textures of 10 trials: one tracks every fiducial (8 converge), the
  // other loses every surface (nothing tracked, no median).
  auto row = [](const char* tex, int tracked, int converged, double median) {
    eval::ResultRow r;
    r.method = eval::Method::kBaseline;
    r.texture = tex;
    r.polarity = "F";
    r.interference = true;
    r.sigma_f = r.sigma_s = 2;
    r.trials = 10;
    r.fiducial = eval::CurveStats{};
    r.fiducial->trials = 10;
    r.fiducial->tracked = tracked;
    r.fiducial->converged = converged / 10.0;
    r.fiducial->converged_given_surface = tracked ? static_cast<double>(converged) / tracked : 0.0;
    r.fiducial->final_rms_median = median;
    return r;
  };
  const auto h = eval::headline({row("a", 10, 8, 0.4), row("b", 0, 0, std::numeric_limits<double>::quiet_NaN())},
                                eval::Method::kBaseline, true, 2, 2);
  EXPECT_EQ(h.rows, 2);
  EXPECT_DOUBLE_EQ(h.fiducial_converged, 0.4);
  EXPECT_DOUBLE_EQ(h.fiducial_converged_given_surface, 0.8);
  EXPECT_DOUBLE_EQ(h.fiducial_median, 0.4);
}
