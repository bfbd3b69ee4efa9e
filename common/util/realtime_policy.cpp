#include "util/realtime_policy.h"

#include <algorithm>
#include <vector>

#include "util/loop_mode.h"

namespace stickies {

int fifoPriority(const Config& root, const std::string& service) {
  const Config rt = root.sectionOr("realtime");
  const int prio = rt.get<int>("priority", 0);
  if (prio < 0 || prio > 99) throw ConfigError(rt.where("priority") + ": SCHED_FIFO priority must be 0 (off) to 99");
  const auto only = rt.get<std::vector<std::string>>("services", {});
  if (!only.empty() && std::find(only.begin(), only.end(), service) == only.end()) return 0;
  if (parseLoopMode(root) == LoopMode::kLockstep && !rt.get<bool>("lockstep", false)) return 0;
  return prio;
}

}  // namespace stickies
