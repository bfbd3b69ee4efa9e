#include "support/event_log_merge.h"

#include <lcm/eventlog.h>

#include <cstdio>
#include <filesystem>
#include <memory>

namespace stickies::support {

namespace {
struct LogCloser {
  void operator()(lcm_eventlog_t* l) const { lcm_eventlog_destroy(l); }
};
struct EventFree {
  void operator()(lcm_eventlog_event_t* e) const { lcm_eventlog_free_event(e); }
};
using Log = std::unique_ptr<lcm_eventlog_t, LogCloser>;
using Event = std::unique_ptr<lcm_eventlog_event_t, EventFree>;
}  // namespace

bool mergeEventLogs(const std::vector<std::string>& inputs, const std::string& output, std::string* err) {
  namespace fs = std::filesystem;
  std::vector<Log> logs;
  std::vector<Event> next;
  for (const std::string& path : inputs) {
    std::error_code ec;
    if (!fs::exists(path, ec) || fs::file_size(path, ec) == 0) continue;
    Log l(lcm_eventlog_create(path.c_str(), "r"));
    if (!l) {
      *err = "cannot read the LCM log '" + path + "'";
      return false;
    }
    next.emplace_back(lcm_eventlog_read_next_event(l.get()));
    logs.push_back(std::move(l));
  }
  const std::string tmp = output + ".merging";
  Log out(lcm_eventlog_create(tmp.c_str(), "w"));
  if (!out) {
    *err = "cannot write '" + tmp + "'";
    return false;
  }
  int64_t eventnum = 0;
  for (;;) {
    size_t pick = next.size();
    for (size_t i = 0; i < next.size(); ++i)
      if (next[i] && (pick == next.size() || next[i]->timestamp < next[pick]->timestamp)) pick = i;
    if (pick == next.size()) break;
    next[pick]->eventnum = eventnum++;
    if (lcm_eventlog_write_event(out.get(), next[pick].get()) != 0) {
      *err = "cannot write '" + tmp + "'";
      out.reset();
      std::remove(tmp.c_str());
      return false;
    }
    next[pick].reset(lcm_eventlog_read_next_event(logs[pick].get()));
  }
  out.reset();  // flushes and closes
  std::error_code ec;
  fs::rename(tmp, output, ec);
  if (ec) {
    *err = "cannot rename '" + tmp + "' to '" + output + "': " + ec.message();
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace stickies::support
