#include "service_report.h"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "stickies/heartbeat_t.hpp"
#include "support/publish_counts.h"

namespace stickies::analyze {

using nlohmann::json;

json servicesJson(const std::map<std::string, std::vector<BeatRecord>>& beats_by_service,
                  std::optional<int64_t> first_tracking) {
  constexpr int64_t kSettleFrames = 100;
  json out = json::object();
  for (const auto& [name, arrived] : beats_by_service) {
    if (arrived.empty()) continue;
    // In publication order, whatever order the log or a live subscriber saw.
    std::vector<BeatRecord> beats = arrived;
    std::stable_sort(beats.begin(), beats.end(),
                     [](const BeatRecord& x, const BeatRecord& y) { return x.utime < y.utime; });
    const int32_t pid = beats.back().pid;
    int64_t pids = 0;
    for (size_t i = 0; i < beats.size(); ++i)
      if (i == 0 || beats[i].pid != beats[i - 1].pid) ++pids;
    const BeatRecord* a = nullptr;
    const BeatRecord* b = nullptr;
    for (const BeatRecord& x : beats) {
      if (x.pid != pid || x.state != heartbeat_t::RUNNING) continue;
      if (!a) {
        const bool settled = first_tracking ? x.last_seq >= *first_tracking + kSettleFrames : true;
        if (settled) a = &x;
      }
      b = &x;
    }
    json j = {{"heartbeats", static_cast<int64_t>(beats.size())}, {"processes", pids}, {"steady", nullptr}};
    if (a && b && b->utime > a->utime) {
      const double secs = static_cast<double>(b->utime - a->utime) * 1e-6;
      const int64_t frames = b->progress - a->progress;
      json st = {{"seconds", secs},
                 {"progress", frames},
                 {"cpu_pct", static_cast<double>(b->cpu_us - a->cpu_us) * 1e-4 / secs},
                 {"rss_kb_start", a->rss_kb},
                 {"rss_kb_end", b->rss_kb}};
      if (a->heap_allocs >= 0 && b->heap_allocs >= 0) {
        const int64_t allocs = b->heap_allocs - a->heap_allocs;
        st["allocations"] = allocs;
        st["allocations_per_s"] = static_cast<double>(allocs) / secs;
        st["allocations_per_frame"] =
            frames > 0 ? json(static_cast<double>(allocs) / static_cast<double>(frames)) : json(nullptr);
      } else {
        st["allocations"] = nullptr;  // not counted (sanitizer build)
        st["allocations_per_s"] = nullptr;
        st["allocations_per_frame"] = nullptr;
      }
      j["steady"] = st;
    }
    out[name] = j;
  }
  return out;
}

json logJson(const std::string& publish_counts_dir, const std::map<std::string, ChannelCount>& received) {
  json j = {{"publish_counts", nullptr}, {"records_missing", nullptr}, {"records_missing_total", nullptr}};
  if (publish_counts_dir.empty()) return j;
  std::vector<support::PublishCounts::Count> counts;
  try {
    counts = support::PublishCounts::readDir(publish_counts_dir);
  } catch (const std::exception& e) {
    spdlog::warn("log completeness not known: {}", e.what());
    return j;
  }
  // Per URL: a URL none of whose channels is in the logs read was not
  // recorded here (the bulk URL without frames.lcmlog), so it is left out.
  std::map<std::string, std::map<std::string, uint64_t>> by_url;
  for (const auto& c : counts) by_url[c.url][c.channel] += c.count;
  std::map<std::string, int64_t> published;
  for (const auto& [url, chans] : by_url) {
    bool recorded = false;
    for (const auto& [ch, n] : chans) recorded |= received.count(ch) > 0;
    if (!recorded) continue;
    for (const auto& [ch, n] : chans) published[ch] += static_cast<int64_t>(n);
  }
  json pub = json::object(), missing = json::object();
  int64_t total = 0;
  for (const auto& [ch, n] : published) {
    const auto it = received.find(ch);
    const int64_t logged = it == received.end() ? 0 : it->second.count;
    pub[ch] = n;
    // More in the log than published: a second publisher outside the counts
    // (lcm-logplayer, a tool); not a loss.
    const int64_t m = std::max<int64_t>(0, n - logged);
    missing[ch] = m;
    total += m;
  }
  j["publish_counts"] = pub;
  j["records_missing"] = missing;
  j["records_missing_total"] = total;
  return j;
}

}  // namespace stickies::analyze
