// stickies-supervisor: starts every service of a config as a child process
// (argv, never a shell), passes each the same --config files and --set overrides,
// and stops them all, in reverse order, when the main service (the one with
// `main: true`, rig_sim in the sim configs) finishes or on SIGINT/SIGTERM.
// With run.out=DIR the run is self-contained: lcm-logger records the control
// URL into DIR/loop.lcmlog and the bulk URL into DIR/frames.lcmlog, the
// merged config goes to DIR/config.yaml, and stickies-analyze writes its
// report and pictures into DIR when the run ends.
//
// In between it keeps the children alive (supervisor.h: restart policies,
// heartbeat liveness, rest_for_one / one_for_one, restart intensity with
// backoff and SAFE, status on STICKIES_SUPERVISOR; docs/loop.md,
// "Supervision"). One supervisor of the loop (supervisor.reinit.owner) also
// runs the re-initialisation after loss (reinit_driver.h); a failed re-init
// is SAFE. With --host, a lost host makes the others take re-init over or go
// SAFE (supervision/owner_failover.h).
//   stickies-supervisor --status    the live table of every supervisor
//   stickies-supervisor --reinit    ask the owner for a re-initialisation
//   stickies-supervisor --stop NAME / --start NAME / --restart NAME
//                                   one service of a running loop (a stopped
//                                   one stays stopped until started)
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "paths.h"
#include "recording.h"
#include "status_cli.h"
#include "stickies/supervisor_request_t.hpp"
#include "supervisor.h"
#include "systemd_notify.h"
#include "support/lcm_node.h"
#include "support/publish_counts.h"
#include "support/service_main.h"
#include "util/channels.h"
#include "util/log.h"
#include "stickies_version.h"

