#pragma once
// Two sections of report.json that are not about frames:
//
//   "services": per service, over its last process (the pid of its last
//   heartbeat), the steady window from its first RUNNING heartbeat at least
//   kSettleFrames after the loop started tracking (start-up, templates and
//   the first frames' warm-up are over) to its last RUNNING heartbeat: CPU,
//   RSS, and allocations per second and per frame (progress) over it.
//
//   "log": what each process published per channel (publish_counts/, see
//   support/publish_counts.h) against what the logs read hold.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "records.h"

namespace stickies::analyze {

/// first_tracking: the first tracking-phase seq (none: every heartbeat is settled).
nlohmann::json servicesJson(const std::map<std::string, std::vector<BeatRecord>>& beats,
                            std::optional<int64_t> first_tracking);

/// publish_counts_dir "" or unreadable: every field null (a warning says why).
nlohmann::json logJson(const std::string& publish_counts_dir, const std::map<std::string, ChannelCount>& received);

}  // namespace stickies::analyze
