// stickies-eval: the paper's section 5 on synthetic captures of the virtual
// rig (DESIGN sec. 10). Writes summary.json, the CSVs behind every curve and
// report.md into --out; scripts/plot_eval.py turns the CSVs into the figures
// (scripts/evaluate runs both).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "eval/protocol.h"
#include "eval/report.h"
#include "rig/rig_config.h"
#include "stickies_version.h"
#include "tracking/tracking_config.h"
#include "util/config.h"
#include "util/log.h"

namespace fs = std::filesystem;
using namespace stickies;

namespace {

std::vector<double> parseList(const std::string& s, const char* flag) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(v) || v < 0) throw std::invalid_argument(item);
      out.push_back(v);
    } catch (const std::exception&) {
      throw CLI::ValidationError(std::string(flag) + ": '" + item + "' is not a non-negative number");
    }
  }
  if (out.empty()) throw CLI::ValidationError(std::string(flag) + ": empty list");
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stickies-eval: the paper's tracking evaluation (sec. 5) on the virtual rig"};
  std::vector<std::string> texture_args;
  std::string textures_file = "configs/textures.yaml", rig_file = "configs/rig.yaml",
              tracking_file = "configs/tracking.yaml";
  std::vector<std::string> overrides;
  std::string sigma_f = "1,2,4,8", sigma_s = "1,2,4,8", methods = "baseline,proposed,refined", cases = "all";
  std::string out_dir = "out/eval", log_level = "info";
  eval::Protocol p;
  app.add_option("--texture", texture_args, "NAME=FILE (repeatable; any image). Default: every entry of --textures");
  app.add_option("--textures", textures_file, "YAML file with a 'textures' map NAME: FILE")->capture_default_str();
  app.add_option("--rig", rig_file, "rig config (camera placement, lighting, noise)")->capture_default_str();
  app.add_option("--tracking", tracking_file, "tracker config")->capture_default_str();
  app.add_option("--set", overrides, "KEY=VALUE override of the rig config (e.g. rig.render.read_noise_dn=2)");
  app.add_option("--sigma-f", sigma_f, "fiducial displacement sigmas, px")->capture_default_str();
  app.add_option("--sigma-s", sigma_s, "initial surface corner sigmas, px")->capture_default_str();
  app.add_option("--trials", p.trials, "trials per condition")->capture_default_str()->check(CLI::Range(1, 100000));
  app.add_option("--captures", p.captures, "captures per kind")->capture_default_str()->check(CLI::Range(1, 10000));
  app.add_option("--iterations", p.iterations, "ESM iterations (surface and fiducial)")
      ->capture_default_str()
      ->check(CLI::Range(1, esm::kMaxIterations));
  app.add_option("--methods", methods,
                 "comma list of baseline (plain ESM), proposed (the paper's), refined (ours: two passes, proposed, "
                 "then the surface again with the mask at the fiducial found from the first estimate; twice the "
                 "tracking work)")
      ->capture_default_str();
  app.add_option("--cases", cases, "all | interference | no-interference")->capture_default_str();
  app.add_option("--seed", p.seed, "same seed, same results")->capture_default_str();
  app.add_option("--threads", p.threads, "worker threads")->capture_default_str()->check(CLI::Range(1, 256));
  app.add_option("--out", out_dir, "output directory")->capture_default_str();
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|off")->capture_default_str();
  app.set_version_flag("--version", "stickies-eval " STICKIES_VERSION);
  CLI11_PARSE(app, argc, argv);
  if (!setupLogging(log_level, "eval")) {
    spdlog::error("unknown --log-level '{}'", log_level);
    return 2;
  }

  try {
    p.sigma_f = parseList(sigma_f, "--sigma-f");
    p.sigma_s = parseList(sigma_s, "--sigma-s");
    p.methods.clear();
    std::stringstream ms(methods);
    for (std::string m; std::getline(ms, m, ',');) {
      const auto parsed = eval::parseMethod(m);
      if (!parsed) throw CLI::ValidationError("--methods: unknown method '" + m + "' (baseline, proposed, refined)");
      p.methods.push_back(*parsed);
    }
    if (cases == "all") {
      p.interference = p.no_interference = true;
    } else if (cases == "interference") {
      p.no_interference = false;
    } else if (cases == "no-interference") {
      p.interference = false;
    } else {
      throw CLI::ValidationError("--cases: expected all, interference or no-interference");
    }
    if (texture_args.empty()) {
      const Config tc = Config::load(textures_file);
      const Config t = tc.section("textures");
      for (const std::string& name : t.keys()) p.textures.push_back({name, t.get<std::string>(name)});
    } else {
      for (const std::string& a : texture_args) {
        const auto eq = a.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
          throw CLI::ValidationError("--texture: expected NAME=FILE, got '" + a + "'");
        p.textures.push_back({a.substr(0, eq), a.substr(eq + 1)});
      }
    }
    Config rig_root = Config::load(rig_file);
    for (const auto& o : overrides) rig_root.applyOverride(o);
    const rig::RigConfig rig = rig::parseRigConfig(rig_root.sectionOr("rig"));
    const TrackingConfig tracking = parseTrackingConfig(Config::load(tracking_file));
    p.surface = tracking.surface;
    p.fiducial = tracking.fiducial;

    fs::create_directories(out_dir);
    const auto t0 = std::chrono::steady_clock::now();
    spdlog::info("{} textures, {} trials per condition, {} threads -> {}", p.textures.size(), p.trials, p.threads,
                 out_dir);
    int last_pct = -1;
    const bool tty = isatty(fileno(stderr));
    const auto rows = eval::run(p, rig, [&](int done, int total, const eval::ResultRow& row) {
      const int pct = 100 * done / total;
      if (pct / 5 != last_pct / 5 || done == total) {
        last_pct = pct;
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // One line per step in a log; an updating line on a terminal.
        std::fprintf(stderr, "%s[eval] %3d%%  %d/%d conditions  %.0f s  (last: %s %s %s)   %s", tty ? "\r" : "", pct,
                     done, total, el, row.texture.c_str(), eval::toString(row.method), row.polarity.c_str(),
                     tty ? "" : "\n");
        std::fflush(stderr);
      }
    });
    if (tty) std::fprintf(stderr, "\n");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    eval::writeOutputs(out_dir, p, rows, seconds);
    spdlog::info("done in {:.1f} s: {}/summary.json, CSVs, report.md (plots: scripts/plot_eval.py {})", seconds,
                 out_dir, out_dir);
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const CLI::ValidationError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
