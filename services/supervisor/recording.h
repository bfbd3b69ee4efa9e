#pragma once
// A recorded run (run.out=DIR): the folder, the merged config, the
// supervisor's log (DIR/logs/supervisor.log; each service writes its own
// DIR/logs/NAME.log), the lcm-loggers around the services (one per URL), and
// stickies-analyze after them (commands: common/supervision/recording.h).
#include <optional>
#include <string>
#include <vector>

#include "child_process.h"
#include "supervision/supervisor_config.h"
#include "util/config.h"

namespace stickies::supervisor {

/// With run.out and no lcm.publish_counts_dir, every process counts what it
/// publishes into DIR/publish_counts (emptied first), so that
/// stickies-analyze can say how many records the log misses per channel;
/// the override is appended to `sets`. Returns the folder ("" = none).
/// Throws when the folder cannot be made.
std::string preparePublishCounts(const Config& root, const std::string& out_dir, std::vector<std::string>& sets);

class Recording {
 public:
  /// `bin`: where the stickies binaries are (the LCM queue module is found from there).
  Recording(supervision::RecordingConfig cfg, std::string bin) : cfg_(std::move(cfg)), bin_(std::move(bin)) {}

  bool enabled() const { return !cfg_.out_dir.empty(); }
  /// Makes DIR, writes DIR/config.yaml and starts the loggers, then gives
  /// them time to subscribe before anyone publishes. False with `err` set
  /// (`exit_code` 2 for a folder that cannot be made, 1 for a logger that cannot start).
  /// `group_urls`: lcm.groups' URLs, one more logger each.
  bool start(const Config& root, const std::string& control_url, const std::string& bulk_url,
             const std::vector<std::string>& group_urls, std::string* err, int* exit_code);
  /// Lets the loggers write what is still in flight, then stops them, and
  /// merges the groups' logs into loop.lcmlog (not a split log's: they stay
  /// DIR/loop.gK.lcmlog*).
  void stop();
  /// Runs stickies-analyze over the log (not over a split one:
  /// run.logger_split_mb); false with `err` when it cannot start or fails.
  bool analyze(const std::vector<std::string>& config_paths, const std::vector<std::string>& sets, std::string* err) const;

 private:
  supervision::RecordingConfig cfg_;
  std::string bin_;
  std::vector<ChildProcess> loggers_;
  size_t group_logs_ = 0;
};

}  // namespace stickies::supervisor
