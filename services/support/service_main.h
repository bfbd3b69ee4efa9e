#pragma once
// What every service's main() shares: the flags (--config, repeatable for
// layers, --set, --log-level,
// --help), loading the config with its overrides, SIGINT/SIGTERM as a stop
// request, and turning a ConfigError or a start-up failure into one clear
// line and a non-zero exit code instead of a crash.
//
//   int main(int argc, char** argv) {
//     return support::runService("controller", argc, argv, [](const support::ServiceContext& ctx) {
//       ...; while (!ctx.stopRequested()) lcm.handle(10); return 0; });
//   }
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "util/config.h"

namespace stickies::support {

struct ServiceContext {
  std::string name;          ///< service name (heartbeat, logs)
  std::vector<std::string> config_paths;  ///< --config, in order (later files override)
  std::vector<std::string> overrides;
  Config root;               ///< the loaded config with overrides applied
  bool stopRequested() const;
};

/// --print-config: the config as every process of the run sees it (the files
/// merged in order, then the --set overrides, run.instance applied) as YAML
/// on stdout; 0, or 2 with the error on stderr.
int printConfig(const std::vector<std::string>& paths, const std::vector<std::string>& overrides);

/// Exit codes: 0 done, 1 runtime failure, 2 bad command line or config.
int runService(const std::string& name, int argc, char** argv,
               const std::function<int(const ServiceContext&)>& body,
               const std::function<void(CLI::App&)>& extra_flags = {});

/// Loads the YAML `paths` as layers (util/config.h; none: built-in defaults
/// only) and applies "key=value" overrides in order.
Config loadConfig(const std::vector<std::string>& paths, const std::vector<std::string>& overrides);

/// Request a stop from inside the service (as SIGTERM would).
void requestStop();

}  // namespace stickies::support
