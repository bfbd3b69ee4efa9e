#pragma once
// One output of a loop service: the message type and the channel it goes
// out on, the stamps every loop message carries, and what the heartbeat
// reports about it.
//
// publish() stamps, in this order, input_utime (when given: the wall-clock
// time the service noted when its input arrived), then publish_utime = now,
// hands the message to the endpoint and counts it. stickies-analyze takes
// the per-stage latencies (capture_ms, surface_ms, ... in frames.csv) from
// these stamps, so publish_utime is taken last, just before the send.
//
// Counting: progress() is the number of messages handed to the endpoint and
// lastSeq() the seq the caller gave with the last of them (-1 before the
// first). A failed send is logged by the endpoint and counted all the same:
// the service did the work, and the heartbeat reports work done, not
// delivery. Pass both to Heartbeat::tick.
//
// Msg needs a publish_utime field (int64 us since the epoch); the
// input_utime overload needs an input_utime field too. Not thread-safe: one
// loop thread, like LcmEndpoint.
#include <cstdint>
#include <string>
#include <utility>

#include "support/clock.h"
#include "support/lcm_node.h"

namespace stickies::support {

template <typename Msg>
class StampedPublisher {
 public:
  /// `lcm` must outlive the publisher.
  StampedPublisher(LcmEndpoint& lcm, std::string channel) : lcm_(lcm), channel_(std::move(channel)) {}

  /// Stamps msg.publish_utime, publishes, counts `seq`; false when the
  /// endpoint could not send (still counted, see above).
  bool publish(Msg& msg, int64_t seq) {
    msg.publish_utime = nowUtime();
    const bool sent = lcm_.publish(channel_, msg);
    ++progress_;
    last_seq_ = seq;
    return sent;
  }

  /// The same, with msg.input_utime = input_utime set first.
  bool publish(Msg& msg, int64_t seq, int64_t input_utime) {
    msg.input_utime = input_utime;
    return publish(msg, seq);
  }

  const std::string& channel() const { return channel_; }
  int64_t progress() const { return progress_; }
  int64_t lastSeq() const { return last_seq_; }

 private:
  LcmEndpoint& lcm_;
  std::string channel_;
  int64_t progress_ = 0;
  int64_t last_seq_ = -1;
};

}  // namespace stickies::support
