// A small, honest version of the paper's evaluation: one procedural texture
// (not a stand-in), few trials. Asserts the paper's point (proposed beats
// baseline under fiducial interference) and determinism.
#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "eval/protocol.h"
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
  const auto s = eval::summarise({{3.0, 1.0, 0.5}, {2.0, 3.0, 4.0}}, 1.0);
  EXPECT_EQ(s.trials, 2);
  EXPECT_DOUBLE_EQ(s.converged, 0.5);
  EXPECT_DOUBLE_EQ(s.diverged, 0.5);
  ASSERT_EQ(s.rms_by_iteration.size(), 3u);
  EXPECT_DOUBLE_EQ(s.rms_by_iteration[2], 0.5);  // the diverged trial is not averaged
  EXPECT_DOUBLE_EQ(s.final_rms_median, 2.25);
}
