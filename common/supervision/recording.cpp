#include "supervision/recording.h"

#include <filesystem>
#include <stdexcept>

#include "util/config.h"

namespace stickies::supervision {

std::string loggerUrl(const std::string& url) {
  constexpr long long kMin = 32LL << 20;
  const std::string key = "recv_buf_size=";
  const size_t k = url.find(key);
  if (k == std::string::npos) return url + (url.find('?') == std::string::npos ? "?" : "&") + key + std::to_string(kMin);
  const size_t end = url.find('&', k);
  const std::string v = url.substr(k + key.size(), end == std::string::npos ? std::string::npos : end - k - key.size());
  long long n = 0;
  try {
    n = std::stoll(v);
  } catch (const std::exception&) {
    n = 0;
  }
  if (n >= kMin) return url;
  return url.substr(0, k + key.size()) + std::to_string(kMin) + (end == std::string::npos ? "" : url.substr(end));
}

std::vector<Command> loggerCommands(const std::string& logger_program, const std::string& control_url,
                                    const std::string& bulk_url, const std::string& out_dir,
                                    const LoggerRotation& rotation, const std::vector<std::string>& group_urls) {
  const std::filesystem::path dir(out_dir);
  const auto one = [&](const std::string& name, const std::string& url, const std::string& file) {
    Command c{name, {logger_program, "--lcm-url=" + loggerUrl(url)}};
    if (!rotation.splits()) {
      c.argv.push_back("-f");
    } else {
      // lcm-logger: --split-mb needs -i or --rotate, and -i precludes -f.
      c.argv.push_back(rotation.rotate > 0 ? "--rotate=" + std::to_string(rotation.rotate) : "-i");
      c.argv.push_back("--split-mb=" + formatNumber(rotation.split_mb));
    }
    c.argv.insert(c.argv.end(), {"-q", "-m", "4000", (dir / file).string()});
    return c;
  };
  std::vector<Command> commands{one("logger", control_url, "loop.lcmlog"), one("bulk_logger", bulk_url, "frames.lcmlog")};
  for (size_t k = 0; k < group_urls.size(); ++k)
    commands.push_back(one("logger_g" + std::to_string(k), group_urls[k], groupLogName(k)));
  return commands;
}

std::string groupLogName(size_t k) { return "loop.g" + std::to_string(k) + ".lcmlog"; }

Command analyzeCommand(const std::string& bin_dir, const std::string& out_dir,
                       const std::vector<std::string>& config_paths, const std::vector<std::string>& sets) {
  Command c{"analyze", {bin_dir + "/stickies-analyze", (std::filesystem::path(out_dir) / "loop.lcmlog").string()}};
  for (const std::string& p : config_paths) c.argv.insert(c.argv.end(), {"--config", p});
  c.argv.insert(c.argv.end(), {"--out", out_dir});
  for (const std::string& o : sets) c.argv.insert(c.argv.end(), {"--set", o});
  return c;
}

}  // namespace stickies::supervision
