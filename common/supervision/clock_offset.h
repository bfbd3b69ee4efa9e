#pragma once
// The offset of another host's clock from this host's, NTP-style, from
// round trips over the network (the supervisors exchange them over LCM).
//
// One exchange: this host sends at t1 (its clock), the peer receives it at
// t2 and answers at t3 (the peer's clock), this host receives the answer at
// t4 (its clock). Then
//   offset = ((t2 - t1) + (t3 - t4)) / 2   the peer's clock minus this one's
//   delay  = (t4 - t1) - (t3 - t2)         the time on the wire, both ways
// exactly when both directions take as long. When they take d_out and
// d_back, the offset is off by (d_out - d_back) / 2, at most delay / 2:
// nothing on the wire can tell the two apart. Queueing only adds delay, so
// the estimate is the exchange with the smallest delay among the last
// `window`, and its error bound is half that delay.
//
// Inputs in, estimate out: no clock, no LCM. All times in microseconds.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace stickies {

struct ClockExchange {
  int64_t t1 = 0;  ///< request sent, this host's clock
  int64_t t2 = 0;  ///< request received, the peer's clock
  int64_t t3 = 0;  ///< answer sent, the peer's clock
  int64_t t4 = 0;  ///< answer received, this host's clock
  int64_t offsetUs() const { return ((t2 - t1) + (t3 - t4)) / 2; }
  int64_t delayUs() const { return (t4 - t1) - (t3 - t2); }
};

struct ClockOffsetEstimate {
  bool valid = false;         ///< at least one exchange
  int64_t offset_us = 0;      ///< the peer's clock minus this host's
  int64_t delay_us = 0;       ///< the round trip of the exchange used
  int64_t error_bound_us = 0; ///< |true offset - offset_us| <= this (delay / 2)
  int samples = 0;            ///< exchanges in the window
};

class ClockOffsetEstimator {
 public:
  /// `window`: how many of the latest exchanges are kept (>= 1).
  explicit ClockOffsetEstimator(int window = 16);
  /// False (ignored) for an exchange no pair of clocks can give: the answer
  /// received before the request was sent (t4 < t1), sent before the request
  /// was received (t3 < t2), or a round trip shorter than the peer's turn.
  bool add(const ClockExchange& e);
  ClockOffsetEstimate estimate() const;

 private:
  std::vector<ClockExchange> ring_;
  size_t next_ = 0, count_ = 0;
};

}  // namespace stickies
