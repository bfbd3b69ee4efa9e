// Writes the synthetic run (synth_log.h) as DIR/control.lcmlog and
// DIR/frames.lcmlog, for the stickies-analyze smoke test.
#include <cstdio>
#include <filesystem>

#include "synth_log.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  const auto events = stickies::synth::makeEvents({}, nullptr);
  stickies::synth::writeLogs(events, (dir / "control.lcmlog").string(), (dir / "frames.lcmlog").string());
  return 0;
}
