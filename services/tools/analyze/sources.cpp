#include "sources.h"

#include <cerrno>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include <poll.h>

#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

namespace stickies::analyze {

int64_t readLogs(LoopAnalysis& a, const std::filesystem::path& log,
                 const std::optional<std::filesystem::path>& frames_log) {
  std::vector<std::unique_ptr<lcm::LogFile>> files;
  files.push_back(std::make_unique<lcm::LogFile>(log.string(), "r"));
  if (!files.back()->good()) throw std::runtime_error(log.string() + ": cannot open the log");
  if (frames_log) {
    files.push_back(std::make_unique<lcm::LogFile>(frames_log->string(), "r"));
    if (!files.back()->good()) throw std::runtime_error(frames_log->string() + ": cannot open the log");
  }
  std::vector<const lcm::LogEvent*> head(files.size());
  for (size_t i = 0; i < files.size(); ++i) head[i] = files[i]->readNextEvent();
  int64_t n = 0;
  for (;;) {
    // The earliest pending event; the control log wins ties.
    int best = -1;
    for (size_t i = 0; i < head.size(); ++i)
      if (head[i] && (best < 0 || head[i]->timestamp < head[static_cast<size_t>(best)]->timestamp))
        best = static_cast<int>(i);
    if (best < 0) break;
    const lcm::LogEvent* e = head[static_cast<size_t>(best)];
    a.addEvent(e->channel, e->timestamp, e->data, e->datalen > 0 ? static_cast<size_t>(e->datalen) : 0);
    ++n;
    head[static_cast<size_t>(best)] = files[static_cast<size_t>(best)]->readNextEvent();
  }
  return n;
}

namespace {

struct Feed {
  LoopAnalysis* a = nullptr;
  int64_t events = 0;
  void onMessage(const lcm::ReceiveBuffer* rb, const std::string& channel) {
    a->addEvent(channel, rb->recv_utime, rb->data, rb->data_size);
    ++events;
  }
};

}  // namespace

std::string runLive(LoopAnalysis& a, const LiveOptions& o) {
  std::vector<std::unique_ptr<lcm::LCM>> lcms;
  lcms.push_back(std::make_unique<lcm::LCM>(o.url));
  if (!lcms.back()->good()) throw std::runtime_error("cannot open LCM at '" + o.url + "'");
  if (!o.bulk_url.empty() && o.bulk_url != o.url) {
    lcms.push_back(std::make_unique<lcm::LCM>(o.bulk_url));
    if (!lcms.back()->good()) throw std::runtime_error("cannot open LCM at '" + o.bulk_url + "'");
  }
  for (const std::string& url : o.group_urls) {
    lcms.push_back(std::make_unique<lcm::LCM>(url));
    if (!lcms.back()->good()) throw std::runtime_error("cannot open LCM at '" + url + "' (lcm.groups)");
  }
  Feed feed;
  feed.a = &a;
  for (auto& l : lcms) l->subscribe(".*", &Feed::onMessage, &feed);
  spdlog::info("listening on {}{}", o.url, lcms.size() > 1 ? " and " + o.bulk_url : std::string());

  using Clock = std::chrono::steady_clock;
  auto last = Clock::now();
  std::optional<Clock::time_point> end_at;
  std::vector<pollfd> fds;
  for (auto& l : lcms) fds.push_back({l->getFileno(), POLLIN, 0});
  for (;;) {
    if (o.stop && o.stop->load()) return "stopped";
    const auto now = Clock::now();
    if (a.ended() && !end_at) end_at = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.linger_s));
    if (end_at && now >= *end_at) return "end";
    if (std::chrono::duration<double>(now - last).count() > o.timeout_s) return "timeout";
    for (auto& f : fds) f.revents = 0;
    const int r = ::poll(fds.data(), fds.size(), 50);
    if (r < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("poll on the LCM sockets failed");
    }
    if (r == 0) continue;
    for (size_t i = 0; i < fds.size(); ++i) {
      if (!(fds[i].revents & POLLIN)) continue;
      // Drain what is queued on this socket without blocking.
      while (lcms[i]->handleTimeout(0) > 0) {
      }
    }
    last = Clock::now();
  }
}

}  // namespace stickies::analyze
