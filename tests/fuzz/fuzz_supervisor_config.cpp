// The supervisor's config (common/supervision/supervisor_config.h): the
// service list, the restart policy and the recording keys, from YAML text.
// Invariant: the only failure is a ConfigError whose message starts with
// the file name; never another exception (yaml-cpp's BadConversion for a
// complex key or a map where a name belongs) or a crash.
#include "fuzz_support.h"
#include "supervision/supervisor_config.h"
#include "util/config.h"

namespace {
const std::string kFile = "fuzz.yaml";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stickies;
  fuzz::quietLogs();
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  try {
    const Config root = Config::parse(yaml, kFile);
    (void)supervision::parseSupervisorConfig(root, "/bin", "");
    (void)supervision::parseSupervisorConfig(root, "/bin", "vision");
  } catch (const ConfigError& e) {
    if (std::string(e.what()).rfind(kFile, 0) != 0) std::fprintf(stderr, "unnamed: %s\n", e.what());
    FUZZ_CHECK(std::string(e.what()).rfind(kFile, 0) == 0);
  }
  return 0;
}

std::vector<std::string> stickies::fuzz::seeds() {
  return {
      "",
      "services:\n  - {name: rig_sim, argv: ['${bin}/stickies-rig-sim'], main: true}\n"
      "  - {name: capture, argv: ['${bin}/stickies-capture'], restart: transient, host: vision,\n"
      "     startup_grace_s: 2, liveness_timeout_s: 0.5, shutdown_timeout_s: 1, cpu_affinity: [0, 1]}\n"
      "supervisor: {strategy: one_for_one, max_restarts: 3, period_s: 5, backoff_initial_s: 0.1,\n"
      "             backoff_max_s: 1, hang_inputs: 4, hang_after_ms: 20}\n"
      "run: {out: /tmp/x, logger_nice: 0, logger_queue_capacity: 100}\n",
      "services:\n  - {? [a, b]: 1, name: x, argv: [y]}\n",
      "services:\n  - {name: {a: 1}, argv: [y]}\n",
      "services:\n  - {name: x, argv: [[y]], main: maybe, cpu_affinity: [a]}\n",
      "services: [1, 2]\nsupervisor: {strategy: all_for_one, period_s: .nan}\n",
      "services:\n  - {name: x, argv: [y], enabled: false}\n",
  };
}
