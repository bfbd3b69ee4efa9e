// stickies-supervisor: starts every service of a config as a child process
// (argv, never a shell), passes each the same --config and --set overrides,
// and stops them all, in reverse order, when the main service (the one with
// `main: true`, rig_sim in the sim configs) finishes or on SIGINT/SIGTERM.
// With run.out=DIR the run is self-contained: lcm-logger records the control
// URL into DIR/loop.lcmlog and the bulk URL into DIR/frames.lcmlog, the
// merged config goes to DIR/config.yaml, and stickies-analyze writes its
// report and pictures into DIR when the run ends.
//
// Restart policies, liveness and re-initialisation after loss: the
// supervisor issue (docs/ROADMAP in the README).
#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "child_process.h"
#include "support/lcm_node.h"
#include "support/service_main.h"
#include "util/log.h"

namespace fs = std::filesystem;
namespace stickies {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onSupervisorSignal(int) { g_stop.store(true); }

std::string selfDir() {
  char buf[PATH_MAX] = {};
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  return n > 0 ? fs::path(std::string(buf, static_cast<size_t>(n))).parent_path().string() : ".";
}

/// The absolute path of an executable name, searched on PATH (execv does not search).
std::string findOnPath(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= p.size()) {
    const size_t end = p.find(':', start);
    const std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const std::string cand = (dir.empty() ? "." : dir) + "/" + name;
    if (access(cand.c_str(), X_OK) == 0) return cand;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return name;
}

std::string expand(std::string s, const std::string& bin) {
  for (size_t pos; (pos = s.find("${bin}")) != std::string::npos;) s.replace(pos, 6, bin);
  return s;
}

struct ServiceSpec {
  std::string name;
  std::vector<std::string> argv;
  bool main = false;
  std::string host;  ///< "" = any host
};

std::vector<ServiceSpec> parseServices(const Config& root, const std::string& bin) {
  const YAML::Node list = root.node()["services"];
  if (!list || !list.IsSequence() || list.size() == 0)
    throw ConfigError(root.where("services") + ": expected a list of {name, argv} entries");
  std::vector<ServiceSpec> out;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = root.where("services[" + std::to_string(i) + "]");
    const YAML::Node e = list[i];
    if (!e.IsMap() || !e["name"] || !e["argv"] || !e["argv"].IsSequence() || e["argv"].size() == 0)
      throw ConfigError(where + ": expected {name: ..., argv: [binary, args...]}");
    if (e["enabled"] && !e["enabled"].as<bool>()) continue;
    ServiceSpec s;
    s.name = e["name"].as<std::string>();
    for (const auto& a : e["argv"]) s.argv.push_back(expand(a.as<std::string>(), bin));
    s.main = e["main"] && e["main"].as<bool>();
    if (e["host"]) s.host = e["host"].as<std::string>();
    for (const auto& kv : e) {
      const std::string k = kv.first.as<std::string>();
      if (k != "name" && k != "argv" && k != "main" && k != "enabled" && k != "host")
        throw ConfigError(where + "." + k + ": unknown key (expected name, argv, main, enabled, host)");
    }
    for (const ServiceSpec& o : out)
      if (o.name == s.name) throw ConfigError(where + ".name: duplicate service name '" + s.name + "'");
    out.push_back(std::move(s));
  }
  return out;
}

