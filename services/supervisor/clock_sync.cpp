#include "clock_sync.h"

#include <spdlog/spdlog.h>

#include "stickies/clock_offset_t.hpp"
#include "support/clock.h"

namespace stickies::supervisor {
namespace {
constexpr int64_t kRequestPeriodUs = 200000;
constexpr int64_t kPublishPeriodUs = 1000000;
}  // namespace

ClockSync::ClockSync(support::LcmEndpoint& lcm, const Channels& ch, std::string host)
    : lcm_(lcm), ch_(ch), host_(std::move(host)) {
  lcm_.subscribe<clock_sync_t>(ch_.clock_sync, [this](const clock_sync_t& m, int64_t) { onMessage(m); });
}

ClockSync::~ClockSync() {
  for (const auto& [peer, est] : peers_) {
    const ClockOffsetEstimate e = est.estimate();
    if (e.valid)
      spdlog::info("supervisor: clock of host {}: {:+.3f} ms from this one's (+- {:.3f} ms, {} exchanges)", peer,
                   e.offset_us / 1e3, e.error_bound_us / 1e3, e.samples);
  }
}

void ClockSync::onMessage(const clock_sync_t& m) {
  const int64_t received = support::nowUtime();
  if (m.from_host == host_) return;  // our own, looped back
  if (m.kind == clock_sync_t::REQUEST) {
    out_.from_host = host_;
    out_.to_host = m.from_host;
    out_.kind = clock_sync_t::ANSWER;
    out_.request_id = m.request_id;
    out_.t1 = m.t1;
    out_.t2 = received;
    out_.t3 = out_.utime = support::nowUtime();
    lcm_.publish(ch_.clock_sync, out_);
    return;
  }
  if (m.kind != clock_sync_t::ANSWER || m.to_host != host_) return;
  ClockOffsetEstimator& est = peers_[m.from_host];
  const bool first = !est.estimate().valid;
  if (!est.add(ClockExchange{m.t1, m.t2, m.t3, received})) return;
  if (first) {
    const ClockOffsetEstimate e = est.estimate();
    spdlog::info("supervisor: clock of host {}: {:+.3f} ms from this one's (+- {:.3f} ms)", m.from_host,
                 e.offset_us / 1e3, e.error_bound_us / 1e3);
  }
}

void ClockSync::tick() {
  const int64_t now = support::nowUtime();
  if (now >= next_request_us_) {
    next_request_us_ = now + kRequestPeriodUs;
    out_.from_host = host_;
    out_.to_host.clear();
    out_.kind = clock_sync_t::REQUEST;
    out_.request_id = ++request_id_;
    out_.t2 = out_.t3 = 0;
    out_.t1 = out_.utime = support::nowUtime();
    lcm_.publish(ch_.clock_sync, out_);
  }
  if (now < next_publish_us_) return;
  next_publish_us_ = now + kPublishPeriodUs;
  for (const auto& [peer, est] : peers_) {
    const ClockOffsetEstimate e = est.estimate();
    if (!e.valid) continue;
    clock_offset_t o{};
    o.utime = support::nowUtime();
    o.host = host_;
    o.peer = peer;
    o.offset_us = e.offset_us;
    o.delay_us = e.delay_us;
    o.error_bound_us = e.error_bound_us;
    o.samples = e.samples;
    lcm_.publish(ch_.clock_offset, o);
  }
}

}  // namespace stickies::supervisor
