// The supervisor's config parser (common/supervision/supervisor_config.h):
// values, defaults, and an error naming the file and the key for each bad input.
#include <gtest/gtest.h>

#include "supervision/supervisor_config.h"

namespace stickies::supervision {
namespace {

SupervisorConfig parse(const std::string& yaml, const std::string& host = "") {
  return parseSupervisorConfig(Config::parse(yaml, "sup.yaml"), "/opt/bin", host);
}

std::string errorOf(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not a ConfigError: ") + e.what();
  }
  return "no error";
}

const char* kTwo =
    "services:\n"
    "  - {name: rig_sim, argv: ['${bin}/stickies-rig-sim', --x], main: true}\n"
    "  - {name: capture, argv: ['${bin}/stickies-capture'], restart: transient, host: vision,\n"
    "     startup_grace_s: 2, liveness_timeout_s: 0.5, shutdown_timeout_s: 1, cpu_affinity: [0, 1]}\n";

TEST(SupervisorConfig, ServicesWithDefaultsAndBinExpanded) {
  const SupervisorConfig c = parse(std::string(kTwo) + "supervisor: {liveness_timeout_s: 0.25}\n");
  ASSERT_EQ(c.services.size(), 2u);
  EXPECT_EQ(c.services[0].argv, (std::vector<std::string>{"/opt/bin/stickies-rig-sim", "--x"}));
  EXPECT_TRUE(c.services[0].main);
  EXPECT_EQ(c.services[0].restart, RestartKind::kPermanent);
  EXPECT_DOUBLE_EQ(c.services[0].liveness_timeout_s, 0.25);  // supervisor's default
  EXPECT_DOUBLE_EQ(c.services[0].startup_grace_s, 3.0);
  EXPECT_EQ(c.services[1].restart, RestartKind::kTransient);
  EXPECT_EQ(c.services[1].host, "vision");
  EXPECT_DOUBLE_EQ(c.services[1].liveness_timeout_s, 0.5);  // its own wins
  EXPECT_DOUBLE_EQ(c.services[1].shutdown_timeout_s, 1.0);
  EXPECT_EQ(c.services[1].cpus, (std::vector<int>{0, 1}));
}

TEST(SupervisorConfig, HostSelectsItsServicesAndTheUnplacedOnes) {
  EXPECT_EQ(parse(kTwo, "vision").services.size(), 2u);
  const SupervisorConfig rig = parse(kTwo, "rig");
  ASSERT_EQ(rig.services.size(), 1u);
  EXPECT_EQ(rig.services[0].name, "rig_sim");
  EXPECT_NE(errorOf("services:\n  - {name: a, argv: [b], host: h1}\n").find("no error"), std::string::npos);
  try {
    parse("services:\n  - {name: a, argv: [b], host: h1}\n", "h2");
    FAIL() << "expected an error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sup.yaml: services: no service for host 'h2'"), std::string::npos);
  }
}

TEST(SupervisorConfig, EachServiceKnowsItsUpstreamOnAnyHost) {
  const char* three =
      "services:\n"
      "  - {name: capture, argv: [a], host: rig}\n"
      "  - {name: tracker, argv: [b], host: vision}\n"
      "  - {name: off, argv: [x], enabled: false}\n"
      "  - {name: controller, argv: [c], host: rig}\n";
  const SupervisorConfig rig = parse(three, "rig");
  ASSERT_EQ(rig.services.size(), 2u);
  EXPECT_EQ(rig.services[0].upstream, "");
  // The child before it here is capture, but its upstream is the other host's tracker.
  EXPECT_EQ(rig.services[1].upstream, "tracker");
  const SupervisorConfig vision = parse(three, "vision");
  ASSERT_EQ(vision.services.size(), 1u);
  EXPECT_EQ(vision.services[0].upstream, "capture");
}

TEST(SupervisorConfig, DisabledServicesAreLeftOut) {
  const SupervisorConfig c = parse("services:\n  - {name: a, argv: [b]}\n  - {name: c, argv: [d], enabled: false}\n");
  ASSERT_EQ(c.services.size(), 1u);
  EXPECT_EQ(c.services[0].name, "a");
}

TEST(SupervisorConfig, PolicyAndRecording) {
  const SupervisorConfig c = parse(std::string(kTwo) +
                                   "supervisor: {strategy: one_for_one, max_restarts: 3, period_s: 5,\n"
                                   "             backoff_initial_s: 0.1, backoff_max_s: 1, hang_after_ms: 0}\n"
                                   "capture: {backend: aravis}\n"
                                   "run: {out: /tmp/r, logger_nice: 0, logger_queue_capacity: 100}\n");
  EXPECT_FALSE(c.policy.rest_for_one);
  EXPECT_EQ(c.policy.max_restarts, 3);
  EXPECT_DOUBLE_EQ(c.policy.period_s, 5);
  EXPECT_DOUBLE_EQ(c.policy.backoff_initial_s, 0.1);
  EXPECT_FALSE(c.policy.hang_watch);
  EXPECT_FALSE(c.policy.capture_reads_sim_camera);
  EXPECT_EQ(c.recording.out_dir, "/tmp/r");
  EXPECT_EQ(c.recording.logger_nice, 0);
  EXPECT_EQ(c.recording.logger_queue, 100);
  const SupervisorConfig d = parse(kTwo);
  EXPECT_TRUE(d.policy.rest_for_one);
  EXPECT_TRUE(d.policy.hang_watch);
  EXPECT_DOUBLE_EQ(d.policy.hang.hang_after_s, 0.03);
  EXPECT_TRUE(d.recording.out_dir.empty());
}

