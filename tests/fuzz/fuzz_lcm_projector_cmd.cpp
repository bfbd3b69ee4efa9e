// STICKIES_PROJECTOR_CMD as the projector receives it: decodeMessage, then
// checkCommand (services/projector/command_check.h), the last gate before a
// backend. Invariant: an accepted TRACK or INIT is safe for a backend
// (controller_garbage.h: finite, convex, right orientation, inside the
// image, content homography on the corners); an unknown mode is refused.
#include "controller_garbage.h"
#include "fuzz_support.h"
#include "support/lcm_decode.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stickies;
  fuzz::quietLogs();
  static projector_cmd_t m;
  const std::string bytes = fuzz::lcmBytes<projector_cmd_t>(data, size);
  if (support::decodeMessage(m, bytes.data(), bytes.size()) < 0) return 0;
  const projector::CommandLimits limits;
  const std::string why = projector::checkCommand(m, limits);
  if (!why.empty()) return 0;
  FUZZ_CHECK(m.mode == projector_cmd_t::MODE_TRACK || m.mode == projector_cmd_t::MODE_INIT ||
             m.mode == projector_cmd_t::MODE_HOLD || m.mode == projector_cmd_t::MODE_BLANK);
  const std::string unsafe = fuzz::unsafeForBackend(m, limits);
  if (!unsafe.empty()) std::fprintf(stderr, "accepted but unsafe: %s\n", unsafe.c_str());
  FUZZ_CHECK(unsafe.empty());
  return 0;
}

std::vector<std::string> stickies::fuzz::seeds() {
  std::vector<std::string> s;
  projector_cmd_t c{};
  c.seq = 10;
  c.mode = projector_cmd_t::MODE_TRACK;
  c.request_id = -1;
  const Quad q = rectQuad(312, 184, 400, 400);
  support::fromQuad(q, c.fiducial_corners);
  support::fromQuad(q, c.goal_corners);
  support::fromQuad(q, c.init_rect);
  support::fromMat3(*homographyFrom4(unitSquare(), q), c.content_h);
  s.push_back(lcmSeed(c));
  c.mode = projector_cmd_t::MODE_INIT;
  s.push_back(lcmSeed(c));
  c.mode = projector_cmd_t::MODE_HOLD;
  s.push_back(lcmSeed(c));
  return s;
}
