#include "util/log.h"

namespace stickies {

bool setupLogging(const std::string& level, const std::string& name) {
  spdlog::set_pattern("[%H:%M:%S.%e] [" + name + "] [%^%l%$] %v");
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
