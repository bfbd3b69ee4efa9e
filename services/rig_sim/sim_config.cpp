#include "sim_config.h"

#include <filesystem>
#include <set>

#include "util/loop_mode.h"

namespace stickies::rig_sim {
namespace {

std::string absolutePath(const std::string& p) {
  return p.empty() ? p : std::filesystem::absolute(std::filesystem::path(p)).lexically_normal().string();
}

YAML::Node motionNode(const YAML::Node& v) {
  if (v.IsMap()) return YAML::Clone(v);
  YAML::Node m(YAML::NodeType::Map);
  m["type"] = v.as<std::string>();
  return m;
}

void applyShorthands(Config& root) {
  if (!root.has("rig")) return;
  YAML::Node rig = root.node()["rig"];  // a handle: edits go into root
  // yaml-cpp throws its own exception (naming no file) for operator[] on a
  // scalar or a list: found by tests/fuzz (fuzz.config).
  if (!rig.IsMap()) throw ConfigError(root.where("rig") + ": expected a map");
  auto subMap = [&](const char* key) {
    const YAML::Node n = rig[key];
    if (n.IsDefined() && !n.IsNull() && !n.IsMap())
      throw ConfigError(root.where(std::string("rig.") + key) + ": expected a map");
    return rig[key];
  };
  auto take = [&](const char* key) {
    YAML::Node v = rig[key];
    YAML::Node copy = YAML::Clone(v);
    rig.remove(key);
    return copy;
  };
  if (rig["motion"]) {
    const YAML::Node v = take("motion");
    if (!v.IsMap() && !v.IsScalar()) throw ConfigError(root.where("rig.motion") + ": expected a motion name or a map");
    subMap("plane")["motion"] = motionNode(v);
  }
  if (rig["trajectory"]) {
    const YAML::Node v = take("trajectory");
    if (!v.IsScalar()) throw ConfigError(root.where("rig.trajectory") + ": expected a CSV path");
    YAML::Node m(YAML::NodeType::Map);
    m["type"] = "csv";
    m["path"] = absolutePath(v.as<std::string>());
    subMap("plane")["motion"] = m;
  }
  if (rig["camera_motion"]) {
    const YAML::Node v = take("camera_motion");
    if (!v.IsMap() && !v.IsScalar())
      throw ConfigError(root.where("rig.camera_motion") + ": expected a motion name or a map");
    subMap("camera")["motion"] = motionNode(v);
  }
  if (rig["texture"]) {
    const YAML::Node v = take("texture");
    if (!v.IsScalar()) throw ConfigError(root.where("rig.texture") + ": expected an image path");
    subMap("plane")["texture"] = absolutePath(v.as<std::string>());
  }
}

}  // namespace

SimConfig parseSimConfig(Config& root) {
  applyShorthands(root);
  SimConfig s;
  const Config rig = root.sectionOr("rig");
  rig.rejectUnknown({"camera", "projector", "plane", "render",  // the rig model (common/rig/rig_config.h)
                     "clock", "camera_fps", "binary_per_camera", "latency_frames", "device_latency_us", "device_hide_after_ms",
                     "lockstep_timeout_ms", "outage", "start_timeout_s", "wait_for", "camera_ring", "ring_slots",
                     "observer_every", "hold_s", "observer_gain", "observer_ambient_dn"},
                    ", or the shorthands motion, trajectory, texture, camera_motion");
  s.rig = rig::parseRigConfig(rig);
  s.loop = parseLoopMode(root);
  s.clock = toString(s.loop);
  s.camera_fps = rig.get<double>("camera_fps", s.camera_fps);
  if (!(s.camera_fps > 0 && s.camera_fps <= 5000)) throw ConfigError(rig.where("camera_fps") + ": must be in (0, 5000]");
  s.binary_per_camera = rig.get<int>("binary_per_camera", s.binary_per_camera);
  if (s.binary_per_camera < 1) throw ConfigError(rig.where("binary_per_camera") + ": must be >= 1");
  s.latency_frames = rig.get<double>("latency_frames", s.latency_frames);
  if (!(s.latency_frames > 0 && s.latency_frames <= 50))
    throw ConfigError(rig.where("latency_frames") +
                      ": must be in (0, 50] (a command cannot act on the frame it was computed from)");
  s.device_latency_us = rig.get<double>("device_latency_us", s.device_latency_us);
  if (!(s.device_latency_us >= 0 && s.device_latency_us <= 1e6))
    throw ConfigError(rig.where("device_latency_us") + ": must be in [0, 1e6] us");
  s.device_hide_after_ms = rig.get<double>("device_hide_after_ms", s.device_hide_after_ms);
  if (!(s.device_hide_after_ms >= 0)) throw ConfigError(rig.where("device_hide_after_ms") + ": must be >= 0 (0 = off)");
  s.lockstep_timeout_ms = rig.get<double>("lockstep_timeout_ms", s.lockstep_timeout_ms);
  if (!(s.lockstep_timeout_ms > 0)) throw ConfigError(rig.where("lockstep_timeout_ms") + ": must be > 0");
  if (rig.has("outage")) {
    const Config o = rig.section("outage");
    o.rejectUnknown({"service", "at_frame", "frames"});
    s.outage.service = o.get<std::string>("service");
    s.outage.at_frame = o.get<int64_t>("at_frame");
    s.outage.frames = o.get<int64_t>("frames");
    if (!rig::stageOfService(s.outage.service))
      throw ConfigError(o.where("service") + ": '" + s.outage.service +
                        "' is not a pipeline service (capture, surface_tracker, fiducial_tracker, controller, projector)");
    if (s.outage.at_frame < 1) throw ConfigError(o.where("at_frame") + ": must be >= 1");
    if (s.outage.frames < 1) throw ConfigError(o.where("frames") + ": must be >= 1");
    if (s.loop != LoopMode::kLockstep) throw ConfigError(rig.where("outage") + ": lock-step only (rig.clock: lockstep)");
  }
  s.start_timeout_s = rig.get<double>("start_timeout_s", s.start_timeout_s);
  s.wait_for = rig.get<std::vector<std::string>>("wait_for", s.wait_for);
  s.camera_ring = rig.get<std::string>("camera_ring", s.camera_ring);
  if (s.camera_ring.empty() || s.camera_ring[0] != '/' || s.camera_ring.size() > 200)
    throw ConfigError(rig.where("camera_ring") + ": a POSIX shm name starts with '/'");
  s.ring_slots = rig.get<int>("ring_slots", s.ring_slots);
  if (s.ring_slots < 4 || s.ring_slots > 1024) throw ConfigError(rig.where("ring_slots") + ": must be in [4, 1024]");
  s.observer_every = rig.get<int>("observer_every", s.observer_every);
  if (s.observer_every < 0) throw ConfigError(rig.where("observer_every") + ": must be >= 0");
  s.observer_gain = rig.get<double>("observer_gain", s.observer_gain);
  if (!(s.observer_gain > 0 && s.observer_gain <= 100)) throw ConfigError(rig.where("observer_gain") + ": must be in (0, 100]");
  s.observer_ambient_dn = rig.get<double>("observer_ambient_dn", s.observer_ambient_dn);
  if (!(s.observer_ambient_dn <= 255)) throw ConfigError(rig.where("observer_ambient_dn") + ": must be <= 255 (< 0: the camera's)");
  s.content_share = 1.0 - 1.0 / s.binary_per_camera;
  // Real time: the first initialisation takes ~0.1 s of wall time (first
  // touches, the initialiser's full-frame passes) while the rig's clock
  // runs on; a sheet that starts moving before the first TRACK command is
  // shown has moved away from the init rectangle (measured: tracking lost
  // 30 ms after initialisation with 0.1 s). Hold longer there.
  s.hold_s = rig.get<double>("hold_s", s.loop == LoopMode::kRealtime ? 0.5 : s.hold_s);
  if (!(s.hold_s >= 0)) throw ConfigError(rig.where("hold_s") + ": must be >= 0");

  const Config run = root.sectionOr("run");
  s.duration_s = run.get<double>("duration_s", s.duration_s);
  if (!(s.duration_s > 0)) throw ConfigError(run.where("duration_s") + ": must be > 0");
  s.seed = run.get<int64_t>("seed", s.seed);
  s.rig.render.seed = static_cast<uint64_t>(s.seed);

  const Config content = root.sectionOr("projector").sectionOr("content");
  s.content_image = content.get<std::string>("image", "");
  s.content_width = content.get<int>("width", s.content_width);
  s.content_height = content.get<int>("height", s.content_height);
  if (s.content_width < 8 || s.content_height < 8 || s.content_width > 8192 || s.content_height > 8192)
    throw ConfigError(content.where("width") + ": content size must be in [8, 8192]");
  return s;
}

}  // namespace stickies::rig_sim
