#include "supervision/supervisor_config.h"

#include <algorithm>
#include <cmath>

#include "supervision/standby_policy.h"

namespace stickies::supervision {
namespace {

std::string expandBin(std::string s, const std::string& bin) {
  for (size_t pos; (pos = s.find("${bin}")) != std::string::npos;) s.replace(pos, 6, bin);
  return s;
}

/// A duration in seconds: finite, >= 0 (or > 0 when zero is not allowed).
double seconds(const Config& c, const std::string& key, double fallback, bool allow_zero) {
  if (!c.has(key)) return fallback;
  const double v = c.get<double>(key);
  if (!std::isfinite(v) || v < 0 || (!allow_zero && v == 0))
    throw ConfigError(c.where(key) + (allow_zero ? ": must be >= 0" : ": must be > 0"));
  return v;
}

RestartKind parseRestart(const Config& e) {
  const std::string r = e.get<std::string>("restart", "permanent");
  if (r == "permanent") return RestartKind::kPermanent;
  if (r == "transient") return RestartKind::kTransient;
  if (r == "temporary") return RestartKind::kTemporary;
  throw ConfigError(e.where("restart") + ": '" + r + "' (expected permanent, transient or temporary)");
}

/// The device a service opens in its constructors, where a spare would open
/// it too (a second process on the camera, the board or an X window), or
/// "" when its backend is the simulator's (reached through LCM, which a
/// spare does not use before its promotion).
std::string deviceOpenedBy(const Config& root, const std::string& service) {
  const auto backend = [&](const char* section) { return root.sectionOr(section).get<std::string>("backend", "sim"); };
  if (service == "capture" && backend("capture") != "sim") return "capture.backend " + backend("capture");
  if (service == "projector" && backend("projector") != "sim") return "projector.backend " + backend("projector");
  return "";
}

/// supervisor.standby: false (default), true (the pipeline services present
/// whose backend is the simulator's) or a list of service names, each one
/// of `services` and none of them owning a device.
std::vector<std::string> parseStandby(const Config& root, const std::vector<ServiceSpec>& services) {
  const Config sec = root.sectionOr("supervisor");
  if (!sec.has("standby")) return {};
  const auto present = [&](const std::string& n) {
    return std::any_of(services.begin(), services.end(), [&](const ServiceSpec& s) { return s.name == n; });
  };
  std::vector<std::string> out;
  if (sec.node()["standby"].IsSequence()) {
    for (const std::string& n : sec.get<std::vector<std::string>>("standby")) {
      if (!present(n))
        throw ConfigError(sec.where("standby") + ": '" + n + "' is not an enabled service of `services:`");
      const auto it = std::find_if(services.begin(), services.end(), [&](const ServiceSpec& s) { return s.name == n; });
      if (it->main) throw ConfigError(sec.where("standby") + ": '" + n + "' is the main service (its exit ends the run)");
      if (const std::string device = deviceOpenedBy(root, n); !device.empty())
        throw ConfigError(sec.where("standby") + ": '" + n + "' opens its device (" + device +
                          ") before it could wait, so its spare would hold the device too");
      if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
    }
    return out;
  }
  if (!sec.node()["standby"].IsScalar())
    throw ConfigError(sec.where("standby") + ": expected true, false or a list of service names");
  bool on = false;
  try {
    on = sec.get<bool>("standby");
  } catch (const std::exception&) {
    throw ConfigError(sec.where("standby") + ": expected true, false or a list of service names");
  }
  if (on)
    for (const std::string& n : pipelineServices())
      if (present(n) && deviceOpenedBy(root, n).empty()) out.push_back(n);
  return out;
}

}  // namespace

std::vector<ServiceSpec> parseServices(const Config& root, const std::string& bin) {
  if (!root.has("services") || !root.node()["services"].IsSequence() || root.node()["services"].size() == 0)
    throw ConfigError(root.where("services") + ": expected a list of {name, argv} entries");
  // supervisor.liveness_timeout_s / startup_grace_s: the default of every service that sets none.
  const Config sup = root.sectionOr("supervisor");
  ServiceSpec defaults;
  defaults.liveness_timeout_s = seconds(sup, "liveness_timeout_s", defaults.liveness_timeout_s, true);
  defaults.startup_grace_s = seconds(sup, "startup_grace_s", defaults.startup_grace_s, true);
  std::vector<ServiceSpec> out;
  for (const Config& e : root.list("services")) {
    if (!e.has("name") || !e.has("argv"))
      throw ConfigError(e.where("") + ": expected {name: ..., argv: [binary, args...]}");
    e.rejectUnknown({"name", "argv", "main", "enabled", "host", "restart", "startup_grace_s", "liveness_timeout_s",
                     "shutdown_timeout_s", "cpu_affinity"});
    if (!e.get<bool>("enabled", true)) continue;
    ServiceSpec s = defaults;
    s.name = e.get<std::string>("name");
    if (s.name.empty()) throw ConfigError(e.where("name") + ": must not be empty");
    for (const std::string& a : e.get<std::vector<std::string>>("argv")) s.argv.push_back(expandBin(a, bin));
    if (s.argv.empty()) throw ConfigError(e.where("argv") + ": expected [binary, args...]");
    s.main = e.get<bool>("main", false);
    s.host = e.get<std::string>("host", "");
    s.upstream = out.empty() ? "" : out.back().name;
    s.restart = parseRestart(e);
    s.startup_grace_s = seconds(e, "startup_grace_s", s.startup_grace_s, true);
    s.liveness_timeout_s = seconds(e, "liveness_timeout_s", s.liveness_timeout_s, true);
    s.shutdown_timeout_s = seconds(e, "shutdown_timeout_s", s.shutdown_timeout_s, false);
    if (e.has("cpu_affinity")) {
      s.cpus = e.get<std::vector<int>>("cpu_affinity");
      for (int c : s.cpus)
        if (c < 0) throw ConfigError(e.where("cpu_affinity") + ": CPU numbers must be >= 0");
    }
    for (const ServiceSpec& o : out)
      if (o.name == s.name) throw ConfigError(e.where("name") + ": duplicate service name '" + s.name + "'");
    out.push_back(std::move(s));
  }
  return out;
}

SupervisorPolicy parsePolicy(const Config& root) {
  SupervisorPolicy p;
  const Config sec = root.sectionOr("supervisor");
  sec.rejectUnknown({"strategy", "max_restarts", "period_s", "backoff_initial_s", "backoff_max_s", "reinit", "resume",
                     "liveness_timeout_s", "startup_grace_s", "hang_inputs", "hang_after_ms", "standby"});
  const std::string st = sec.get<std::string>("strategy", "rest_for_one");
  if (st == "one_for_one") p.rest_for_one = false;
  else if (st != "rest_for_one") throw ConfigError(sec.where("strategy") + ": '" + st + "' (expected rest_for_one or one_for_one)");
  p.max_restarts = sec.get<int>("max_restarts", p.max_restarts);
  if (p.max_restarts < 0) throw ConfigError(sec.where("max_restarts") + ": must be >= 0");
  p.period_s = sec.get<double>("period_s", p.period_s);
  if (!(p.period_s > 0) || !std::isfinite(p.period_s)) throw ConfigError(sec.where("period_s") + ": must be > 0");
  p.resume = sec.get<bool>("resume", p.resume);
  p.hang.hang_inputs = sec.get<int>("hang_inputs", p.hang.hang_inputs);
  if (p.hang.hang_inputs < 1) throw ConfigError(sec.where("hang_inputs") + ": must be >= 1");
  const double hang_ms = sec.get<double>("hang_after_ms", 1e3 * p.hang.hang_after_s);
  if (!(hang_ms >= 0) || !std::isfinite(hang_ms)) throw ConfigError(sec.where("hang_after_ms") + ": must be >= 0 (0 = off)");
  p.hang.hang_after_s = hang_ms / 1e3;
  p.hang_watch = hang_ms > 0;
  p.capture_reads_sim_camera = root.sectionOr("capture").get<std::string>("backend", "sim") == "sim";
  p.frames_on_control = root.sectionOr("transport").get<std::string>("mode", "shm") != "inline";
  p.backoff_initial_s = sec.get<double>("backoff_initial_s", p.backoff_initial_s);
  if (!(p.backoff_initial_s >= 0) || !std::isfinite(p.backoff_initial_s))
    throw ConfigError(sec.where("backoff_initial_s") + ": must be >= 0");
  p.backoff_max_s = sec.get<double>("backoff_max_s", p.backoff_max_s);
  if (!(p.backoff_max_s >= p.backoff_initial_s) || !std::isfinite(p.backoff_max_s))
    throw ConfigError(sec.where("backoff_max_s") + ": must be >= backoff_initial_s");
  return p;
}

RecordingConfig parseRecording(const Config& root) {
  RecordingConfig r;
  const Config run = root.sectionOr("run");
  r.out_dir = run.get<std::string>("out", "");
  r.logger = run.get<std::string>("logger", r.logger);
  r.logger_nice = run.get<int>("logger_nice", r.logger_nice);
  if (r.logger_nice < -20 || r.logger_nice > 19) throw ConfigError(run.where("logger_nice") + ": must be in [-20, 19]");
  r.logger_queue = run.get<int>("logger_queue_capacity", r.logger_queue);
  if (r.logger_queue < 30)
    throw ConfigError(run.where("logger_queue_capacity") + ": must be at least 30 (LCM's own per-subscription queue)");
  r.rotation.split_mb = run.get<double>("logger_split_mb", 0.0);
  if (r.rotation.split_mb < 0) throw ConfigError(run.where("logger_split_mb") + ": must be >= 0 MB (0: one file)");
  r.rotation.rotate = run.get<int>("logger_rotate", 0);
  if (r.rotation.rotate < 0) throw ConfigError(run.where("logger_rotate") + ": must be >= 0 files (0: keep all)");
  if (run.has("logger_rotate") && !r.rotation.splits())
    throw ConfigError(run.where("logger_rotate") + ": needs run.logger_split_mb > 0 (lcm-logger rotates split files)");
  return r;
}

SupervisorConfig parseSupervisorConfig(const Config& root, const std::string& bin, const std::string& host) {
  SupervisorConfig c;
  c.services = parseServices(root, bin);
  c.policy = parsePolicy(root);
  c.policy.standby = parseStandby(root, c.services);
  c.recording = parseRecording(root);
  std::erase_if(c.services, [&](const ServiceSpec& s) { return !host.empty() && !s.host.empty() && s.host != host; });
  if (c.services.empty()) throw ConfigError(root.where("services") + ": no service for host '" + host + "'");
  return c;
}

}  // namespace stickies::supervision
