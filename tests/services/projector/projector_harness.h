#pragma once
// A ProjectorLogic wired to a fake device that records what it is handed
// (tests/services/projector): commands, the state reported after each, and a switch
// that makes the device refuse everything (a usb board unplugged).
#include <cstring>
#include <vector>

#include "geometry/homography.h"
#include "projector_logic.h"
#include "support/convert.h"

namespace stickies::projector::test {

// Copies: gtest's EXPECT_EQ takes references, and the message constants have no definition to refer to.
constexpr int8_t kTrack = projector_cmd_t::MODE_TRACK, kHold = projector_cmd_t::MODE_HOLD,
                 kInit = projector_cmd_t::MODE_INIT, kBlank = projector_cmd_t::MODE_BLANK;

class FakeDevice : public ProjectorDevice {
 public:
  bool apply(projector_cmd_t& cmd) override {
    cmd.forward_utime = 1;
    handed.push_back(cmd);
    if (refuse) return false;
    taken.push_back(cmd);
    return true;
  }
  void report(const projector_state_t& state) override { reports.push_back(state); }

  bool refuse = false;
  std::vector<projector_cmd_t> handed;  ///< everything apply() saw
  std::vector<projector_cmd_t> taken;   ///< what the device took
  std::vector<projector_state_t> reports;
};

/// Real-time defaults (watchdogs on), no start-up quiet period.
inline ProjectorConfig realtimeConfig() {
  ProjectorConfig c;
  c.init_rect = rectQuad(351.5, 223.5, 320, 320);
  c.watchdog_ms = 100;
  c.hide_after_ms = 10;
  c.startup_quiet_ms = 0;
  return c;
}

/// Lock-step: the watchdogs are off.
inline ProjectorConfig lockstepConfig() {
  ProjectorConfig c = realtimeConfig();
  c.watchdog_ms = c.hide_after_ms = 0;
  return c;
}

/// A TRACK of frame `seq` at the rectangle (x, y, 320 x 320), content homography on its corners.
inline projector_cmd_t track(int64_t seq, double x = 352, double y = 224, int64_t request_id = -1) {
  projector_cmd_t c{};
  c.seq = seq;
  c.mode = projector_cmd_t::MODE_TRACK;
  c.request_id = request_id;
  c.exposure_utime = 1000 + seq;
  const Quad q = rectQuad(x, y, 320, 320);
  support::fromQuad(q, c.fiducial_corners);
  support::fromQuad(q, c.goal_corners);
  support::fromQuad(q, c.init_rect);
  support::fromMat3(*homographyFrom4(unitSquare(), q), c.content_h);
  return c;
}

inline Now at(double ms) { return {static_cast<int64_t>(ms * 1000.0), 1700000000000000 + static_cast<int64_t>(ms * 1000.0)}; }

struct Projector {
  explicit Projector(const ProjectorConfig& c = realtimeConfig()) : logic(c, device) { logic.start(at(0)); }
  FakeDevice device;
  ProjectorLogic logic;
  const projector_cmd_t& last() const { return device.handed.back(); }
  size_t count() const { return device.handed.size(); }
};

inline bool sameCorners(const double (&a)[4][2], const double (&b)[4][2]) {
  return std::memcmp(a, b, sizeof a) == 0;
}

}  // namespace stickies::projector::test
