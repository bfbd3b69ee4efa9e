#include "aravis_latency.h"

#include <cmath>
#include <ctime>
#include <limits>

#include <spdlog/fmt/fmt.h>

#include "util/stats.h"

namespace stickies::capture {

int64_t stampUtime() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

const char* toString(LatencyStage s) {
  switch (s) {
    case LatencyStage::kCamera: return "camera";
    case LatencyStage::kTransfer: return "transfer";
    case LatencyStage::kWake: return "wake";
    case LatencyStage::kMap: return "map";
    case LatencyStage::kPublish: return "publish";
    case LatencyStage::kOurs: return "ours";
    case LatencyStage::kCount: break;
  }
  return "?";
}

std::array<double, static_cast<size_t>(LatencyStage::kCount)> stageDurations(const FrameStamps& s) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  auto d = [](int64_t from, int64_t to) { return from && to ? static_cast<double>(to - from) : kNaN; };
  const int64_t done = s.done_utime ? s.done_utime : s.popped_utime;
  std::array<double, static_cast<size_t>(LatencyStage::kCount)> out{};
  out[static_cast<size_t>(LatencyStage::kCamera)] = d(s.device_utime, s.first_utime);
  out[static_cast<size_t>(LatencyStage::kTransfer)] = d(s.first_utime, done);
  out[static_cast<size_t>(LatencyStage::kWake)] = d(done, s.popped_utime);
  out[static_cast<size_t>(LatencyStage::kMap)] = d(s.popped_utime, s.mapped_utime);
  out[static_cast<size_t>(LatencyStage::kPublish)] = d(s.mapped_utime, s.published_utime);
  out[static_cast<size_t>(LatencyStage::kOurs)] = d(done, s.published_utime);
  return out;
}

LatencyStages::LatencyStages() {
  for (auto& v : us_) v.reserve(kCapacity);
}

void LatencyStages::record(const FrameStamps& s) {
  const auto d = stageDurations(s);
  for (size_t i = 0; i < d.size(); ++i) {
    const float v = static_cast<float>(d[i]);
    if (us_[i].size() < kCapacity) us_[i].push_back(v);
    else us_[i][n_ % kCapacity] = v;
  }
  ++n_;
}

double LatencyStages::percentileUs(LatencyStage stage, double q) const {
  std::vector<double> v;
  v.reserve(us_[static_cast<size_t>(stage)].size());
  for (float x : us_[static_cast<size_t>(stage)])
    if (std::isfinite(x)) v.push_back(x);
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : stats::percentile(std::move(v), q);
}

std::string LatencyStages::summary() const {
  std::string out;
  for (size_t i = 0; i < static_cast<size_t>(LatencyStage::kCount); ++i) {
    const auto st = static_cast<LatencyStage>(i);
    out += fmt::format("{}{} p50/p99 {:.0f}/{:.0f} us", i ? ", " : "", toString(st), percentileUs(st, 0.5),
                       percentileUs(st, 0.99));
  }
  return out;
}

}  // namespace stickies::capture
