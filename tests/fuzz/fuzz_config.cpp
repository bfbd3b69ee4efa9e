// YAML configs and --set overrides (common/util/config.h) through the
// parsers the services run at start-up: channels, LCM URLs, projector
// geometry, controller, tracking, the rig / simulator, the projector and
// surface tracker services, the usb and window projectors, the Aravis camera. Input: the YAML text, then optionally a
// line "#--set" and one KEY=VALUE override per line.
// Invariant: the only failure is a ConfigError whose message starts with
// the file name (it names the file and the key), or a TrajectoryError for
// a motion CSV the config points to; never another exception or a crash.
#include "aravis_config.h"
#include "control/corner_controller.h"
#include "fuzz_support.h"
#include "projector_config.h"
#include "rig/trajectory.h"
#include "sim_config.h"
#include "support/lcm_node.h"
#include "support/projector_geometry.h"
#include "surface_tracker_logic.h"
#include "tracking/tracking_config.h"
#include "usb_config.h"
#include "util/channels.h"
#include "util/config.h"
#include "window_config.h"

namespace {
const std::string kFile = "fuzz.yaml";

void parseAll(stickies::Config& root) {
  using namespace stickies;
  (void)parseChannels(root);
  (void)support::parseLcmUrls(root);
  (void)support::parseProjectorGeometry(root);
  (void)control::parseControllerConfig(root.sectionOr("controller"));
  (void)parseTrackingConfig(root);
  const Config projector = root.sectionOr("projector");
  (void)projector::parseUsbConfig(projector.sectionOr("usb"));
  (void)projector::parseWindowConfig(projector);
  (void)projector::parseProjectorConfig(root);
  (void)surface_tracker::parseSurfaceTrackerConfig(root);
  (void)capture::parseAravisConfig(root.sectionOr("capture"));
  (void)rig_sim::parseSimConfig(root);  // last: it rewrites rig shorthands in place
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stickies;
  fuzz::quietLogs();
  const std::string in(reinterpret_cast<const char*>(data), size);
  const size_t split = in.find("\n#--set\n");
  const std::string yaml = in.substr(0, split);
  try {
    Config root = Config::parse(yaml, kFile);
    if (split != std::string::npos) {
      size_t pos = split + 8;
      for (int n = 0; n < 16 && pos <= in.size(); ++n) {
        const size_t end = std::min(in.find('\n', pos), in.size());
        const std::string line = in.substr(pos, end - pos);
        if (!line.empty()) root.applyOverride(line);
        pos = end + 1;
      }
    }
    parseAll(root);
  } catch (const ConfigError& e) {
    if (std::string(e.what()).rfind(kFile, 0) != 0) std::fprintf(stderr, "unnamed: %s\n", e.what());
    FUZZ_CHECK(std::string(e.what()).rfind(kFile, 0) == 0);
  } catch (const rig::TrajectoryError&) {
  }
  return 0;
}

std::vector<std::string> stickies::fuzz::seeds() {
  return {
      "",
      "rig:\n  camera_fps: 400\n  motion: circular\ncontroller:\n  type: predictive\n  window: 24\n"
      "projector:\n  width_px: 1024\n  height_px: 768\n  init_rect_px: [312, 184, 400, 400]\n",
      "lcm:\n  url: udpm://239.255.76.67:7990?ttl=0\nchannels:\n  frame: STICKIES_FRAME\n",
      "controller:\n  type: paper\n  k: 1\n  kp: 0.15\n  kd: 4.0\n  max_step_px: 80\n"
      "tracking:\n  surface:\n    max_iterations: 30\n",
      "rig:\n  motion: shake\n#--set\nrig.camera_fps=-1\ncontroller.typo=1\nprojector.init_rect_px=[1, 2]\n",
      "projector:\n  backend: usb\n  usb:\n    vendor_id: 0x1209\n  window:\n    monitor: 0\n"
      "capture:\n  backend: aravis\n  aravis:\n    exposure_us: 500\n",
      "a: [1, 2, {b: c}]\n#--set\na.b=1\n=2\nx..y=3\n",
      "rig: &a {x: *a}\n",
  };
}
