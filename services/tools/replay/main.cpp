// stickies-replay: runs the surface and fiducial trackers offline on a
// recorded loop and compares their corners with the logged ones (replay.h).
//
//   stickies-replay DIR/loop.lcmlog --frames DIR/frames.lcmlog [--config sim.yaml] [--set k=v]...
//                   [--inputs logged|replayed] [--out OUT]
//
// Exit codes: 0 done, 1 unreadable log or no recorded frames, 2 bad command
// line or config, 3 a --fail-above-px / --min-present check failed.
#include <filesystem>
#include <fstream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "replay.h"
#include "stickies_version.h"
#include "util/log.h"

namespace fs = std::filesystem;
using namespace stickies;

namespace {

std::string px(const nlohmann::json& v) {
  return v.is_null() ? std::string("-") : fmt::format("{:.3g} px", v.get<double>());
}

std::string trackerLine(const char* name, const nlohmann::json& t) {
  return fmt::format("{:<9} tracked {} logged / {} replayed, compared {}, status mismatches {}, missing {}, "
                     "diff max {} p95 {}",
                     name, t["tracked_logged"].get<int64_t>(), t["tracked_replayed"].get<int64_t>(),
                     t["compared"].get<int64_t>(), t["status_mismatch"].get<int64_t>(),
                     t["missing_frames"].get<int64_t>(), px(t["max_diff_px"]), px(t["p95_diff_px"]));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "stickies-replay: the surface and fiducial trackers re-run offline on a recorded loop (lcm-logger logs of "
      "a run with capture.record.enabled=true), their corners compared with the logged ones"};
  std::string log_path, frames_path, out_dir, inputs_name = "logged", log_level = "info";
  std::vector<std::string> config_paths, overrides;
  double fail_above_px = -1.0, min_present = 0.0;
  app.add_option("LOG", log_path, "lcm-logger log of the control URL (loop.lcmlog)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--frames", frames_path,
                 "log of the bulk URL with STICKIES_FRAME_RECORD (default: frames.lcmlog next to LOG)")
      ->check(CLI::ExistingFile);
  app.add_option("--config", config_paths,
                 "loop config (YAML); repeatable: later files override; default: run_t.config_yaml of the log")
      ->allow_extra_args(false)
      ->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "KEY=VALUE override of the config (repeatable), e.g. tracking.surface.iterations=4");
  app.add_option("--inputs", inputs_name,
                 "logged: each tracker call gets the poses the services used (reproduction check); replayed: the "
                 "trackers chain their own outputs (an offline re-run)")
      ->check(CLI::IsMember({"logged", "replayed"}))
      ->capture_default_str();
  app.add_option("--out", out_dir, "write replay.csv and replay.json here");
  app.add_option("--fail-above-px", fail_above_px,
                 "exit 3 when a tracker's max difference exceeds this or a status differs (off when < 0)");
  app.add_option("--min-present", min_present,
                 "exit 3 when less than this fraction of the tracked frames is in the recording")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|off")->capture_default_str();
  app.set_version_flag("--version", "stickies-replay " STICKIES_VERSION);
  CLI11_PARSE(app, argc, argv);
  if (!setupLogging(log_level, "replay")) {
    spdlog::error("unknown --log-level '{}'", log_level);
    return 2;
  }
  const replay::Inputs inputs = inputs_name == "logged" ? replay::Inputs::kLogged : replay::Inputs::kReplayed;
  if (frames_path.empty()) {
    const fs::path guess = fs::path(log_path).parent_path() / "frames.lcmlog";
    if (!fs::exists(guess) || fs::equivalent(guess, log_path)) {
      spdlog::error("no --frames given and no frames.lcmlog next to {}: give the bulk log with the recorded frames "
                    "(STICKIES_FRAME_RECORD)", log_path);
      return 2;
    }
    frames_path = guess.string();
  }

  replay::Settings settings;
  try {
    Config cfg;
    if (!config_paths.empty()) {
      cfg = Config::load(config_paths);
    } else if (auto yaml = replay::findRunConfig(log_path, Channels{}.run)) {
      cfg = Config::parse(*yaml, log_path + " (run_t.config_yaml)");
    } else {
      spdlog::warn("{} has no run_t with the config and no --config was given: built-in defaults", log_path);
    }
    for (const auto& o : overrides) cfg.applyOverride(o);
    settings = replay::parseSettings(cfg);
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }

  nlohmann::json js;
  try {
    const replay::ControlLog log = replay::readControlLog(log_path, settings.channels);
    if (log.surface.empty())
      throw std::runtime_error(log_path + ": no " + settings.channels.surface +
                               " messages: not the control log of a run (or the channel names differ: --config)");
    if (log.templates.empty())
      spdlog::warn("{}: no {} messages: nothing can be tracked", log_path, settings.channels.templates);
    replay::Replayer r(log, settings, inputs);
    const replay::FramesReadStats fst = replay::feedFrames(frames_path, settings.channels, r);
    js = replay::summaryJson(r, fst, log, inputs);
    js["log"] = log_path;
    js["frames_log"]["path"] = frames_path;
    if (!out_dir.empty()) {
      fs::create_directories(out_dir);
      replay::writeCsv(r, (fs::path(out_dir) / "replay.csv").string());
      std::ofstream o(fs::path(out_dir) / "replay.json");
      o << js.dump(2) << "\n";
      if (!o) throw std::runtime_error(out_dir + "/replay.json: write failed");
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }

  fmt::print("replay ({} inputs): {} frames, {} recorded, {} of {} tracked frames missing from the recording "
             "({:.1f}% present), {} malformed, {} initialisation(s)\n",
             inputs_name, js["frames"].get<int64_t>(), js["frames_recorded"].get<int64_t>(),
             js["frames_missing"].get<int64_t>(), js["frames_attempted"].get<int64_t>(),
             100.0 * js["present_fraction"].get<double>(), js["frames_malformed"].get<int64_t>(),
             js["initialisations"].get<int64_t>());
  fmt::print("{}\n{}\n", trackerLine("surface", js["surface"]), trackerLine("fiducial", js["fiducial"]));
  if (js["older_fiducial_inputs"].get<int64_t>() > 0)
    fmt::print("{} surface frame(s) used an older fiducial pose than the newest logged one (it came too late)\n",
               js["older_fiducial_inputs"].get<int64_t>());
  if (!out_dir.empty()) fmt::print("wrote {}/replay.csv, {}/replay.json\n", out_dir, out_dir);

  int rc = 0;
  if (fail_above_px >= 0) {
    for (const char* t : {"surface", "fiducial"}) {
      const auto& s = js[t];
      const bool over = !s["max_diff_px"].is_null() && s["max_diff_px"].get<double>() > fail_above_px;
      if (over || s["status_mismatch"].get<int64_t>() > 0) {
        spdlog::error("{}: max difference {} (limit {} px), {} status mismatch(es)", t, px(s["max_diff_px"]),
                      fail_above_px, s["status_mismatch"].get<int64_t>());
        rc = 3;
      }
    }
  }
  if (js["present_fraction"].get<double>() < min_present) {
    spdlog::error("only {:.1f}% of the tracked frames are in the recording (need {:.1f}%)",
                  100.0 * js["present_fraction"].get<double>(), 100.0 * min_present);
    rc = 3;
  }
  return rc;
}
