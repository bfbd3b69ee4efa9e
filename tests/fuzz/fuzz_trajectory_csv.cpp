// Trajectory CSVs (common/rig/trajectory.h, rig.plane.motion.path): any
// bytes as the file, plus a missing file and a directory. Invariants: the
// only failure is TrajectoryError naming the file; an accepted trajectory
// has strictly increasing finite times and gives finite offsets anywhere.
#include <cmath>

#include "fuzz_file.h"
#include "fuzz_support.h"
#include "rig/trajectory.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stickies;
  static fuzz::InputFile file;
  std::string path;
  if (size == 1 && data[0] == 'M') path = "/nonexistent/stk_fz_motion.csv";
  else if (size == 1 && data[0] == 'D') path = "/proc";
  else path = file.write(data, size);
  try {
    const rig::Trajectory t = rig::Trajectory::fromCsv(path);
    const auto& s = t.samples();
    FUZZ_CHECK(!s.empty());
    for (size_t i = 0; i < s.size(); ++i) {
      FUZZ_CHECK(std::isfinite(s[i].t_s));
      if (i > 0) FUZZ_CHECK(s[i].t_s > s[i - 1].t_s);
    }
    for (double tq : {-1e9, s.front().t_s, 0.5 * (s.front().t_s + s.back().t_s), s.back().t_s, 1e9}) {
      const rig::PoseOffset o = t.at(tq);
      FUZZ_CHECK(o.translation_mm.allFinite() && std::isfinite(o.roll_deg) && std::isfinite(o.pitch_deg) &&
                 std::isfinite(o.yaw_deg));
    }
  } catch (const rig::TrajectoryError& e) {
    FUZZ_CHECK(std::string(e.what()).rfind(path, 0) == 0);  // names the file
  }
  return 0;
}

std::vector<std::string> stickies::fuzz::seeds() {
  const std::string h = "t_s,x_mm,y_mm,z_mm,roll_deg,pitch_deg,yaw_deg\n";
  return {h + "0,0,0,0,0,0,0\n0.5,10,-5,2,1,2,3\n1.0,0,0,0,0,0,0\n",
          h + "0, 1.5e2, +3, -0, 0, 0, 0\r\n\r\n0.25,1,2,3,4,5,6\r\n",
          h,
          "",
          "M",
          "D",
          h + "0,0,0,0,0,0,0\n0,1,1,1,1,1,1\n",
          h + "1e308,1,2,3,4,5,6\n1.7976931348623157e308,0,0,0,0,0,0\n"};
}
