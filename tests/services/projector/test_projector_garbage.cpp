// The projector's decisions fed garbage, the way tests/fuzz feeds the
// controller: commands with NaN / Inf / huge / degenerate corners, content
// homographies off their corners, unknown modes, out-of-order and repeated
// seqs, STICKIES_MODE with unknown modes and bad rectangles, watchdog ticks
// at odd times, a device that refuses now and then. Nothing crashes, nothing
// unsafe is ever handed to the device (controller_garbage.h's
// unsafeForBackend), and the HOLD answering a rejected command carries the
// geometry handed before it, never the rejected one.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "controller_garbage.h"
#include "projector_harness.h"

namespace stickies::projector::test {
namespace {

struct Stats {
  int64_t handed = 0, track = 0, rejected = 0, rejected_holds = 0;
};

/// What may reach a device: a known mode, safe TRACK / INIT geometry. (A
/// HOLD's geometry is shown by no device, and the gate passes a HOLD as sent:
/// tests/services/projector/test_command_check.cpp, BlankAndHoldIgnoreTheirGeometry.)
std::string unsafe(const projector_cmd_t& c, const CommandLimits& l) {
  if (c.mode != kTrack && c.mode != kHold && c.mode != kInit && c.mode != kBlank)
    return "mode " + std::to_string(c.mode) + " handed to the device";
  return fuzz::unsafeForBackend(c, l);
}

/// The HOLD answering a rejected command carries the geometry of the command handed before it.
bool sameGeometry(const projector_cmd_t& a, const projector_cmd_t& b) {
  return std::memcmp(a.fiducial_corners, b.fiducial_corners, sizeof a.fiducial_corners) == 0 &&
         std::memcmp(a.content_h, b.content_h, sizeof a.content_h) == 0 &&
         std::memcmp(a.init_rect, b.init_rect, sizeof a.init_rect) == 0 &&
         std::memcmp(a.goal_corners, b.goal_corners, sizeof a.goal_corners) == 0;
}

Stats feed(uint64_t seed, int steps) {
  std::mt19937_64 rng(seed);
  std::vector<uint8_t> bytes(static_cast<size_t>(steps) * 64);
  for (auto& b : bytes) b = static_cast<uint8_t>(rng());
  fuzz::ByteReader r(bytes.data(), bytes.size());
  Projector p;
  Stats st;
  double ms = 0;
  int64_t seq = 0;
  double last[4][2];
  std::memcpy(last, track(0).fiducial_corners, sizeof last);
  for (int step = 0; step < steps && !r.done(); ++step) {
    const uint8_t kind = r.u8() % 16;
    ms += (r.u8() % 8 == 0) ? r.u8() : 2.5;  // mostly 400 Hz, now and then a silence
    p.device.refuse = r.u8() % 32 == 0;
    if (kind == 0) {
      mode_t m{};
      m.mode = static_cast<int8_t>(r.u8() % 6);  // 3..5: unknown
      m.request_id = static_cast<int64_t>(r.u8() % 8) - 1;
      m.reacquire = r.u8() & 1;
      r.quad(m.rect, last);
      p.logic.onMode(m, at(ms));
    } else if (kind == 1) {
      p.logic.tick(at(ms));
    } else if (kind == 2) {
      p.logic.stop(at(ms));
    } else {
      // Seqs forward, repeated, backwards or far ahead.
      const uint8_t s = r.u8() % 8;
      seq += s < 5 ? 1 : s == 5 ? 0 : s == 6 ? -static_cast<int64_t>(r.u8()) : static_cast<int64_t>(r.u8()) * 100;
      projector_cmd_t c = track(seq);
      const uint8_t m = r.u8() % 16;
      c.mode = m < 11 ? kTrack : m < 13 ? kHold : static_cast<int8_t>(r.u8() % 8);  // INIT, BLANK, TEST, unknown
      c.request_id = static_cast<int64_t>(r.u8() % 8) - 1;
      c.content_hidden = r.u8() % 8 == 0;
      if (r.u8() % 2) {
        r.quad(c.fiducial_corners, last);
        const auto h = homographyFrom4(unitSquare(), support::toQuad(c.fiducial_corners));
        if (h && r.u8() % 4) support::fromMat3(*h, c.content_h);
        else
          for (auto& row : c.content_h)
            for (double& v : row) v = r.coord(1.0);
      }
      if (r.u8() % 4 == 0) r.quad(c.init_rect, last);
      if (r.u8() % 4 == 0) r.quad(c.goal_corners, last);
      const int64_t rejected = p.logic.state().rejected;
      const size_t n = p.count();
      p.logic.onCommand(c, at(ms));
      if (p.logic.state().rejected > rejected)
        for (size_t i = n; i < p.count(); ++i)
          if (p.device.handed[i].mode == kHold) {
            const projector_cmd_t before = i > 0 ? p.device.handed[i - 1] : projector_cmd_t{};
            EXPECT_TRUE(sameGeometry(p.device.handed[i], before)) << "frame " << c.seq << ", seed " << seed;
            ++st.rejected_holds;
          }
    }
    if (p.count() > 0 && p.last().mode == kTrack) std::memcpy(last, p.last().fiducial_corners, sizeof last);
  }
  for (const auto& c : p.device.handed) {
    const std::string why = unsafe(c, realtimeConfig().limits);
    EXPECT_TRUE(why.empty()) << why << " (frame " << c.seq << ", seed " << seed << ")";
    ++st.handed;
    st.track += c.mode == kTrack;
  }
  st.rejected = p.logic.state().rejected;
  EXPECT_EQ(p.logic.state().rejected, p.logic.gate().rejectedTotal());  // every refusal counted once
  return st;
}

TEST(ProjectorGarbage, NothingUnsafeReachesTheDevice) {
  Stats total;
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    const Stats st = feed(seed, 400);
    total.handed += st.handed;
    total.track += st.track;
    total.rejected += st.rejected;
    total.rejected_holds += st.rejected_holds;
  }
  // Not vacuous: the garbage was both accepted and refused.
  EXPECT_GT(total.track, 1000);
  EXPECT_GT(total.rejected, 1000);
  EXPECT_GT(total.rejected_holds, 1000);
}

TEST(ProjectorGarbage, NonFiniteAndDegenerateTracksAreHeldWithTheLastGoodGeometry) {
  const double nan = std::nan(""), inf = INFINITY;
  const double shapes[][4][2] = {{{0, 0}, {100, 100}, {100, 0}, {0, 100}},      // bow-tie
                                 {{5, 5}, {5, 5}, {5, 5}, {5, 5}},              // a point
                                 {{0, 0}, {50, 50}, {100, 100}, {150, 150}},    // a line
                                 {{672, 224}, {352, 224}, {352, 544}, {672, 544}},  // mirrored
                                 {{-1e12, -1e12}, {1e12, -1e12}, {1e12, 1e12}, {-1e12, 1e12}},
                                 {{nan, 224}, {672, 224}, {672, 544}, {352, 544}},
                                 {{352, 224}, {inf, 224}, {672, 544}, {352, 544}}};
  for (bool hidden : {false, true}) {
    Projector p;
    projector_cmd_t good = track(1);
    good.content_hidden = hidden;
    p.logic.onCommand(good, at(0));
    int64_t seq = 2;
    for (const auto& shape : shapes) {
      projector_cmd_t c = track(seq++);
      std::memcpy(c.fiducial_corners, shape, sizeof shape);
      p.logic.onCommand(c, at(static_cast<double>(seq)));
      const projector_cmd_t& out = p.last();
      EXPECT_EQ(out.seq, c.seq);  // answered
      EXPECT_TRUE(sameCorners(out.fiducial_corners, good.fiducial_corners)) << "hidden " << hidden;
      EXPECT_TRUE(out.mode == kHold || (out.mode == kTrack && out.content_hidden)) << "hidden " << hidden;
      EXPECT_TRUE(unsafe(out, realtimeConfig().limits).empty());
    }
    EXPECT_EQ(p.logic.state().rejected, 7);
  }
}

}  // namespace
}  // namespace stickies::projector::test
