#include "support/service_main.h"

#include <csignal>

#include <atomic>
#include <exception>

#include <spdlog/spdlog.h>

#include "util/log.h"

namespace stickies::svc {
namespace {
std::atomic<bool> g_stop{false};
extern "C" void onServiceSignal(int) { g_stop.store(true); }
}  // namespace

bool ServiceContext::stopRequested() const { return g_stop.load(std::memory_order_relaxed); }
void requestStop() { g_stop.store(true); }

Config loadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  Config c = path.empty() ? Config::parse("{}", "<no config>") : Config::load(path);
  for (const std::string& o : overrides) c.applyOverride(o);
  return c;
}

int runService(const std::string& name, int argc, char** argv, const std::function<int(const ServiceContext&)>& body,
               const std::function<void(CLI::App&)>& extra_flags) {
  CLI::App app{"stickies " + name + " (see README.md and configs/sim.yaml)"};
  ServiceContext ctx;
  ctx.name = name;
  std::string level = "info";
  app.add_option("--config", ctx.config_path, "YAML config (configs/sim.yaml)");
  app.add_option("--set", ctx.overrides, "override a config key: key.sub=value (repeatable)");
  app.add_option("--log-level", level, "trace, debug, info, warn, error, off");
  app.add_option("--name", ctx.name, "service name in heartbeats and logs");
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
  try {
    ctx.root = loadConfig(ctx.config_path, ctx.overrides);
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", ctx.name, e.what());
    return 2;
  }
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

}  // namespace stickies::svc