namespace fs = std::filesystem;
namespace stickies {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onSupervisorSignal(int) { g_stop.store(true); }

struct Options {
  std::string level = "info", bin = supervisor::selfDir(), host;
  std::vector<std::string> config_paths, sets, allowed_dirs;
  bool analyze = true, status = false, reinit = false, print_config = false;
  std::string start, stop, restart;  ///< a service of a running loop
};

/// --status, --reinit, --start/--stop/--restart: the URL and channels from --config, else the defaults.
int oneShot(const Options& o) {
  try {
    support::LcmUrls urls;
    Channels ch;
    if (!o.config_paths.empty()) {
      const Config root = support::loadConfig(o.config_paths, o.sets);
      urls = support::parseLcmUrls(root);
      ch = parseChannels(root);
    }
    if (o.reinit) return supervisor::requestReinit(urls.control, ch.mode_request);
    const auto request = [&](const std::string& name, int8_t action) {
      return supervisor::requestService(urls.control, ch.supervisor, ch.supervisor_request, o.host, name, action, 5.0);
    };
    if (!o.stop.empty()) return request(o.stop, supervisor_request_t::ACTION_STOP);
    if (!o.start.empty()) return request(o.start, supervisor_request_t::ACTION_START);
    if (!o.restart.empty()) return request(o.restart, supervisor_request_t::ACTION_RESTART);
    return supervisor::printStatus(urls.control, ch.supervisor, 1.0);
  } catch (const std::exception& e) {
    spdlog::error("supervisor: {}", e.what());
    return 2;
  }
}

int runLoop(Options o) {
  Config root;
  supervision::SupervisorConfig cfg;
  support::LcmUrls urls;
  Channels channels;
  std::optional<supervisor::ReinitSettings> reinit_settings;
  bool reinit_owner = false;
  try {
    root = support::loadConfig(o.config_paths, o.sets);
    cfg = supervision::parseSupervisorConfig(root, o.bin, o.host);
    channels = parseChannels(root);
    urls = support::parseLcmUrls(root);
    support::LcmEndpoint::setDefaultGroups(urls.control, urls.groups);
    // What every process publishes is counted (support/publish_counts.h), the supervisor's too.
    const std::string counts_dir = supervisor::preparePublishCounts(root, cfg.recording.out_dir, o.sets);
    support::PublishCounts::setProcessDefaults(counts_dir, "supervisor");
    const supervisor::ReinitSettings rs = supervisor::parseReinitSettings(root);
    if (rs.enabled) reinit_settings = rs;
    reinit_owner = rs.enabled && (rs.owner.empty() ? o.host.empty() : rs.owner == o.host);
  } catch (const std::exception& e) {
    spdlog::error("supervisor: {}", e.what());
    return 2;
  }
  std::vector<std::string> abs_configs;
  for (const std::string& p : o.config_paths) abs_configs.push_back(fs::absolute(p).string());
  std::unique_ptr<support::LcmEndpoint> lcm;
  try {
    lcm = std::make_unique<support::LcmEndpoint>(urls.control);
  } catch (const std::exception& e) {
    spdlog::error("supervisor: {}", e.what());
    return 1;
  }

  supervisor::Recording recording(cfg.recording, o.bin);
  if (recording.enabled()) {
    std::string err;
    int code = 1;
    std::vector<std::string> group_urls;
    for (const support::LcmGroup& g : urls.groups) group_urls.push_back(g.url);
    if (!recording.start(root, urls.control, urls.bulk, group_urls, &err, &code)) {
      spdlog::error("supervisor: {}", err);
      return code;
    }
  }
  std::vector<supervisor::Child> children;
  children.reserve(cfg.services.size());
  for (const supervision::ServiceSpec& s : cfg.services) {
    std::vector<std::string> a = s.argv;
    for (const std::string& p : abs_configs) a.insert(a.end(), {"--config", p});
    a.insert(a.end(), {"--name", s.name, "--log-level", o.level});
    for (const std::string& set : o.sets) a.insert(a.end(), {"--set", set});
    children.emplace_back(s, supervisor::ChildProcess(s.name, a));
  }
  supervisor::Supervisor sup(children, cfg.policy, channels, *lcm, o.host.empty() ? support::hostName() : o.host,
                            reinit_settings, reinit_owner);
  // One host of several: the time stamps of the others need their offsets, and a lost host its failover.
  if (!o.host.empty()) {
    sup.enableClockSync();
    sup.enableFailover();
  }
  int rc = 1;
  if (sup.startAll()) {
    supervisor::notifySystemd("READY=1");
    const supervisor::SystemdWatchdog watchdog(urls.control, channels.supervisor);
    rc = sup.run(g_stop);
  }
  supervisor::notifySystemd("STOPPING=1");
  sup.stopAll();
  recording.stop();
  if (sup.safe()) spdlog::error("supervisor: exit {} (SAFE)", rc);
  if (recording.enabled() && o.analyze && sup.mainDone()) {
    std::string err;
    if (!recording.analyze(abs_configs, o.sets, &err)) {
      spdlog::error("supervisor: {}", err);
      rc = rc ? rc : 1;
    }
  }
  return g_stop.load() && rc == 0 ? 130 : rc;
}

int runSupervisor(int argc, char** argv) {
  CLI::App app{"stickies supervisor: starts the services of a config, keeps them alive, stops them together"};
  Options o;
  app.add_option("--config", o.config_paths, "YAML config (configs/sim.yaml); repeatable: later files override earlier ones")
      ->allow_extra_args(false);  // one file per --config: a value after it is not another layer
  app.add_option("--allowed-config-dir", o.allowed_dirs,
                 "refuse a --config outside this folder (repeatable; symbolic links and .. resolved first)");
  app.add_option("--set", o.sets, "override a config key: key.sub=value (repeatable; passed to every service)");
  app.add_option("--bin-dir", o.bin, "where the stickies binaries are (default: next to this one)");
  app.add_option("--log-level", o.level, "trace, debug, info, warn, error, off");
  app.add_option("--host", o.host, "run only the services whose `host` is this name (and those without a host)");
  app.add_flag("!--no-analyze", o.analyze, "with run.out: do not run stickies-analyze at the end");
  app.add_flag("--reinit", o.reinit, "ask the supervisor that owns re-initialisation for one now (URL from --config, else the default)");
  app.add_flag("--status", o.status, "listen for a second on STICKIES_SUPERVISOR and print the live table (no --config: default URL)");
  app.add_flag("--print-config", o.print_config, "print the effective config (files merged, --set overrides, run.instance) and exit");
  app.add_option("--stop", o.stop, "stop this service of a running loop; it stays stopped until --start (with --host: on that host)");
  app.add_option("--start", o.start, "start this stopped service of a running loop");
  app.add_option("--restart", o.restart, "restart this service of a running loop now");
  app.set_version_flag("--version", "stickies-supervisor " STICKIES_VERSION);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  setupLogging(o.level, "supervisor");
  for (const std::string& path : o.allowed_dirs.empty() ? std::vector<std::string>{} : o.config_paths) {
    std::string why;
    if (!supervisor::configPathAllowed(path, o.allowed_dirs, &why)) {
      spdlog::error("supervisor: {}", why);
      return 2;
    }
  }
  if (o.print_config) return support::printConfig(o.config_paths, o.sets);
  if (o.status || o.reinit || !o.stop.empty() || !o.start.empty() || !o.restart.empty()) return oneShot(o);
  if (o.config_paths.empty()) {
    spdlog::error("supervisor: --config is required (or --status)");
    return 2;
  }
  signal(SIGINT, onSupervisorSignal);
  signal(SIGTERM, onSupervisorSignal);
  signal(SIGPIPE, SIG_IGN);
  return runLoop(std::move(o));
}

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) { return stickies::runSupervisor(argc, argv); }
