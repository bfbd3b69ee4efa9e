#pragma once
// Logging setup shared by every binary: spdlog, level from a flag or config
// ("trace", "debug", "info", "warn", "error", "off").
#include <string>

#include <spdlog/spdlog.h>

namespace stickies {

/// Sets the default logger's level and pattern; false (and level info) for an
/// unknown level name.
bool setupLogging(const std::string& level, const std::string& name = "stickies");

/// Also writes the log to `path` (appended; its folder made), in the same
/// pattern, flushed at every info line and above. Call after setupLogging,
/// before other threads log. False with `err` when the file cannot be opened.
bool logToFile(const std::string& path, std::string* err);

}  // namespace stickies
