#pragma once
// Logging setup shared by every binary: spdlog, level from a flag or config
// ("trace", "debug", "info", "warn", "error", "off").
#include <string>

#include <spdlog/spdlog.h>

namespace stickies {

/// Sets the default logger's level and pattern; false (and level info) for an
/// unknown level name.
bool setupLogging(const std::string& level, const std::string& name = "stickies");

}  // namespace stickies