int runSupervisor(int argc, char** argv) {
  CLI::App app{"stickies supervisor: starts the services of a config and stops them together"};
  std::string config_path, level = "info", bin = selfDir();
  std::vector<std::string> sets;
  std::string host;
  bool analyze = true;
  app.add_option("--config", config_path, "YAML config (configs/sim.yaml)")->required();
  app.add_option("--set", sets, "override a config key: key.sub=value (repeatable; passed to every service)");
  app.add_option("--bin-dir", bin, "where the stickies binaries are (default: next to this one)");
  app.add_option("--log-level", level, "trace, debug, info, warn, error, off");
  app.add_option("--host", host, "run only the services whose `host` is this name (and those without a host)");
  app.add_flag("!--no-analyze", analyze, "with run.out: do not run stickies-analyze at the end");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  setupLogging(level, "supervisor");
  signal(SIGINT, onSupervisorSignal);
  signal(SIGTERM, onSupervisorSignal);
  signal(SIGPIPE, SIG_IGN);

  Config root;
  std::vector<ServiceSpec> specs;
  std::string out_dir;
  svc::LcmUrls urls;
  try {
    root = svc::loadConfig(config_path, sets);
    specs = parseServices(root, bin);
    std::erase_if(specs, [&](const ServiceSpec& s) { return !host.empty() && !s.host.empty() && s.host != host; });
    if (specs.empty()) throw ConfigError(root.where("services") + ": no service for host '" + host + "'");
    out_dir = root.sectionOr("run").get<std::string>("out", "");
    urls = svc::parseLcmUrls(root);
  } catch (const std::exception& e) {
    spdlog::error("supervisor: {}", e.what());
    return 2;
  }
  const std::string abs_config = fs::absolute(config_path).string();

  std::vector<supervise::ChildProcess> loggers, children;
  if (!out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) {
      spdlog::error("supervisor: cannot create run.out '{}': {}", out_dir, ec.message());
      return 2;
    }
    std::ofstream(fs::path(out_dir) / "config.yaml") << YAML::Dump(root.node()) << "\n";
    // -m: the default 100 MB of unwritten messages overflows with inline
    // frames on the control URL (123 MB/s at 400 Hz) on a loaded machine.
    const std::string logger = findOnPath(root.sectionOr("run").get<std::string>("logger", "lcm-logger"));
    loggers.emplace_back("logger", std::vector<std::string>{logger, "--lcm-url=" + urls.control, "-f", "-q", "-m", "4000",
                                                            (fs::path(out_dir) / "loop.lcmlog").string()});
    loggers.emplace_back("bulk_logger", std::vector<std::string>{logger, "--lcm-url=" + urls.bulk, "-f", "-q", "-m", "4000",
                                                                 (fs::path(out_dir) / "frames.lcmlog").string()});
    for (auto& l : loggers) {
      std::string err;
      if (!l.start(&err)) {
        spdlog::error("supervisor: {}", err);
        return 1;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // loggers subscribed before anyone publishes
  }

  for (const ServiceSpec& s : specs) {
    std::vector<std::string> a = s.argv;
    a.insert(a.end(), {"--config", abs_config, "--name", s.name, "--log-level", level});
    for (const std::string& o : sets) a.insert(a.end(), {"--set", o});
    children.emplace_back(s.name, a);
  }
  int rc = 0;
  size_t started = 0;
  for (auto& c : children) {
    std::string err;
    if (!c.start(&err)) {
      spdlog::error("supervisor: {}", err);
      rc = 1;
      break;
    }
    ++started;
    spdlog::info("supervisor: started {} (pid {})", c.name(), c.pid());
  }
  const auto isMain = [&](size_t i) { return specs[i].main; };
  std::vector<bool> reported(children.size(), false);
  bool main_done = false;
  const bool has_main = std::any_of(specs.begin(), specs.end(), [](const ServiceSpec& s) { return s.main; });
  if (!has_main) spdlog::info("supervisor: no main service on this host: running until SIGINT / SIGTERM");
  while (rc == 0 && !g_stop.load() && !main_done) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (size_t i = 0; i < started; ++i) {
      if (!children[i].poll() || reported[i]) continue;
      reported[i] = true;
      if (isMain(i)) {
        main_done = true;
        spdlog::info("supervisor: {} finished ({})", children[i].name(), children[i].exitReason());
        if (!children[i].exitedCleanly()) rc = 1;
      } else {
        spdlog::error("supervisor: {} exited ({}); restarts are not configured: stopping the run",
                      children[i].name(), children[i].exitReason());
        rc = 1;
      }
    }
  }
  for (size_t i = started; i-- > 0;) {
    const bool was_running = children[i].running();
    children[i].stop(3.0);
    if (was_running && !children[i].exitedCleanly() && !isMain(i))
      spdlog::warn("supervisor: {} stopped ({})", children[i].name(), children[i].exitReason());
  }
  for (auto& l : loggers) {
    l.signalGroup(SIGINT);
    l.stop(3.0);
  }
  if (!out_dir.empty() && analyze && main_done) {
    std::vector<std::string> a = {bin + "/stickies-analyze", (fs::path(out_dir) / "loop.lcmlog").string(),
                                  "--config", abs_config, "--out", out_dir};
    for (const std::string& o : sets) a.insert(a.end(), {"--set", o});
    supervise::ChildProcess analyzer("analyze", a);
    std::string err;
    if (!analyzer.start(&err)) {
      spdlog::error("supervisor: {}", err);
      return 1;
    }
    while (!analyzer.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!analyzer.exitedCleanly()) {
      spdlog::error("supervisor: stickies-analyze failed ({})", analyzer.exitReason());
      rc = rc ? rc : 1;
    }
  }
  return g_stop.load() && rc == 0 ? 130 : rc;
}

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) { return stickies::runSupervisor(argc, argv); }
