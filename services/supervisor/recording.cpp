#include "recording.h"

#include "util/log.h"

#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include <spdlog/spdlog.h>

#include "paths.h"
#include "support/event_log_merge.h"
#include "supervision/recording.h"

namespace fs = std::filesystem;
namespace stickies::supervisor {

std::string preparePublishCounts(const Config& root, const std::string& out_dir, std::vector<std::string>& sets) {
  std::string counts_dir = root.sectionOr("lcm").get<std::string>("publish_counts_dir", "");
  if (!counts_dir.empty() || out_dir.empty()) return counts_dir;
  counts_dir = (fs::absolute(out_dir) / "publish_counts").string();
  sets.push_back("lcm.publish_counts_dir=" + counts_dir);
  std::error_code ec;
  fs::remove_all(counts_dir, ec);  // the counts of an earlier run into the same folder
  fs::create_directories(counts_dir, ec);
  if (ec) throw std::runtime_error("cannot create '" + counts_dir + "': " + ec.message());
  return counts_dir;
}

bool Recording::start(const Config& root, const std::string& control_url, const std::string& bulk_url,
                      const std::vector<std::string>& group_urls, std::string* err, int* exit_code) {
  std::error_code ec;
  fs::create_directories(cfg_.out_dir, ec);
  if (ec) {
    *err = "cannot create run.out '" + cfg_.out_dir + "': " + ec.message();
    *exit_code = 2;
    return false;
  }
  std::ofstream(fs::path(cfg_.out_dir) / "config.yaml") << YAML::Dump(root.node()) << "\n";
  // The services write DIR/logs/NAME.log themselves (support/service_main.h); this is the supervisor's.
  std::string log_err;
  if (!logToFile((fs::path(cfg_.out_dir) / "logs" / "supervisor.log").string(), &log_err))
    spdlog::warn("supervisor: no log file in run.out: {}", log_err);
  // run.logger_queue_capacity: LCM queues at most 30 messages per
  // subscription between its receive thread and lcm_handle(), then drops
  // them silently; lcm-logger never raises that, so the preload module
  // (services/lcm_queue) gives its subscription a deeper queue.
  fs::path queue_module = fs::path(bin_) / ".." / "lib" / "libstickies-lcm-queue.so";  // the build tree
  if (!fs::exists(queue_module))
    queue_module = fs::path(bin_) / ".." / STICKIES_INSTALL_LIBDIR / "stickies" / "libstickies-lcm-queue.so";
  const bool have_module = fs::exists(queue_module);
  if (!have_module)
    spdlog::warn("supervisor: {} not found: lcm-logger keeps LCM's 30-message queue and may lose records under load",
                 queue_module.string());
  const char* preload = std::getenv("LD_PRELOAD");
  const auto commands = supervision::loggerCommands(findOnPath(cfg_.logger), control_url, bulk_url, cfg_.out_dir,
                                                    cfg_.rotation, group_urls);
  group_logs_ = group_urls.size();
  loggers_.reserve(commands.size());  // no reallocation moves a started process
  for (const supervision::Command& c : commands) {
    ChildProcess& l = loggers_.emplace_back(c.name, c.argv);
    // run.logger_nice: a logger scheduled sooner keeps its queue shorter.
    // Without CAP_SYS_NICE it runs at the supervisor's priority, and the
    // deeper queue is what keeps the log complete.
    l.setNice(cfg_.logger_nice);
    if (have_module) {
      l.setEnv("LD_PRELOAD", fs::weakly_canonical(queue_module).string() +
                                 (preload && *preload ? std::string(":") + preload : std::string()));
      l.setEnv("STICKIES_LCM_QUEUE_CAPACITY", std::to_string(cfg_.logger_queue));
    }
    if (!l.start(err)) {
      *exit_code = 1;
      return false;
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // loggers subscribed before anyone publishes
  return true;
}

void Recording::stop() {
  if (loggers_.empty()) return;
  // The last messages (the final status, the services' last words) are
  // still in flight or in the loggers' queues.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (auto& l : loggers_) {
    l.signalGroup(SIGINT);
    l.stop(3.0);
  }
  if (group_logs_ == 0 || cfg_.rotation.splits()) return;
  const fs::path dir(cfg_.out_dir);
  std::vector<std::string> logs{(dir / "loop.lcmlog").string()};
  for (size_t k = 0; k < group_logs_; ++k) logs.push_back((dir / supervision::groupLogName(k)).string());
  std::string err;
  if (!support::mergeEventLogs(logs, logs.front(), &err)) {
    spdlog::error("supervisor: the groups' logs are not merged into loop.lcmlog: {}", err);
    return;
  }
  for (size_t k = 1; k < logs.size(); ++k) fs::remove(logs[k]);
}

bool Recording::analyze(const std::vector<std::string>& config_paths, const std::vector<std::string>& sets, std::string* err) const {
  if (cfg_.rotation.splits()) {  // stickies-analyze reads one log file
    spdlog::info("supervisor: run.logger_split_mb: the log is split into several files; stickies-analyze not run");
    return true;
  }
  const supervision::Command c = supervision::analyzeCommand(bin_, cfg_.out_dir, config_paths, sets);
  ChildProcess analyzer(c.name, c.argv);
  if (!analyzer.start(err)) return false;
  while (!analyzer.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (!analyzer.exitedCleanly()) {
    *err = "stickies-analyze failed (" + analyzer.exitReason() + ")";
    return false;
  }
  return true;
}

}  // namespace stickies::supervisor
