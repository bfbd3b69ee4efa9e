#include "paths.h"

#include <limits.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;
namespace stickies::supervisor {

std::string selfDir() {
  char buf[PATH_MAX] = {};
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  return n > 0 ? fs::path(std::string(buf, static_cast<size_t>(n))).parent_path().string() : ".";
}

std::string findOnPath(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= p.size()) {
    const size_t end = p.find(':', start);
    const std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const std::string cand = (dir.empty() ? "." : dir) + "/" + name;
    if (access(cand.c_str(), X_OK) == 0) return cand;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return name;
}

bool configPathAllowed(const std::string& config_path, const std::vector<std::string>& allowed, std::string* why) {
  std::error_code ec;
  const fs::path cfg = fs::weakly_canonical(fs::absolute(config_path), ec);
  if (ec) {
    *why = "--config '" + config_path + "': cannot resolve: " + ec.message();
    return false;
  }
  std::string list;
  for (const std::string& d : allowed) {
    fs::path dir = fs::weakly_canonical(fs::absolute(d), ec);
    if (ec) continue;
    if (dir.filename().empty()) dir = dir.parent_path();  // "configs/"
    list += (list.empty() ? "" : ", ") + dir.string();
    const auto [end, _] = std::mismatch(dir.begin(), dir.end(), cfg.begin(), cfg.end());
    if (end == dir.end() && cfg != dir) return true;
  }
  *why = "--config '" + config_path + "' (" + cfg.string() + ") is outside the allowed config folders (" +
         (list.empty() ? "none resolvable" : list) + ", --allowed-config-dir)";
  return false;
}

}  // namespace stickies::supervisor
