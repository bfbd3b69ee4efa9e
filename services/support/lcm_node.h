#pragma once
// One service's LCM endpoint: the control URL from the config, typed
// publish without a per-message allocation, typed subscriptions that decode
// into a message kept by the subscription (its buffers are reused, so a
// steady stream of one size allocates nothing), malformed messages counted
// and logged (rate-limited) instead of reaching the handler, and the
// heartbeat every service publishes.
//
// Threading: everything runs on the thread that calls handle(); handlers
// must not block.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include "stickies/heartbeat_t.hpp"
#include "support/clock.h"
#include "support/lcm_decode.h"
#include "util/channels.h"
#include "util/config.h"

namespace stickies::svc {

/// The control and bulk LCM URLs of a config (lcm.url, lcm.bulk_url).
struct LcmUrls {
  std::string control = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";
  std::string bulk = "udpm://239.255.76.67:7668?ttl=0&recv_buf_size=16777216";
};
LcmUrls parseLcmUrls(const Config& root);

class LcmEndpoint {
 public:
  /// Throws std::runtime_error naming the URL when LCM cannot be opened.
  explicit LcmEndpoint(const std::string& url);
  lcm::LCM& lcm() { return lcm_; }
  const std::string& url() const { return url_; }

  /// Encodes into a reused buffer and publishes; false (logged) on failure.
  template <typename Msg>
  bool publish(const std::string& channel, const Msg& msg) {
    const int n = msg.getEncodedSize();
    if (n < 0) return false;
    if (buffer_.size() < static_cast<size_t>(n)) buffer_.resize(static_cast<size_t>(n));
    if (msg.encode(buffer_.data(), 0, n) != n) return false;
    if (lcm_.publish(channel, buffer_.data(), static_cast<unsigned>(n)) != 0) {
      spdlog::warn("LCM publish on {} failed", channel);
      return false;
    }
    return true;
  }

  /// Handler gets the decoded message (owned by the subscription, valid
  /// during the call) and the receive time (us since the epoch).
  template <typename Msg>
  void subscribe(const std::string& channel, std::function<void(const Msg&, int64_t recv_utime)> handler) {
    auto sub = std::make_unique<Typed<Msg>>();
    sub->handler = std::move(handler);
    sub->channel = channel;
    sub->malformed = &malformed_;
    lcm_.subscribe(channel, &Typed<Msg>::onMessage, sub.get());
    subs_.push_back(std::move(sub));
  }

  /// Waits up to `timeout_ms` for messages and dispatches them; returns the
  /// number of dispatch rounds (0 on timeout), -1 on an LCM error.
  int handle(int timeout_ms) { return lcm_.handleTimeout(timeout_ms); }
  uint64_t malformed() const { return malformed_; }

 private:
  struct Sub {
    virtual ~Sub() = default;
  };
  template <typename Msg>
  struct Typed : Sub {
    Msg msg;
    std::function<void(const Msg&, int64_t)> handler;
    std::string channel;
    uint64_t* malformed = nullptr;
    void onMessage(const lcm::ReceiveBuffer* rb, const std::string&) {
      if (decodeMessage(msg, rb->data, rb->data_size) < 0) {
        ++*malformed;
        if (*malformed < 10 || *malformed % 1000 == 0)
          spdlog::warn("{}: malformed message ({} bytes) dropped ({} so far)", channel, rb->data_size, *malformed);
        return;
      }
      handler(msg, rb->recv_utime);
    }
  };
  std::string url_;
  lcm::LCM lcm_;
  std::vector<uint8_t> buffer_;
  std::vector<std::unique_ptr<Sub>> subs_;
  uint64_t malformed_ = 0;
};

/// STICKIES_HEARTBEAT at a fixed period, from the service's own loop.
class Heartbeat {
 public:
  /// period_s < 0: the process default (heartbeat.period_s of the config,
  /// set by runService; 0.5 s otherwise).
  Heartbeat(LcmEndpoint& lcm, std::string channel, std::string service, double period_s = -1);
  static void setDefaultPeriod(double period_s);
  /// Call often (every loop round); publishes when the period has elapsed
  /// or the state changed.
  void tick(int64_t progress, int64_t last_seq, int8_t state = heartbeat_t::RUNNING);

 private:
  LcmEndpoint& lcm_;
  std::string channel_;
  heartbeat_t msg_;
  int64_t period_us_;
  int64_t next_us_ = 0;
};

}  // namespace stickies::svc
