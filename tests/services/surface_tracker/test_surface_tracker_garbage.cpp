// The surface tracker's decisions fed garbage, the way tests/fuzz feeds the
// controller: frames of wrong sizes, bad regions of interest, data_size
// mismatches, unknown patterns and transports, negative, repeated and
// out-of-order seqs; fiducials with NaN / Inf / huge / degenerate corners;
// modes and resume templates with random fields. Nothing crashes, every
// TRACKED answer is a usable quad, every chained pose is finite, and every templates_t
// sent has a usable projector rectangle.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "controller_garbage.h"
#include "surface_tracker_harness.h"

namespace stickies::surface_tracker::test {
namespace {

using testing::Light;

std::string unsafe(const surface_t& s) {
  if (s.status == kTracked || s.status == kInitOk) {
    if (!support::allFinite(support::toQuad(s.corners))) return "non-finite corners in a TRACKED / INIT_OK answer";
    if (s.status == kTracked && checkQuad(support::toQuad(s.corners)) != QuadStatus::kOk)
      return "a degenerate or folded quad answered TRACKED";
    if (s.templates_id < 0) return "TRACKED / INIT_OK without templates";
  }
  return {};
}

std::string unsafe(const templates_t& t) {
  QuadLimits l;
  l.image_width = 1024;
  l.image_height = 768;
  if (checkQuad(support::toQuad(t.projector_rect), l) != QuadStatus::kOk) return "templates at an unusable rectangle";
  return {};
}

TEST(SurfaceTrackerGarbage, NothingDegenerateIsAnsweredOrChained) {
  Scene scene;
  const cv::Mat white = scene.render(Light::kAllOn), lit = scene.render(Light::kFiducial);
  const auto init = scene.initFrames(0);
  int64_t tracked = 0, answers = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    std::vector<uint8_t> bytes(1 << 16);
    for (auto& b : bytes) b = static_cast<uint8_t>(rng());
    fuzz::ByteReader r(bytes.data(), bytes.size());
    Tracker t;
    int64_t seq = 0, mono = 0;
    double near[4][2];
    support::fromQuad(scene.surface, near);
    // Start tracking, so that the garbage meets every state.
    if (seed % 2) {
      ASSERT_TRUE(t.init(scene, 0));
      seq = 4;
    }
    for (int step = 0; step < 300 && !r.done(); ++step) {
      mono += r.u8() % 8 == 0 ? static_cast<int64_t>(r.u8()) * 10000 : 2500;
      const uint8_t kind = r.u8() % 16;
      if (kind == 0) {
        mode_t m{};
        m.mode = static_cast<int8_t>(r.u8() % 6);  // 3..5: unknown
        m.request_id = static_cast<int64_t>(r.u8() % 8) - 1;
        m.reacquire = r.u8() & 1;
        t.logic.onMode(m);
      } else if (kind == 1 && !t.out.sent.empty()) {
        templates_t m = t.out.sent[r.u8() % t.out.sent.size()];
        m.resume = r.u8() % 4 != 0;
        m.id = r.u8() % 4;
        m.resume_seq = seq + static_cast<int64_t>(r.u8() % 16) - 8;
        r.quad(m.resume_surface_corners, near);
        r.quad(m.resume_fiducial_corners, near);
        if (r.u8() % 4 == 0) m.n = static_cast<int32_t>(r.u8()) - 128;  // a broken template count
        t.logic.onTemplates(m);
      } else if (kind < 5) {
        fiducial_t f{};
        f.seq = seq + static_cast<int64_t>(r.u8() % 8) - 4;
        f.templates_id = r.u8() % 4 == 0 ? r.u8() % 4 : t.logic.templatesId();
        f.status = r.u8() % 4 == 0 ? static_cast<int8_t>(r.u8() % 6) : fiducial_t::STATUS_TRACKED;
        f.tracking_state = static_cast<int8_t>(r.u8() % 4);
        r.quad(f.corners, near);
        r.quad(f.projector_corners, near);
        t.logic.onFiducial(f, at(mono));
      } else if (kind == 5) {
        t.logic.tick(at(mono));
      } else {
        const uint8_t s = r.u8() % 8;  // forward, repeated, backwards, far ahead, negative
        seq = s < 4 ? seq + 1 : s == 4 ? seq : s == 5 ? seq - r.u8() % 10 : s == 6 ? seq + r.u8() : -1 - r.u8();
        const uint8_t p = r.u8() % 12;
        frame_t f = p < 4 ? init[p] : inlineFrame(seq, kF, lit, seq - 1, scene.rect);
        f.seq = seq;
        if (p == 4) f.pattern = static_cast<int8_t>(r.u8());  // unknown patterns
        if (p == 5) f = inlineFrame(seq, kNotF, white, seq - 1, scene.rect);
        if (r.u8() % 8 == 0) f.projector_cmd_seq = static_cast<int64_t>(r.u8()) - 128;
        switch (r.u8() % 16) {
          case 0: f.width = static_cast<int16_t>(r.u8() * 20); break;   // wrong or too large sizes
          case 1: f.height = static_cast<int16_t>(-r.u8()); break;
          case 2: f.data_size -= 1; break;                               // data_size mismatch
          case 3: f.data.resize(f.data.size() / 2); break;
          case 4: f.roi_x = static_cast<int16_t>(r.u8() * 4); break;     // region outside the image
          case 5: f.transport = static_cast<int8_t>(r.u8() % 4 + 2); break;  // unknown transport
          case 6: f.transport = frame_t::TRANSPORT_SHM, f.ring = "/stk_no_such_ring", f.slot = 1; break;
          default: break;
        }
        r.quad(f.projector_corners, near);
        t.frame(f, mono);
      }
      for (const double* v : {&t.logic.chain().surface()[0].x(), &t.logic.chain().fiducialPose()[0].x()})
        for (int i = 0; i < 8; ++i) ASSERT_TRUE(std::isfinite(v[i])) << "seed " << seed << " step " << step;
    }
    for (const surface_t& s : t.out.surfaces) {
      EXPECT_EQ(unsafe(s), "") << "seed " << seed << " frame " << s.seq;
      tracked += s.status == kTracked;
    }
    for (const templates_t& m : t.out.sent) EXPECT_EQ(unsafe(m), "") << "seed " << seed;
    answers += static_cast<int64_t>(t.out.surfaces.size());
  }
  EXPECT_GT(answers, 500);
  EXPECT_GT(tracked, 0);  // not vacuous: garbage met a tracking tracker
}

TEST(SurfaceTrackerGarbage, MalformedFramesAreAnsweredDropped) {
  Scene scene;
  Tracker t;
  frame_t f = inlineFrame(5, kWhite, scene.render(Light::kAllOn), -1, scene.rect);
  f.width = 4000;  // larger than the inbox
  t.frame(f);
  ASSERT_EQ(t.out.surfaces.size(), 1u);
  EXPECT_EQ(t.last().status, kDropped);
  EXPECT_EQ(t.last().seq, 5);
  f = inlineFrame(6, kWhite, scene.render(Light::kAllOn), -1, scene.rect);
  f.data_size = 7;
  t.frame(f);
  EXPECT_EQ(t.last().status, kDropped);
  f = inlineFrame(-3, kWhite, scene.render(Light::kAllOn), -1, scene.rect);
  t.frame(f);
  EXPECT_EQ(t.last().status, kDropped);
  EXPECT_FALSE(t.logic.initialised());
}

TEST(SurfaceTrackerGarbage, DegenerateChainedPosesFailCleanly) {
  // A finite but degenerate fiducial pose (all corners at one point, or far
  // outside the image) enters the chain; the next frame fails, and nothing
  // degenerate is answered TRACKED.
  Scene scene;
  const double points[][4][2] = {{{5, 5}, {5, 5}, {5, 5}, {5, 5}},
                                 {{-1e12, -1e12}, {1e12, -1e12}, {1e12, 1e12}, {-1e12, 1e12}},
                                 {{0, 0}, {100, 100}, {100, 0}, {0, 100}}};
  for (const auto& p : points) {
    Tracker t;
    ASSERT_TRUE(t.init(scene, 0));
    t.fiducial(4, support::toQuad(p), t.logic.templatesId());
    t.frame(scene.fiducialFrame(5, 4));
    EXPECT_EQ(unsafe(t.last()), "");
    if (t.last().status == kTracked) {
      EXPECT_LT(cornerRms(support::toQuad(t.last().corners), scene.surface), 5.0);
    }
  }
}

TEST(SurfaceTrackerGarbage, FramesWithoutTextureNeverAnswerAFoldedQuad) {
  // ESM on a frame with nothing in it (all black, all white, noise) can
  // "converge" anywhere; what it gives is answered TRACKED only when it is
  // a usable quad, else FAILED.
  Scene scene;
  cv::RNG rng(5);
  cv::Mat noise(480, 640, CV_8UC1);  // the harness's camera
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  const cv::Mat frames[] = {cv::Mat::zeros(noise.size(), CV_8UC1), cv::Mat(noise.size(), CV_8UC1, cv::Scalar(255)), noise};
  for (const cv::Mat& img : frames) {
    Tracker t;
    ASSERT_TRUE(t.init(scene, 0));
    for (int64_t seq = 4; seq < 12; ++seq) {
      const frame_t f = inlineFrame(seq, scene.fiducialFrame(seq, 3).pattern, img, 3, scene.rect);
      t.frame(f);
      EXPECT_EQ(unsafe(t.last()), "") << "seq " << seq;
    }
  }
}

}  // namespace
}  // namespace stickies::surface_tracker::test
