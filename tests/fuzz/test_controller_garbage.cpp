// The controller fed garbage: NaN/Inf, degenerate and
// self-intersecting quads, huge values, random bytes as fiducial_t /
// templates_t / mode_t. Whatever it answers goes through the projector's
// checkCommand; nothing that passes may be unsafe for a backend (not
// finite, not a convex quad of the right orientation inside the image, or
// a content homography off its corners): controller_garbage.h.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "controller_garbage.h"
#include "controller_harness.h"
#include "fuzz_support.h"
#include "support/lcm_decode.h"

namespace stickies {
namespace {

using controller::test::configOf;
using controller::test::kRect;
using controller::test::trackedFrame;

// Copies: gtest's EXPECT_EQ takes references, and the message constants have no definition to refer to.
constexpr int8_t kTrack = projector_cmd_t::MODE_TRACK, kHold = projector_cmd_t::MODE_HOLD;

struct Harness {
  explicit Harness(const char* type) : logic(configOf(type), controller::test::projectorLimits()) {}
  /// Starts tracking with templates 1 at frame 0 (the first command is the init rectangle).
  void init() {
    logic.onTemplates(controller::test::startTemplates());
    EXPECT_EQ(send(tracked(0)), kTrack);
  }
  static fiducial_t tracked(int64_t seq) { return trackedFrame(seq); }
  /// The mode the projector would apply (HOLD when it rejects), after
  /// asserting that an accepted command is safe for a backend.
  int8_t send(const fiducial_t& f) {
    const projector_cmd_t& c = logic.onFiducial(f);
    if (!projector::checkCommand(c, pl).empty()) return kHold;
    const std::string why = fuzz::unsafeForBackend(c, pl);
    EXPECT_TRUE(why.empty()) << why << " (frame " << f.seq << ")";
    unsafe += !why.empty();
    return c.mode;
  }
  controller::ControllerLogic logic;
  projector::CommandLimits pl;
  int unsafe = 0;
};

TEST(ControllerGarbage, PlausibleFramesAreTracked) {
  // The harness itself: without garbage the commands are TRACK (else the
  // garbage tests below would pass by holding everything).
  for (const char* type : {"paper", "predictive"}) {
    Harness h(type);
    h.init();
    int track = 0;
    for (int64_t s = 1; s <= 50; ++s) track += h.send(h.tracked(s)) == projector_cmd_t::MODE_TRACK;
    EXPECT_EQ(track, 50) << type;
  }
}

TEST(ControllerGarbage, NonFiniteCornersAreHeldHugeOnesBounded) {
  // NaN / Inf anywhere: HOLD. A huge finite corner (1e300) is a goal far
  // away: the law may TRACK towards it, but never more than max_step_px per
  // corner and frame (80 px here), and the command stays a valid quad.
  const double bad[] = {std::nan(""), INFINITY, -INFINITY, 1e300, -1e300};
  for (const char* type : {"paper", "predictive"}) {
    for (double v : bad) {
      for (int field = 0; field < 3; ++field) {
        Harness h(type);
        h.init();
        fiducial_t f = h.tracked(1);
        double(*q)[2] = field == 0 ? f.corners : field == 1 ? f.surface_corners : f.projector_corners;
        q[2][1] = v;
        const int8_t mode = h.send(f);
        if (!std::isfinite(v)) {  // no new geometry: HOLD, or the held fiducial with its content hidden
          EXPECT_TRUE(mode != kTrack || h.logic.contentHidden()) << type << " field " << field << " value " << v;
        }
        const projector_cmd_t& c = h.logic.onFiducial(h.tracked(2));  // and tracking goes on afterwards
        EXPECT_EQ(c.mode, kTrack) << type;
        for (int i = 0; i < 4; ++i)
          EXPECT_LE(std::hypot(c.fiducial_corners[i][0] - kRect[i][0], c.fiducial_corners[i][1] - kRect[i][1]),
                    2 * 80.0 * std::sqrt(2.0) + 1e-9)
              << type << " field " << field << " value " << v;  // two frames of max_step_px on x and y
        EXPECT_EQ(h.unsafe, 0);
      }
    }
  }
}

TEST(ControllerGarbage, DegenerateAndSelfIntersectingQuadsNeverReachTheBackend) {
  for (const char* type : {"paper", "predictive"}) {
    Harness h(type);
    h.init();
    int64_t seq = 1;
    // Bow-tie (TL, TR swapped with BR), all corners equal, collinear, mirrored, huge.
    const double shapes[][4][2] = {{{0, 0}, {100, 100}, {100, 0}, {0, 100}},
                                   {{5, 5}, {5, 5}, {5, 5}, {5, 5}},
                                   {{0, 0}, {50, 50}, {100, 100}, {150, 150}},
                                   {{712, 184}, {312, 184}, {312, 584}, {712, 584}},
                                   {{-1e12, -1e12}, {1e12, -1e12}, {1e12, 1e12}, {-1e12, 1e12}}};
    for (const auto& shape : shapes) {
      for (int field = 0; field < 3; ++field) {
        fiducial_t f = h.tracked(seq++);
        double(*q)[2] = field == 0 ? f.corners : field == 1 ? f.surface_corners : f.projector_corners;
        std::memcpy(q, shape, sizeof shape);
        h.send(f);
      }
    }
    EXPECT_EQ(h.unsafe, 0) << type;
    // A bow-tie init rectangle is ignored: no TRACK at it.
    Harness g(type);
    templates_t t{};
    t.id = 1;
    std::memcpy(t.projector_rect, shapes[0], sizeof shapes[0]);
    g.logic.onTemplates(t);
    EXPECT_NE(g.send(g.tracked(0)), kTrack) << type;
  }
}

// Random bytes as the fields of a message: the encoding of a valid one with
// every byte after the fingerprint random, except the string lengths (set
// to 1: an empty string), so that it decodes.
template <typename Msg>
bool randomMessage(Msg& out, std::mt19937_64& rng, std::initializer_list<size_t> string_length_at) {
  std::string b = fuzz::encoded(Msg{});
  for (size_t i = 8; i < b.size(); ++i) b[i] = static_cast<char>(rng());
  for (size_t at : string_length_at) {
    b[at] = b[at + 1] = b[at + 2] = 0;
    b[at + 3] = 1;
    b[at + 4] = 0;
  }
  return support::decodeMessage(out, b.data(), b.size()) == static_cast<int>(b.size());
}

TEST(ControllerGarbage, RandomBytesAsMessages) {
  // fiducial_t: 8 fingerprint + 5 int64 + status, then `detail`; mode_t: 8 +
  // 2 int64, then `source`; templates_t: no string (n = 0 in the template:
  // its count is random too and then refused, which is fine). Interleaved with
  // plausible frames so that the controller is tracking when garbage arrives.
  for (const char* type : {"paper", "predictive"}) {
    Harness h(type);
    h.init();
    std::mt19937_64 rng(7);
    int decoded = 0, track = 0;
    for (int i = 0; i < 20000; ++i) {
      const int kind = static_cast<int>(rng() % 8);
      if (kind == 0) {
        stickies::mode_t m;
        if (randomMessage(m, rng, {8 + 16})) ++decoded, h.logic.onMode(m);
      } else if (kind == 1) {
        templates_t t;
        if (randomMessage(t, rng, {})) ++decoded, h.logic.onTemplates(t);
      } else if (kind < 5) {
        fiducial_t f;
        if (randomMessage(f, rng, {8 + 40 + 1})) {
          ++decoded;
          if (rng() % 2) f.templates_id = 1, f.status = fiducial_t::STATUS_TRACKED;  // past the first gates
          h.send(f);
        }
      } else {
        track += h.send(h.tracked(i + 1)) == kTrack;
      }
    }
    EXPECT_GT(decoded, 5000) << type;  // the garbage got past the decoder
    EXPECT_GT(track, 0) << type;
    EXPECT_EQ(h.unsafe, 0) << type;
  }
}

TEST(ControllerGarbage, FuzzedSequences) {
  // controller_garbage.h's sequences from random bytes (fuzz_controller's
  // decoding): 300 runs of 4 KB each per law.
  for (const char* type : {"paper", "predictive"}) {
    std::mt19937_64 rng(11);
    fuzz::GarbageStats total;
    for (int run = 0; run < 300; ++run) {
      std::string bytes(4096, '\0');
      for (char& c : bytes) c = static_cast<char>(rng());
      const auto st = fuzz::feedController(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), configOf(type),
                                           [&](const std::string& why) { ADD_FAILURE() << type << ": " << why; });
      total.commands += st.commands;
      total.accepted_track += st.accepted_track;
    }
    EXPECT_GT(total.commands, 10000) << type;
    EXPECT_GT(total.accepted_track, 0) << type;  // some garbage sequences do reach TRACK: the check was exercised
  }
}

}  // namespace
}  // namespace stickies