TEST(SupervisorConfig, StandbyTrueMeansThePipelineServicesPresentAListNamesThem) {
  const std::string svc =
      "services:\n  - {name: rig_sim, argv: [r], main: true}\n  - {name: capture, argv: [c]}\n"
      "  - {name: controller, argv: [k]}\n  - {name: extra, argv: [e]}\n";
  EXPECT_TRUE(parse(svc).policy.standby.empty());  // off by default
  EXPECT_TRUE(parse(svc + "supervisor: {standby: false}\n").policy.standby.empty());
  EXPECT_EQ(parse(svc + "supervisor: {standby: true}\n").policy.standby,
            (std::vector<std::string>{"capture", "controller"}));
  EXPECT_EQ(parse(svc + "supervisor: {standby: [extra, capture, extra]}\n").policy.standby,
            (std::vector<std::string>{"extra", "capture"}));
  // A hardware backend opens its device in the constructors: no spare of it.
  EXPECT_EQ(parse(svc + "capture: {backend: aravis}\nsupervisor: {standby: true}\n").policy.standby,
            (std::vector<std::string>{"controller"}));
}

TEST(SupervisorConfig, EveryBadInputNamesFileAndKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "sup.yaml: services: expected a list"},
      {"services: []\n", "sup.yaml: services: expected a list"},
      {"services: [1]\n", "sup.yaml: services[0]: expected a map"},
      {"services:\n  - {name: a}\n", "sup.yaml: services[0]: expected {name"},
      {"services:\n  - {name: a, argv: [b], restarts: 1}\n", "sup.yaml: services[0].restarts: unknown key"},
      // A complex key: yaml-cpp's BadConversion used to escape, naming no file.
      {"services:\n  - {? [x, y]: 1, name: a, argv: [b]}\n", "sup.yaml: services[0]: a key must be a plain name"},
      {"services:\n  - {name: {x: 1}, argv: [b]}\n", "sup.yaml: services[0].name:"},
      {"services:\n  - {name: a, argv: [[b]]}\n", "sup.yaml: services[0].argv[0]: expected a string"},
      {"services:\n  - {name: a, argv: []}\n", "sup.yaml: services[0].argv: expected [binary"},
      {"services:\n  - {name: a, argv: [b], main: maybe}\n", "sup.yaml: services[0].main:"},
      {"services:\n  - {name: a, argv: [b], restart: always}\n", "sup.yaml: services[0].restart: 'always'"},
      {"services:\n  - {name: a, argv: [b], shutdown_timeout_s: 0}\n", "sup.yaml: services[0].shutdown_timeout_s: must be > 0"},
      {"services:\n  - {name: a, argv: [b], liveness_timeout_s: -1}\n", "sup.yaml: services[0].liveness_timeout_s: must be >= 0"},
      {"services:\n  - {name: a, argv: [b], cpu_affinity: [-1]}\n", "sup.yaml: services[0].cpu_affinity: CPU numbers"},
      {"services:\n  - {name: a, argv: [b]}\n  - {name: a, argv: [c]}\n", "sup.yaml: services[1].name: duplicate"},
      {"services:\n  - {name: a, argv: [b]}\nsupervisor: {strategy: all_for_one}\n", "sup.yaml: supervisor.strategy: 'all_for_one'"},
      {"services:\n  - {name: a, argv: [b]}\nsupervisor: {period_s: .nan}\n", "sup.yaml: supervisor.period_s:"},
      {"services:\n  - {name: a, argv: [b]}\nsupervisor: {backoff_initial_s: 3}\n", "sup.yaml: supervisor.backoff_max_s"},
      {"services:\n  - {name: a, argv: [b]}\nsupervisor: {typo: 1}\n", "sup.yaml: supervisor.typo: unknown key"},
      {"services:\n  - {name: a, argv: [b]}\nsupervisor: {standby: maybe}\n", "sup.yaml: supervisor.standby: expected true, false or a list"},
      {"services:\n  - {name: a, argv: [b]}\nsupervisor: {standby: {a: 1}}\n", "sup.yaml: supervisor.standby: expected true, false or a list"},
      {"services:\n  - {name: a, argv: [b]}\nsupervisor: {standby: [nosuch]}\n", "sup.yaml: supervisor.standby: 'nosuch' is not"},
      {"services:\n  - {name: a, argv: [b], main: true}\nsupervisor: {standby: [a]}\n", "sup.yaml: supervisor.standby: 'a' is the main service"},
      {"services:\n  - {name: projector, argv: [b]}\nprojector: {backend: usb}\nsupervisor: {standby: [projector]}\n",
       "sup.yaml: supervisor.standby: 'projector' opens its device (projector.backend usb)"},
      {"services:\n  - {name: a, argv: [b]}\nrun: {logger_nice: 30}\n", "sup.yaml: run.logger_nice: must be in [-20, 19]"},
      {"services:\n  - {name: a, argv: [b]}\nrun: {logger_queue_capacity: 5}\n", "sup.yaml: run.logger_queue_capacity"},
  };
  for (const auto& [yaml, want] : cases) EXPECT_NE(errorOf(yaml).find(want), std::string::npos) << yaml << "\n  got: " << errorOf(yaml);
}

}  // namespace
}  // namespace stickies::supervision
