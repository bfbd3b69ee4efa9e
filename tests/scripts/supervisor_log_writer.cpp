// Writes a small LCM log through lcm::LogFile (the format lcm-logger writes)
// for the tests of scripts/stickies_scripts: three supervisor_t (a child
// killed, restarted, RUNNING again), one templates_t republished for a
// resume, two mode_t (an init the supervisor requested, one from someone
// else), and one message on another channel. tests/scripts/test_lcmlog.py
// checks that the Python reader decodes exactly these values.
//   stickies-scripts-log-writer OUT.lcmlog
#include <cstdio>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "stickies/mode_t.hpp"
#include "stickies/supervisor_t.hpp"
#include "stickies/templates_t.hpp"

namespace {

stickies::supervisor_t status(int64_t utime, int8_t child_state, int32_t pid, int32_t restarts, const char* exit,
                              int64_t heartbeat) {
  stickies::supervisor_t m{};
  m.utime = utime;
  m.host = "test-host";
  m.pid = 4242;
  m.state = stickies::supervisor_t::RUNNING;
  m.reinit_owner = true;
  m.reinit_state = "TRACKING";
  m.reinit_attempt = 0;
  m.reinit_request_id = -1;
  stickies::child_status_t c{};
  c.name = "controller";
  c.pid = pid;
  c.state = child_state;
  c.restarts = restarts;
  c.last_exit = exit;
  c.last_heartbeat_utime = heartbeat;
  stickies::child_status_t other{};
  other.name = "capture";
  other.pid = 77;
  other.state = stickies::child_status_t::RUNNING;
  m.children = {other, c};
  m.num_children = 2;
  return m;
}

template <typename T>
bool write(lcm::LogFile& log, int64_t utime, const std::string& channel, const T& msg) {
  std::vector<uint8_t> buf(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  lcm::LogEvent ev{};
  ev.timestamp = utime;
  ev.channel = channel;
  ev.datalen = static_cast<int32_t>(buf.size());
  ev.data = buf.data();
  return log.writeEvent(&ev) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.lcmlog\n", argv[0]);
    return 2;
  }
  lcm::LogFile log(argv[1], "w");
  if (!log.good()) {
    std::fprintf(stderr, "%s: cannot write\n", argv[1]);
    return 1;
  }
  using C = stickies::child_status_t;
  const int64_t t0 = 1'700'000'000'000'000;
  bool ok = write(log, t0 + 10, "STICKIES_SUPERVISOR", status(t0, C::RUNNING, 100, 0, "", t0 - 5000));
  ok = ok && write(log, t0 + 30'010, "STICKIES_SUPERVISOR",
                   status(t0 + 30'000, C::BACKOFF, 0, 0, "signal 9 (Killed)", t0 - 5000));
  stickies::templates_t t{};
  t.id = 9;
  t.resume = true;
  t.resume_seq = 1234;
  ok = ok && write(log, t0 + 40'000, "STICKIES_TEMPLATES", t);
  stickies::templates_t not_status{};
  ok = ok && write(log, t0 + 45'000, "STICKIES_OTHER", not_status);
  stickies::mode_t init{};
  init.utime = t0 + 50'000;
  init.mode = stickies::mode_t::MODE_INIT;
  init.source = "supervisor";
  init.request_id = 1;
  ok = ok && write(log, t0 + 50'000, "STICKIES_MODE", init);
  init.source = "user";
  ok = ok && write(log, t0 + 60'000, "STICKIES_MODE", init);
  ok = ok && write(log, t0 + 280'010, "STICKIES_SUPERVISOR",
                   status(t0 + 280'000, C::RUNNING, 200, 1, "signal 9 (Killed)", t0 + 275'000));
  if (!ok) {
    std::fprintf(stderr, "%s: write failed\n", argv[1]);
    return 1;
  }
  return 0;
}
