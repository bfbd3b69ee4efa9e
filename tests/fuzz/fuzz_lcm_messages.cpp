// The other message types, decoded as every subscriber decodes them
// (decodeMessage): STICKIES_SURFACE, _HEARTBEAT, _MODE, _PROJECTOR_STATE,
// _TRACKING_STATUS, _SUPERVISOR (with child_status_t), _RUN, _TRUTH. The
// first byte picks the type (then lcmBytes as for the other targets).
// Invariants: a decoded message re-encodes to at most the bytes it used,
// and that encoding decodes and re-encodes to itself.
#include <typeinfo>

#include "fuzz_support.h"
#include "stickies/heartbeat_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/projector_state_t.hpp"
#include "stickies/run_t.hpp"
#include "stickies/supervisor_request_t.hpp"
#include "stickies/supervisor_t.hpp"
#include "stickies/surface_t.hpp"
#include "stickies/tracking_status_t.hpp"
#include "stickies/truth_t.hpp"
#include "support/lcm_decode.h"

namespace {

template <typename Msg>
void roundTrip(const uint8_t* data, size_t size) {
  static Msg m;
  const std::string bytes = stickies::fuzz::lcmBytes<Msg>(data, size);
  const int used = stickies::support::decodeMessage(m, bytes.data(), bytes.size());
  if (used < 0) return;
  FUZZ_CHECK(static_cast<size_t>(used) <= bytes.size());
  // Not byte-exact: LCM reads any non-zero boolean byte as true and
  // re-encodes strings up to their first NUL; once re-encoded, stable.
  const std::string again = stickies::fuzz::encoded(m);
  FUZZ_CHECK(again.size() <= static_cast<size_t>(used));
  static Msg m2;
  const int used2 = stickies::support::decodeMessage(m2, again.data(), again.size());
  if (used2 != static_cast<int>(again.size())) {
    std::fprintf(stderr, "%s: re-encoded %zu bytes decode to %d\n", typeid(Msg).name(), again.size(), used2);
    std::fflush(stderr);
  }
  FUZZ_CHECK(used2 == static_cast<int>(again.size()));
  FUZZ_CHECK(stickies::fuzz::encoded(m2) == again);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stickies;
  fuzz::quietLogs();
  if (size == 0) return 0;
  const uint8_t type = data[0] % 9;
  ++data, --size;
  switch (type) {
    case 0: roundTrip<surface_t>(data, size); break;
    case 1: roundTrip<heartbeat_t>(data, size); break;
    case 2: roundTrip<stickies::mode_t>(data, size); break;
    case 3: roundTrip<projector_state_t>(data, size); break;
    case 4: roundTrip<tracking_status_t>(data, size); break;
    case 5: roundTrip<supervisor_t>(data, size); break;
    case 6: roundTrip<run_t>(data, size); break;
    case 7: roundTrip<supervisor_request_t>(data, size); break;
    default: roundTrip<truth_t>(data, size); break;
  }
  return 0;
}

std::vector<std::string> stickies::fuzz::seeds() {
  std::vector<std::string> s;
  auto add = [&](char type, const std::string& seed) { s.push_back(prefixed(type, seed)); };
  surface_t su{};
  su.seq = 3;
  su.detail = "tracked";
  add(0, lcmSeed(su));
  heartbeat_t hb{};
  hb.service = "controller";
  hb.host = "rig";
  hb.pid = 42;
  add(1, lcmSeed(hb));
  mode_t mo{};
  mo.source = "supervisor";
  mo.mode = mode_t::MODE_INIT;
  add(2, lcmSeed(mo));
  projector_state_t ps{};
  ps.last_reject = "fiducial corners not finite";
  add(3, lcmSeed(ps));
  tracking_status_t ts{};
  ts.service = "surface_tracker";
  add(4, lcmSeed(ts));
  supervisor_t sv{};
  sv.host = "rig";
  sv.reinit_state = "TRACKING";
  sv.num_children = 2;
  sv.children.resize(2);
  sv.children[0].name = "capture";
  sv.children[1].name = "controller";
  sv.children[1].last_exit = "signal 9 (Killed)";
  add(5, lcmSeed(sv));
  run_t ru{};
  add(6, lcmSeed(ru));
  supervisor_request_t rq{};
  rq.source = "user@host";
  rq.service = "capture";
  rq.action = supervisor_request_t::ACTION_RESTART;
  add(7, lcmSeed(rq));
  truth_t tr{};
  add(8, lcmSeed(tr));
  return s;
}
