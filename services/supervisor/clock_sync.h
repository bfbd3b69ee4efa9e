#pragma once
// The supervisor's clock exchange with the other hosts' supervisors
// (lcmtypes/clock_sync_t.lcm): a REQUEST every 0.2 s, an ANSWER at once to
// every other host's request, and per peer the NTP-style estimate
// (supervision/clock_offset.h) published on STICKIES_CLOCK_OFFSET once a
// second (clock_offset_t) and logged when it first appears and at exit.
// The stamps are support::nowUtime(): the clock the services stamp with,
// including an injected STICKIES_CLOCK_OFFSET_US (support/clock.h).
#include <cstdint>
#include <map>
#include <string>

#include "stickies/clock_sync_t.hpp"
#include "supervision/clock_offset.h"
#include "support/lcm_node.h"
#include "util/channels.h"

namespace stickies::supervisor {

class ClockSync {
 public:
  /// `host`: this supervisor's --host (never empty).
  ClockSync(support::LcmEndpoint& lcm, const Channels& ch, std::string host);
  ~ClockSync();
  ClockSync(const ClockSync&) = delete;
  ClockSync& operator=(const ClockSync&) = delete;
  /// Call every loop round: sends the request and the estimates when due.
  void tick();

 private:
  void onMessage(const clock_sync_t& m);
  support::LcmEndpoint& lcm_;
  Channels ch_;
  std::string host_;
  std::map<std::string, ClockOffsetEstimator> peers_;
  clock_sync_t out_{};
  int64_t request_id_ = 0, next_request_us_ = 0, next_publish_us_ = 0;
};

}  // namespace stickies::supervisor
