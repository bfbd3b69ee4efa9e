// stickies-analyze: the closed loop's report from an lcm-logger log (or the
// live loop): frame counts, alignment / visual / tracking RMS, per-stage
// latency, gaps, initialisation, message counts; frames.csv, the observer
// video and snapshots; then scripts/plot_loop.py draws the figures.
#include <atomic>
#include <csignal>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "loop_analysis.h"
#include "sources.h"
#include "support/lcm_node.h"
#include "util/channels.h"
#include "util/config.h"
#include "util/log.h"
#include "stickies_version.h"

#ifndef STICKIES_SOURCE_DIR
#define STICKIES_SOURCE_DIR "."
#endif

extern char** environ;

namespace fs = std::filesystem;
using namespace stickies;

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

/// The figure script: the installed tree's (<prefix>/bin/../share/stickies/scripts)
/// when this binary is installed, else the source tree's (a build tree's binary).
std::string defaultPlotScript() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = self.parent_path().parent_path() / "share/stickies/scripts/plot_loop.py";
    if (fs::exists(installed, ec)) return installed.lexically_normal().string();
  }
  return std::string(STICKIES_SOURCE_DIR) + "/scripts/plot_loop.py";
}

/// Runs `python script dir`; a failure is a warning.
void runPlot(const std::string& python, const std::string& script, const fs::path& dir) {
  if (!fs::exists(script)) {
    spdlog::warn("plot script {} not found: no figures", script);
    return;
  }
  std::vector<std::string> args = {python, script, dir.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (rc != 0) {
    spdlog::warn("cannot run {} ({}): no figures", python, std::strerror(rc));
    return;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    spdlog::warn("{} {} failed (status {}): figures missing", python, script,
                 WIFEXITED(status) ? WEXITSTATUS(status) : -1);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "stickies-analyze: report of a closed-loop run from an lcm-logger log (or live): counts, alignment and "
      "tracking RMS, latency per stage, gaps; report.json, frames.csv, observer video, snapshots, figures"};
  std::string log_path, frames_path, out_dir, log_level = "info";
  std::vector<std::string> config_paths;
  std::string plot_script = defaultPlotScript(), python = "/usr/bin/python3";
  std::vector<std::string> overrides;
  bool live = false, no_plot = false, fail_if_not_ok = false;
  analyze::LiveOptions lo;
  analyze::Options opt;
  app.add_option("LOG", log_path, "lcm-logger log of the control URL")->check(CLI::ExistingFile);
  app.add_option("--frames", frames_path,
                 "log of the bulk URL (STICKIES_OBSERVER, STICKIES_FRAME_RECORD); default: frames.lcmlog next to LOG")
      ->check(CLI::ExistingFile);
  app.add_option("--config", config_paths,
                 "loop config (YAML; lcm.url, lcm.bulk_url, lcm.channels.*); repeatable: later files override. "
                 "Default: built-in names, then the run_t.config_yaml of the run")
      ->allow_extra_args(false)
      ->check(CLI::ExistingFile);
  app.add_option("--publish-counts", opt.publish_counts_dir,
                 "lcm.publish_counts_dir of the run, for log.records_missing; default: publish_counts/ next to LOG, "
                 "else the config's lcm.publish_counts_dir");
  app.add_option("--set", overrides, "KEY=VALUE override of the config (repeatable)");
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_flag("--live", live, "subscribe to the loop instead of reading a log");
  app.add_option("--timeout-s", lo.timeout_s, "--live: finish after this much silence")->capture_default_str();
  app.add_option("--linger-s", lo.linger_s, "--live: keep collecting this long after run_t END")
      ->capture_default_str();
  app.add_option("--gap-threshold-px", opt.gap_threshold_px, "alignment RMS above this is a gap")
      ->capture_default_str();
  app.add_option("--plot-script", plot_script, "figure script")->capture_default_str();
  app.add_option("--python", python, "python with matplotlib")->capture_default_str();
  app.add_flag("--no-plot", no_plot, "do not run the figure script");
  app.add_flag("--fail-if-not-ok", fail_if_not_ok, "exit 3 when report.json says ok: false");
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|off")->capture_default_str();
  app.set_version_flag("--version", "stickies-analyze " STICKIES_VERSION);
  CLI11_PARSE(app, argc, argv);
  if (!setupLogging(log_level, "analyze")) {
    spdlog::error("unknown --log-level '{}'", log_level);
    return 2;
  }
  if (live == !log_path.empty()) {
    spdlog::error("give either LOG or --live");
    return 2;
  }

  Config cfg;
  try {
    if (!config_paths.empty()) cfg = Config::load(config_paths);
    for (const auto& o : overrides) cfg.applyOverride(o);
    opt.channels = parseChannels(cfg);
    const Config lcm = cfg.sectionOr("lcm");
    lo.url = lcm.get<std::string>("url", "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304");
    lo.bulk_url = lcm.get<std::string>("bulk_url", "udpm://239.255.76.67:7668?ttl=0&recv_buf_size=16777216");
    for (const support::LcmGroup& g : support::parseLcmUrls(cfg, nullptr).groups) lo.group_urls.push_back(g.url);
    if (opt.publish_counts_dir.empty()) {
      const fs::path guess = log_path.empty() ? fs::path() : fs::path(log_path).parent_path() / "publish_counts";
      if (!guess.empty() && fs::is_directory(guess))
        opt.publish_counts_dir = guess.string();
      else
        opt.publish_counts_dir = lcm.get<std::string>("publish_counts_dir", "");
    }
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  opt.channels_from_run = config_paths.empty();
  opt.overrides = overrides;

  analyze::LoopAnalysis analysis(opt);
  try {
    if (live) {
      std::signal(SIGINT, onSignal);
      std::signal(SIGTERM, onSignal);
      lo.stop = &g_stop;
      const std::string why = analyze::runLive(analysis, lo);
      spdlog::info("live collection finished: {}", why);
    } else {
      std::optional<fs::path> frames;
      if (!frames_path.empty()) {
        frames = frames_path;
      } else {
        const fs::path guess = fs::path(log_path).parent_path() / "frames.lcmlog";
        if (fs::exists(guess) && !fs::equivalent(guess, log_path)) frames = guess;
      }
      const int64_t n = analyze::readLogs(analysis, log_path, frames);
      spdlog::info("read {} events from {}{}", n, log_path, frames ? " and " + frames->string() : std::string());
    }
    analysis.writeOutputs(out_dir);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  if (!no_plot) runPlot(python, plot_script, out_dir);
  const auto r = analysis.report();
  spdlog::info("frames {}, tracking phase {}, tracked {}, dropped {}, lost {}, misaligned shown {}, alignment p95 {} px, "
               "gaps {}, log records missing {}, ok {}",
               r["frames"].get<int64_t>(), r["tracking_phase_frames"].get<int64_t>(), r["tracked_frames"].get<int64_t>(),
               r["dropped_frames"].get<int64_t>(), r["lost_frames"].get<int64_t>(),
               r["misaligned_shown_frames"].get<int64_t>(), r["alignment_rms_px"]["p95"].dump(), r["gaps"].size(),
               r["log"]["records_missing_total"].dump(), r["ok"].get<bool>());
  return (fail_if_not_ok && !r["ok"].get<bool>()) ? 3 : 0;
}
