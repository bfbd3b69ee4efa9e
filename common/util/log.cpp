#include "util/log.h"

#include <filesystem>

#include <spdlog/sinks/basic_file_sink.h>

namespace stickies {
namespace {
std::string g_pattern = "[%H:%M:%S.%e] [stickies] [%^%l%$] %v";
}  // namespace

bool logToFile(const std::string& path, std::string* err) {
  try {
    const std::filesystem::path p(path);
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    auto sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, false);
    sink->set_pattern(g_pattern);
    spdlog::default_logger()->sinks().push_back(sink);
    spdlog::flush_on(spdlog::level::info);
    return true;
  } catch (const std::exception& e) {  // spdlog_ex, filesystem_error
    *err = e.what();
    return false;
  }
}

bool setupLogging(const std::string& level, const std::string& name) {
  g_pattern = "[%H:%M:%S.%e] [" + name + "] [%^%l%$] %v";
  spdlog::set_pattern(g_pattern);
  const auto lvl = spdlog::level::from_str(level);
  // from_str maps unknown names to "off"; only accept "off" when asked for.
  if (lvl == spdlog::level::off && level != "off") {
    spdlog::set_level(spdlog::level::info);
    return false;
  }
  spdlog::set_level(lvl);
  return true;
}

}  // namespace stickies
