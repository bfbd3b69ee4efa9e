// stickies-config: the value of config keys as every service resolves them
// (the file, then --set in order, with the keys run.instance derives), one a
// line (a key run.instance derives: its built-in default when the config
// has none), so that scripts use the same ports and shm names as the loop they
// start without deriving them a second time.
//   stickies-config --config configs/sim.yaml --set run.instance=3 lcm.url transport.ring
// Exit 2 (and a message naming the file and the key) for a bad config or a
// key that is missing or not a plain value.
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "stickies_version.h"
#include "util/config.h"
#include "util/run_instance.h"

namespace {

/// The key's value; a key of run.instance's the config does not have is its built-in default.
std::string value(const stickies::Config& c, const std::string& key) {
  if (!c.has(key))
    for (const stickies::InstanceKey& k : stickies::instanceKeys())
      if (key == k.key) return k.instance0;
  return c.get<std::string>(key);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stickies-config: print config values as the services resolve them (run.instance included)"};
  std::vector<std::string> config_paths, overrides, keys;
  app.set_version_flag("--version", "stickies-config " STICKIES_VERSION);
  app.add_option("--config", config_paths,
                 "YAML config (configs/sim.yaml); repeatable: later files override; none: the built-in defaults only")
      ->allow_extra_args(false);
  app.add_option("--set", overrides, "override a config key: key.sub=value (repeatable)")->allow_extra_args(false);
  app.add_option("keys", keys, "dotted keys to print, one a line")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    stickies::Config c =
        config_paths.empty() ? stickies::Config::parse("{}", "<no config>") : stickies::Config::load(config_paths);
    for (const std::string& o : overrides) c.applyOverride(o);
    for (const std::string& k : keys) std::printf("%s\n", value(c, k).c_str());
  } catch (const stickies::ConfigError& e) {
    std::fprintf(stderr, "stickies-config: %s\n", e.what());
    return 2;
  }
  return 0;
}
