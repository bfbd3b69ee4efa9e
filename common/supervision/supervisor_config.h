#pragma once
// The supervisor's configuration: the services it runs, its restart policy
// and what it records (docs/loop.md, "Supervision").
//
//   services:                      # in start order; stopped in reverse
//     - {name: rig_sim, argv: ["${bin}/stickies-rig-sim"], main: true}
//     - {name: capture, argv: [...], restart: permanent, host: vision,
//        startup_grace_s: 3, liveness_timeout_s: 1, shutdown_timeout_s: 2,
//        cpu_affinity: [1], enabled: true}
//   supervisor: {strategy: rest_for_one, max_restarts: 5, period_s: 10,
//                backoff_initial_s: 0.05, backoff_max_s: 2, resume: true,
//                liveness_timeout_s: 1, startup_grace_s: 3,
//                hang_inputs: 8, hang_after_ms: 30, standby: false, reinit: {...}}
//     standby: true = a warm spare of each pipeline service in `services:`
//     (capture, surface_tracker, fiducial_tracker, controller, projector);
//     a list of names = of those services (each must be in `services:`)
//   run: {out: DIR, logger: lcm-logger, logger_nice: -10, logger_queue_capacity: 65536}
//
// Every failure is a ConfigError naming the file and the key; nothing else
// escapes (tests/fuzz, fuzz.supervisor_config).
#include <string>
#include <vector>

#include "supervision/progress_watch.h"
#include "supervision/recording.h"
#include "util/config.h"

namespace stickies::supervision {

/// What happens when a child exits (Erlang/OTP's restart types).
enum class RestartKind : uint8_t {
  kPermanent,  ///< always restarted
  kTransient,  ///< restarted after a failure, not after a clean exit
  kTemporary,  ///< never restarted: its exit stops the run
};

struct ServiceSpec {
  std::string name;
  std::vector<std::string> argv;  ///< argv[0] is the program; "${bin}" expanded
  bool main = false;              ///< the run ends when it ends
  std::string host;               ///< "" = any host
  /// The service before it in `services:` (any host), "" for the first: its
  /// upstream for the progress rule, which applies only when the upstream is
  /// a child of the same supervisor (a remote upstream's liveness is its
  /// own supervisor's business).
  std::string upstream;
  RestartKind restart = RestartKind::kPermanent;
  double startup_grace_s = 3.0;     ///< no liveness rule applies before, s
  double liveness_timeout_s = 1.0;  ///< 0 = liveness off, s
  double shutdown_timeout_s = 2.0;  ///< SIGTERM, then SIGKILL after this, s
  std::vector<int> cpus;            ///< affinity; empty = inherit
};

struct SupervisorPolicy {
  bool rest_for_one = true;  ///< a failed child also restarts the ones after it; else one_for_one
  int max_restarts = 5;      ///< failures tolerated within period_s before SAFE
  double period_s = 10.0;
  double backoff_initial_s = 0.05;  ///< first restart delay; doubles per failure in the period
  double backoff_max_s = 2.0;
  bool resume = true;  ///< republish templates and the last poses to a restarted child
  /// Frame-rate hang detection (progress_watch.h); hang_watch false = off.
  ProgressWatchConfig hang{};
  bool hang_watch = true;
  /// capture answers STICKIES_SIM_CAMERA only with capture.backend: sim.
  bool capture_reads_sim_camera = true;
  /// STICKIES_FRAME is on the control URL (transport.mode shm). Inline
  /// frames travel on the bulk URL, which the supervisor does not hear.
  bool frames_on_control = true;
  /// Services kept with a warm spare (standby_policy.h); empty = standby off.
  std::vector<std::string> standby;
};

/// run.*: where the run is recorded and how the loggers are run.
struct RecordingConfig {
  std::string out_dir;           ///< "" = no recording
  std::string logger = "lcm-logger";
  int logger_nice = -10;         ///< [-20, 19]; lowering it needs CAP_SYS_NICE
  int logger_queue = 65536;      ///< LCM per-subscription queue of the loggers, >= 30
  LoggerRotation rotation;       ///< run.logger_split_mb (MB, > 0) and run.logger_rotate (files, >= 0)
};

struct SupervisorConfig {
  std::vector<ServiceSpec> services;  ///< only those for `host` (and those without a host)
  SupervisorPolicy policy;
  RecordingConfig recording;
};

/// `bin` replaces "${bin}" in argv; `host` ("" = all) selects the services.
/// Throws ConfigError when no service is left for `host`.
SupervisorConfig parseSupervisorConfig(const Config& root, const std::string& bin, const std::string& host);

std::vector<ServiceSpec> parseServices(const Config& root, const std::string& bin);
SupervisorPolicy parsePolicy(const Config& root);
RecordingConfig parseRecording(const Config& root);

}  // namespace stickies::supervision
