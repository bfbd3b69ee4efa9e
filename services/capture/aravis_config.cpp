#include "aravis_config.h"

#include <algorithm>
#include <set>

#include "util/loop_mode.h"

namespace stickies::capture {
namespace {


int intIn(const Config& c, const std::string& key, int fallback, int lo, int hi) {
  const int v = c.get<int>(key, fallback);
  if (v < lo || v > hi)
    throw ConfigError(c.where(key) + ": must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                      std::to_string(v));
  return v;
}

double positive(const Config& c, const std::string& key, double fallback, bool allow_zero) {
  const double v = c.get<double>(key, fallback);
  if (!(allow_zero ? v >= 0.0 : v > 0.0) || !(v < 1e12))
    throw ConfigError(c.where(key) + (allow_zero ? ": must be >= 0, got " : ": must be > 0, got ") + formatNumber(v));
  return v;
}

}  // namespace

const char* toString(TriggerMode m) {
  switch (m) {
    case TriggerMode::kHardware: return "hardware";
    case TriggerMode::kSoftware: return "software";
    case TriggerMode::kFreeRun: return "free_run";
  }
  return "?";
}

const char* toString(PatternSource s) {
  switch (s) {
    case PatternSource::kProjectorState: return "projector_state";
    case PatternSource::kLineStatus: return "line_status";
    case PatternSource::kSim: return "sim";
  }
  return "?";
}

void requireLockstepForPrediction(const Config& root) {
  const Config q = root.sectionOr("capture").sectionOr("aravis").sectionOr("projector_state").sectionOr("predict");
  if (q.get<std::string>("rule", "off") != "lockstep" || parseLoopMode(root) == LoopMode::kLockstep) return;
  throw ConfigError(q.where("rule") +
                    ": lockstep predicts with the lock-step device's rules and needs rig.clock lockstep; in real time "
                    "set it to off (frames wait for the device's report)");
}

AravisConfig parseAravisConfig(const Config& capture) {
  AravisConfig a;
  const Config c = capture.sectionOr("aravis");
  c.rejectUnknown({"device", "width", "height", "offset_x", "offset_y", "binning", "pixel_format", "exposure_us", "gain",
                "trigger", "trigger_source", "software_trigger_hz", "frame_rate_hz", "features", "buffers",
                "stream_priority", "gige",
                "frame_timeout_ms", "reconnect", "pattern_source", "projector_state", "line_status", "sim"});
  a.device = c.get<std::string>("device", a.device);
  a.width = intIn(c, "width", a.width, 1, 16384);
  a.height = intIn(c, "height", a.height, 1, 16384);
  a.offset_x = intIn(c, "offset_x", a.offset_x, 0, 16384);
  a.offset_y = intIn(c, "offset_y", a.offset_y, 0, 16384);
  a.binning = intIn(c, "binning", a.binning, 1, 8);
  // The loop's trackers read 8-bit grey; any other format is a config error
  // here, and a camera that streams another one is reported per frame.
  const std::string pf = c.get<std::string>("pixel_format", "Mono8");
  if (pf != "Mono8") throw ConfigError(c.where("pixel_format") + ": only Mono8 is supported, got '" + pf + "'");
  a.exposure_us = positive(c, "exposure_us", a.exposure_us, false);
  a.gain = c.get<double>("gain", a.gain);
  if (!(a.gain >= 0.0 && a.gain < 1e6)) throw ConfigError(c.where("gain") + ": must be >= 0");

  const std::string trig = c.get<std::string>("trigger", toString(a.trigger));
  if (trig == "hardware") a.trigger = TriggerMode::kHardware;
  else if (trig == "software") a.trigger = TriggerMode::kSoftware;
  else if (trig == "free_run") a.trigger = TriggerMode::kFreeRun;
  else throw ConfigError(c.where("trigger") + ": expected hardware, software or free_run, got '" + trig + "'");
  a.trigger_source = c.get<std::string>("trigger_source", a.trigger_source);
  if (a.trigger_source.empty()) throw ConfigError(c.where("trigger_source") + ": must not be empty");
  a.software_trigger_hz = positive(c, "software_trigger_hz", a.software_trigger_hz, true);
  a.frame_rate_hz = positive(c, "frame_rate_hz", a.frame_rate_hz, true);
  if (a.software_trigger_hz > 0 && a.trigger != TriggerMode::kSoftware)
    throw ConfigError(c.where("software_trigger_hz") + ": only with trigger: software");
  if (a.frame_rate_hz > 0 && a.trigger != TriggerMode::kFreeRun)
    throw ConfigError(c.where("frame_rate_hz") + ": only with trigger: free_run");

  if (c.has("features")) {
    const YAML::Node f = c.node()["features"];
    if (!f.IsMap()) throw ConfigError(c.where("features") + ": expected a map of GenICam feature name -> value");
    for (const auto& kv : f) {
      if (!kv.first.IsScalar()) throw ConfigError(c.where("features") + ": a feature name must be a string");
      const std::string name = kv.first.Scalar();
      if (!kv.second.IsScalar())
        throw ConfigError(c.where("features") + "." + name + ": expected a scalar value");
      a.features.emplace_back(name, kv.second.Scalar());
    }
  }
  a.buffers = intIn(c, "buffers", a.buffers, 2, 1024);
  a.stream_priority = c.get<std::string>("stream_priority", a.stream_priority);
  if (a.stream_priority != "normal" && a.stream_priority != "high" && a.stream_priority != "realtime")
    throw ConfigError(c.where("stream_priority") + ": expected normal, high or realtime, got '" + a.stream_priority +
                      "'");

  const Config g = c.sectionOr("gige");
  g.rejectUnknown({"packet_size", "socket_buffer", "socket_buffer_bytes", "packet_resend", "packet_timeout_us",
                "frame_retention_us", "packet_socket"});
  a.packet_size = intIn(g, "packet_size", a.packet_size, 0, 65000);
  const std::string sb = g.get<std::string>("socket_buffer", "fixed");
  if (sb != "fixed" && sb != "auto") throw ConfigError(g.where("socket_buffer") + ": expected fixed or auto");
  a.socket_buffer_fixed = sb == "fixed";
  a.socket_buffer_bytes = intIn(g, "socket_buffer_bytes", a.socket_buffer_bytes, 65536, 1 << 30);
  a.packet_resend = g.get<bool>("packet_resend", a.packet_resend);
  a.packet_timeout_us = intIn(g, "packet_timeout_us", a.packet_timeout_us, 100, 10000000);
  a.frame_retention_us = intIn(g, "frame_retention_us", a.frame_retention_us, 1000, 100000000);
  a.packet_socket = g.get<std::string>("packet_socket", a.packet_socket);
  if (a.packet_socket != "auto" && a.packet_socket != "on" && a.packet_socket != "off")
    throw ConfigError(g.where("packet_socket") + ": expected auto, on or off");

  a.frame_timeout_ms = intIn(c, "frame_timeout_ms", a.frame_timeout_ms, 10, 600000);
  const Config r = c.sectionOr("reconnect");
  r.rejectUnknown({"initial_s", "max_s"});
  a.reconnect_initial_s = positive(r, "initial_s", a.reconnect_initial_s, false);
  a.reconnect_max_s = positive(r, "max_s", a.reconnect_max_s, false);
  if (a.reconnect_max_s < a.reconnect_initial_s)
    throw ConfigError(r.where("max_s") + ": must be >= reconnect.initial_s");

  const std::string ps = c.get<std::string>("pattern_source", toString(a.pattern_source));
  if (ps == "projector_state") a.pattern_source = PatternSource::kProjectorState;
  else if (ps == "line_status") a.pattern_source = PatternSource::kLineStatus;
  else if (ps == "sim") a.pattern_source = PatternSource::kSim;
  else
    throw ConfigError(c.where("pattern_source") + ": expected projector_state, line_status or sim, got '" + ps + "'");
  const Config p = c.sectionOr("projector_state");
  p.rejectUnknown({"binary_per_camera", "binary_fps", "slot_from", "slot_offset", "max_slot_disagreement",
                   "report_wait_ms", "predict"});
  a.binary_per_camera = intIn(p, "binary_per_camera", a.binary_per_camera, 1, 1000);
  a.binary_fps = positive(p, "binary_fps", a.binary_fps, false);
  const std::string from = p.get<std::string>("slot_from", "time");
  if (from == "counter") a.slot_from = AravisConfig::SlotFrom::kCounter;
  else if (from == "time") a.slot_from = AravisConfig::SlotFrom::kTime;
  else if (from == "both") a.slot_from = AravisConfig::SlotFrom::kBoth;
  else throw ConfigError(p.where("slot_from") + ": expected counter, time or both, got '" + from + "'");
  a.slot_offset = p.get<int64_t>("slot_offset", a.slot_offset);
  a.max_slot_disagreement = positive(p, "max_slot_disagreement", a.max_slot_disagreement, false);
  a.report_wait_ms = intIn(p, "report_wait_ms", a.report_wait_ms, 0, 5000);
  if (p.has("predict")) {
    const Config q = p.section("predict");
    q.rejectUnknown({"rule", "effect_slots", "horizon_slots", "fallback_slots"});
    const std::string rule = q.get<std::string>("rule", "off");
    if (rule == "lockstep") a.predict = true;
    else if (rule != "off") throw ConfigError(q.where("rule") + ": expected off or lockstep, got '" + rule + "'");
    a.predict_effect_slots = intIn(q, "effect_slots", a.predict_effect_slots, 1, 1000);
    a.predict_horizon_slots = intIn(q, "horizon_slots", a.predict_horizon_slots, 1, 1000);
    a.predict_fallback_slots = intIn(q, "fallback_slots", a.predict_fallback_slots, 0, 1000000);
  }
  const Config l = c.sectionOr("line_status");
  l.rejectUnknown({"chunk", "bit"});
  a.line_chunk = l.get<std::string>("chunk", a.line_chunk);
  a.line_bit = intIn(l, "bit", a.line_bit, 0, 63);
  const Config s = c.sectionOr("sim");
  s.rejectUnknown({"match_wait_ms"});
  a.sim_match_wait_ms = intIn(s, "match_wait_ms", a.sim_match_wait_ms, 0, 1000);
  return a;
}

}  // namespace stickies::capture
