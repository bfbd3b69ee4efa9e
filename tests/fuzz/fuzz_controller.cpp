// The controller fed garbage (controller_garbage.h): sequences of mode,
// templates and fiducial messages with NaN/Inf, huge, degenerate and
// self-intersecting corners, through the projector's command check.
// Invariant: nothing the projector accepts is unsafe for a backend.
#include "controller_garbage.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stickies;
  fuzz::quietLogs();
  control::ControllerConfig cc;
  cc.type = (size > 0 && (data[0] & 0x80)) ? "paper" : "predictive";
  fuzz::feedController(data, size, cc, [&](const std::string& why) {
    std::fprintf(stderr, "unsafe command accepted: %s\n", why.c_str());
    FUZZ_CHECK(why.empty());
  });
  return 0;
}

std::vector<std::string> stickies::fuzz::seeds() {
  // An init (templates of frame 0 for id 1), then tracked frames with
  // plausible corners (kind 2, then the field bytes), then one with NaN.
  std::string a;
  a += '\x01';                      // templates
  a += '\x01';                      // id 1
  a += '\x01';                      // seq + 0
  a += '\x00';                      // request -1
  a += '\x01';                      // not a resume
  for (int i = 0; i < 8; ++i) a += "\x06\x80";  // rect = near the default rectangle
  for (int k = 0; k < 6; ++k) {
    a += '\x02';                    // fiducial
    a += '\x01';                    // seq + 1
    a += '\x01';                    // templates id as is
    a += '\x01';                    // tracked
    a += '\x01';                    // tracking ok
    for (int i = 0; i < 24; ++i) a += k == 5 && i == 3 ? std::string("\x00", 1) : std::string("\x06\x81");
  }
  std::string b = a;
  b[0] = '\x81';  // the paper's controller
  return {a, b, std::string("\x02\x01\x01\x01\x01", 5)};
}
