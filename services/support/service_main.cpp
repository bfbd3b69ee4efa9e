#include "support/service_main.h"
#include "util/realtime_policy.h"

#include "support/lcm_node.h"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <csignal>
#include <cstring>

#include <algorithm>
#include <atomic>
#include <exception>
#include <cstdio>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "stickies_version.h"
#include "util/log.h"

namespace stickies::support {
namespace {
std::atomic<bool> g_stop{false};
extern "C" void onServiceSignal(int) { g_stop.store(true); }
}  // namespace

/// realtime.priority (SCHED_FIFO, util/realtime_policy.h: real time only
/// unless realtime.lockstep) and realtime.mlockall: used when permitted, a
/// warning when not (an unprivileged user without RLIMIT_RTPRIO /
/// RLIMIT_MEMLOCK). realtime.services: the service names that apply them
/// (default: every service started with this config).
static void applyRealtime(const Config& root, const std::string& name) {
  const Config rt = root.sectionOr("realtime");
  const auto only = rt.get<std::vector<std::string>>("services", {});
  const bool listed = only.empty() || std::find(only.begin(), only.end(), name) != only.end();
  const int prio = fifoPriority(root, name);
  const bool lock = listed && rt.get<bool>("mlockall", false);
  if (prio > 0) {
    sched_param sp{};
    sp.sched_priority = prio;
    // Without RESET_ON_FORK: the threads made later (LCM's receive thread,
    // OpenCV's pool) inherit the priority; with it they ran SCHED_OTHER and
    // the FIFO main thread waited for them behind every other process.
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
      spdlog::warn("{}: SCHED_FIFO {} not permitted ({}); normal scheduling", name, prio, std::strerror(errno));
  }
  if (lock && mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    spdlog::warn("{}: mlockall not permitted ({}); pages may fault", name, std::strerror(errno));
}

bool ServiceContext::stopRequested() const { return g_stop.load(std::memory_order_relaxed); }
void requestStop() { g_stop.store(true); }

Config loadConfig(const std::vector<std::string>& paths, const std::vector<std::string>& overrides) {
  Config c = paths.empty() ? Config::parse("{}", "<no config>") : Config::load(paths);
  for (const std::string& o : overrides) c.applyOverride(o);
  return c;
}

int printConfig(const std::vector<std::string>& paths, const std::vector<std::string>& overrides) {
  try {
    std::printf("%s\n", YAML::Dump(loadConfig(paths, overrides).node()).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}

int runService(const std::string& name, int argc, char** argv, const std::function<int(const ServiceContext&)>& body,
               const std::function<void(CLI::App&)>& extra_flags) {
  CLI::App app{"stickies " + name + " (see README.md and configs/sim.yaml)"};
  ServiceContext ctx;
  ctx.name = name;
  std::string level = "info";
  app.add_option("--config", ctx.config_paths, "YAML config (configs/sim.yaml); repeatable: later files override earlier ones")
      ->allow_extra_args(false);  // one file per --config: a value after it is not another layer
  app.add_option("--set", ctx.overrides, "override a config key: key.sub=value (repeatable)");
  app.add_option("--log-level", level, "trace, debug, info, warn, error, off");
  app.add_option("--name", ctx.name, "service name in heartbeats and logs");
  bool print_config = false, standby = false;
  app.add_flag("--standby", standby,
               "start as a warm spare: load, then wait for SIGUSR1 before running (the supervisor's supervisor.standby)");
  app.add_flag("--print-config", print_config, "print the effective config (files merged, --set overrides, run.instance) and exit");
  // Named as installed (stickies-rig-sim), not by service name (rig_sim).
  const std::string program = argc > 0 ? std::filesystem::path(argv[0]).filename().string() : "stickies " + name;
  app.set_version_flag("--version", program + " " STICKIES_VERSION);
  if (extra_flags) extra_flags(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!setupLogging(level, ctx.name)) spdlog::warn("unknown log level '{}', using info", level);
  std::signal(SIGINT, onServiceSignal);
  std::signal(SIGTERM, onServiceSignal);
  std::signal(SIGPIPE, SIG_IGN);
  if (print_config) return printConfig(ctx.config_paths, ctx.overrides);
  try {
    ctx.root = loadConfig(ctx.config_paths, ctx.overrides);
    // run.out: the run's folder holds every service's log too (DIR/logs/NAME.log).
    const std::string out = ctx.root.sectionOr("run").get<std::string>("out", "");
    std::string log_err;
    if (!out.empty() && !logToFile((std::filesystem::path(out) / "logs" / (ctx.name + ".log")).string(), &log_err))
      spdlog::warn("{}: no log file in run.out: {}", ctx.name, log_err);
    // heartbeat.period_s: how often every service says it is alive (the
    // supervisor's liveness_timeout_s must be a few periods).
    const Config hb = ctx.root.sectionOr("heartbeat");
    const double period = hb.get<double>("period_s", 0.5);
    if (!(period >= 0.001 && period <= 10)) throw ConfigError(hb.where("period_s") + ": must be in [0.001, 10] s");
    Heartbeat::setDefaultPeriod(period);
    const LcmUrls urls = parseLcmUrls(ctx.root);
    LcmEndpoint::setDefaultLocalBus(urls.local_bus);
    LcmEndpoint::setDefaultGroups(urls.control, urls.groups);
    applyRealtime(ctx.root, ctx.name);
    // scripts/soak: injected faults (off unless faults.enabled) and publish counts.
    faults::configure(ctx.root);
    PublishCounts::setProcessDefaults(ctx.root.sectionOr("lcm").get<std::string>("publish_counts_dir", ""), ctx.name);
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", ctx.name, e.what());
    return 2;
  }
  // A spare runs its body up to its first use of LCM and waits there (lcm_node.h).
  if (standby) LcmEndpoint::holdUntilPromoted(ctx.name);
  try {
    return body(ctx);
  } catch (const ConfigError& e) {
    spdlog::error("{}: config: {}", ctx.name, e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", ctx.name, e.what());
    return 1;
  }
}

}  // namespace stickies::support
