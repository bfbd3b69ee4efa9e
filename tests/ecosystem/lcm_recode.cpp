// The C++ side of ecosystem.python_roundtrip (python_roundtrip.py):
//   stickies-lcm-recode recode TYPE IN OUT   decodes IN (one encoded message,
//                                            fingerprint first) as stickies::TYPE
//                                            and writes its C++ encoding to OUT
//   stickies-lcm-recode make-frame OUT       writes a frame_t with the fields
//                                            python_roundtrip.py expects
// Exit 1 when a message does not decode (wrong type, truncated, bad length).
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "stickies/child_status_t.hpp"
#include "stickies/clock_offset_t.hpp"
#include "stickies/clock_sync_t.hpp"
#include "stickies/fiducial_t.hpp"
#include "stickies/frame_t.hpp"
#include "stickies/heartbeat_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/projector_cmd_t.hpp"
#include "stickies/projector_device_status_t.hpp"
#include "stickies/projector_state_t.hpp"
#include "stickies/run_t.hpp"
#include "stickies/shown_state_t.hpp"
#include "stickies/supervisor_request_t.hpp"
#include "stickies/supervisor_t.hpp"
#include "stickies/surface_t.hpp"
#include "stickies/templates_t.hpp"
#include "stickies/tracking_status_t.hpp"
#include "stickies/truth_t.hpp"

namespace {

using Bytes = std::vector<uint8_t>;

bool readFile(const std::string& path, Bytes& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  out.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  return true;
}

bool writeFile(const std::string& path, const Bytes& b) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  return static_cast<bool>(f);
}

template <typename T>
bool encode(const T& msg, Bytes& out) {
  out.resize(msg.getEncodedSize());
  return msg.encode(out.data(), 0, static_cast<int>(out.size())) == static_cast<int>(out.size());
}

// Decodes all of `in` as T (no trailing bytes) and encodes the result again.
template <typename T>
bool recode(const Bytes& in, Bytes& out) {
  T msg;
  if (msg.decode(in.data(), 0, static_cast<int>(in.size())) != static_cast<int>(in.size())) return false;
  return encode(msg, out);
}

using Recoder = bool (*)(const Bytes&, Bytes&);
const std::map<std::string, Recoder> kRecoders = {
    {"child_status_t", recode<stickies::child_status_t>},
    {"clock_offset_t", recode<stickies::clock_offset_t>},
    {"clock_sync_t", recode<stickies::clock_sync_t>},
    {"fiducial_t", recode<stickies::fiducial_t>},
    {"frame_t", recode<stickies::frame_t>},
    {"heartbeat_t", recode<stickies::heartbeat_t>},
    {"mode_t", recode<stickies::mode_t>},
    {"projector_cmd_t", recode<stickies::projector_cmd_t>},
    {"projector_device_status_t", recode<stickies::projector_device_status_t>},
    {"projector_state_t", recode<stickies::projector_state_t>},
    {"run_t", recode<stickies::run_t>},
    {"shown_state_t", recode<stickies::shown_state_t>},
    {"supervisor_request_t", recode<stickies::supervisor_request_t>},
    {"supervisor_t", recode<stickies::supervisor_t>},
    {"surface_t", recode<stickies::surface_t>},
    {"templates_t", recode<stickies::templates_t>},
    {"tracking_status_t", recode<stickies::tracking_status_t>},
    {"truth_t", recode<stickies::truth_t>},
};

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 4 && args[0] == "recode") {
    const auto it = kRecoders.find(args[1]);
    if (it == kRecoders.end()) {
      std::fprintf(stderr, "unknown type %s\n", args[1].c_str());
      return 2;
    }
    Bytes in, out;
    if (!readFile(args[2], in)) {
      std::fprintf(stderr, "cannot read %s\n", args[2].c_str());
      return 2;
    }
    if (!it->second(in, out)) {
      std::fprintf(stderr, "%s does not decode as stickies::%s\n", args[2].c_str(), args[1].c_str());
      return 1;
    }
    return writeFile(args[3], out) ? 0 : 2;
  }
  if (args.size() == 2 && args[0] == "make-frame") {
    stickies::frame_t f{};
    f.seq = 123456789012;
    f.exposure_utime = 1700000000000001;
    f.sim_time_us = -1;
    f.pattern = stickies::frame_t::PATTERN_NOT_F;
    f.projector_corners[3][0] = -0.25;
    f.exposure_us = 150.5f;
    f.width = 640;
    f.height = 480;
    f.transport = stickies::frame_t::TRANSPORT_INLINE;
    f.ring = "/stk_from_cpp";
    f.roi_width = 2;
    f.roi_height = 2;
    f.data = {0, 127, 128, 255};
    f.data_size = static_cast<int32_t>(f.data.size());
    Bytes out;
    return encode(f, out) && writeFile(args[1], out) ? 0 : 2;
  }
  std::fprintf(stderr, "usage: stickies-lcm-recode recode TYPE IN OUT | make-frame OUT\n");
  return 2;
}
