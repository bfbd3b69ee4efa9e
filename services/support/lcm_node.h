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
#include <poll.h>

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
#include "support/fault_injection.h"
#include "support/lcm_decode.h"
#include "support/publish_counts.h"
#include "transport/local_bus.h"
#include "util/channels.h"
#include "util/config.h"

namespace stickies::support {

/// The control and bulk LCM URLs of a config (lcm.url, lcm.bulk_url) and
/// the same-host fast path (lcm.local_bus: "auto" = a directory in /dev/shm
/// named after the URL, "off", or an absolute directory; see
/// transport/local_bus.h and docs/realtime.md).
/// lcm.url unset: LCM's convention, the environment's LCM_DEFAULT_URL, when
/// set and not empty; else the default below (lcm.bulk_url has no variable).
/// A URL whose ttl is above 0 reaches other machines, and LCM has no
/// authentication: the URL used (config, variable or default) is a
/// ConfigError unless lcm.multi_host is true.
/// lcm.groups: channels moved off the control URL onto udpm groups of
/// their own. LCM hands every datagram on a URL to every process that joined
/// it, whatever it subscribed to; a channel on its own group (port) wakes only
/// its subscribers. Each entry: {port_offset: N, channels: [NAME, ...]}; its
/// URL is the control URL with the port moved by N (after run.instance).
/// Every channel not listed stays on the control URL. A grouped channel is
/// published on its group only and subscribed on both its group and the
/// control URL, so publishers that do not know the groups (lcm-logplayer,
/// raw LCM tools, a peer without lcm.groups) still reach its subscribers. The loggers record
/// each group and merge them into loop.lcmlog (supervision/recording.h).
/// At most this many (each is one more descriptor an endpoint waits on).
inline constexpr size_t kMaxLcmGroups = 12;
struct LcmGroup {
  std::string url;
  std::vector<std::string> channels;
};
struct LcmUrls {
  std::string control = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";
  std::string bulk = "udpm://239.255.76.67:7668?ttl=0&recv_buf_size=16777216";
  std::string local_bus = "auto";
  std::vector<LcmGroup> groups;  ///< empty: every control channel on the control URL
};
LcmUrls parseLcmUrls(const Config& root);
/// The same with the value of LCM_DEFAULT_URL given (nullptr or "": unset).
LcmUrls parseLcmUrls(const Config& root, const char* lcm_default_url);
/// The ttl of an LCM URL ("...?ttl=N&..."); 0 when absent (LCM's default).
int lcmUrlTtl(const std::string& url);

class LcmEndpoint {
 public:
  /// Throws std::runtime_error naming the URL when LCM cannot be opened.
  /// `local_bus`: "auto", "off" or a directory (see LcmUrls); "" = the
  /// process default (setDefaultLocalBus; "off" unless runService set it).
  /// `url` equal to the control URL given to setDefaultGroups: the channels
  /// of those groups are published and subscribed on their group's URL.
  explicit LcmEndpoint(const std::string& url, const std::string& local_bus = "");
  /// The URL's own LCM (not the groups': poll with pollFds()).
  lcm::LCM& lcm() { return lcm_; }
  const std::string& url() const { return url_; }
  static void setDefaultLocalBus(const std::string& mode);
  /// The groups of the endpoints later made on `control_url` (runService
  /// and the supervisor set them from lcm.groups).
  static void setDefaultGroups(const std::string& control_url, const std::vector<LcmGroup>& groups);
  /// The descriptors to wait on for this endpoint's messages (its LCM, the
  /// groups it receives on, the local bus) into `out`; returns how many
  /// (at most kMaxPollFds).
  static constexpr int kMaxPollFds = 16;
  static_assert(static_cast<int>(kMaxLcmGroups) + 2 <= kMaxPollFds, "the URL's LCM, every group and the bus");
  int pollFds(pollfd* out);
  /// The bus directory for `url` under `mode`; "" when off.
  static std::string localBusDir(const std::string& url, const std::string& mode);
  /// The local bus, or null when off.
  const transport::LocalBus* localBus() const { return bus_.get(); }

  /// Encodes into a reused buffer and publishes; false (logged) on failure.
  template <typename Msg>
  bool publish(const std::string& channel, const Msg& msg) {
    const int n = msg.getEncodedSize();
    if (n < 0) return false;
    if (buffer_.size() < static_cast<size_t>(n)) buffer_.resize(static_cast<size_t>(n));
    if (msg.encode(buffer_.data(), 0, n) != n) return false;
    return publishBytes(channel, buffer_.data(), static_cast<size_t>(n));
  }

  /// Publishes an encoded message (local peers, LCM, publish counts).
  bool publishBytes(const std::string& channel, const uint8_t* data, size_t n);

  /// Handler gets the raw bytes of each message once (whichever path
  /// brought it first) and the receive time; for tools and benchmarks.
  void subscribeBytes(const std::string& channel, std::function<void(const uint8_t*, size_t, int64_t)> handler);

  /// Handler gets the decoded message (owned by the subscription, valid
  /// during the call) and the receive time (us since the epoch).
  template <typename Msg>
  void subscribe(const std::string& channel, std::function<void(const Msg&, int64_t recv_utime)> handler) {
    auto sub = std::make_unique<Typed<Msg>>();
    sub->handler = std::move(handler);
    sub->channel = channel;
    sub->malformed = &malformed_;
    // The C API: lcm::LCM's C++ dispatch builds a std::string of the channel
    // name for every message, a heap allocation for names longer than 15
    // characters (STICKIES_FIDUCIAL, STICKIES_SIM_CAMERA, ...).
    sub->on_lcm = &Typed<Msg>::onMessage;
    addSubscription(std::move(sub));
  }

  /// A warm spare (`--standby`, support/standby.h): every endpoint of the
  /// process records its subscriptions without joining anything (no socket
  /// receives a message for it), and the first handle(), drain(), wait() or
  /// publish of any endpoint waits there for the promotion; then the
  /// subscriptions are made and it goes on. So a spare builds everything its
  /// constructors build, never publishes and is never sent a message before
  /// it is promoted. Stopped instead (SIGTERM), those calls return 0 / false
  /// and the service's stop is requested.
  static void holdUntilPromoted(const std::string& service);

  /// Waits up to `timeout_ms` for messages and dispatches them; returns the
  /// number of dispatch rounds (0 on timeout), -1 on an LCM error.
  int handle(int timeout_ms);
  /// Dispatches every message already waiting (LCM and local), without
  /// blocking; returns how many.
  int drain();
  /// Waits up to `timeout_us` (ppoll: microsecond resolution) for a message,
  /// then drains; returns how many were dispatched (0 on timeout).
  int wait(int64_t timeout_us);
  uint64_t malformed() const { return malformed_; }
  /// Second copies dropped (the local bus and LCM both delivered them).
  uint64_t duplicatesDropped() const;

 private:
  struct Sub {
    virtual ~Sub() = default;
    virtual void deliver(const uint8_t* data, size_t n, int64_t recv_utime) = 0;
    /// Drops the second copy of a message that came both ways.
    bool firstCopy(const void* data, size_t n, transport::DuplicateFilter::Path path) {
      return !dedup || filter.firstCopy(static_cast<const uint8_t*>(data), n, path);
    }
    std::string channel;
    bool dedup = false;
    transport::DuplicateFilter filter;
    lcm_msg_handler_t on_lcm = nullptr;  ///< the C callback, for the subscription made now or at promotion
    bool attached = false;
  };
  /// Subscribes `sub` now, or at the promotion of a waiting spare.
  void addSubscription(std::unique_ptr<Sub> sub);
  void attach(Sub& sub);
  /// False when the process is a spare that was stopped before promotion.
  bool passGate() { return !gated_ || openGate(); }
  bool openGate();
  template <typename Msg>
  struct Typed : Sub {
    Msg msg;
    std::function<void(const Msg&, int64_t)> handler;
    uint64_t* malformed = nullptr;
    static void onMessage(const lcm_recv_buf_t* rb, const char*, void* user) {
      auto* self = static_cast<Typed*>(user);
      if (!self->firstCopy(rb->data, rb->data_size, transport::DuplicateFilter::kLcm)) return;
      self->deliver(static_cast<const uint8_t*>(rb->data), rb->data_size, rb->recv_utime);
    }
    /// Once per message, whichever path brought it first.
    void deliver(const uint8_t* data, size_t n, int64_t recv_utime) override {
      if (faults::active() && faults::intercept()) return;  // scripts/soak only (faults.enabled)
      if (decodeMessage(msg, data, n) < 0) {
        const uint64_t count = ++*malformed;
        if (count < 10 || count % 1000 == 0)
          spdlog::warn("{}: malformed message ({} bytes) dropped ({} so far)", channel, n, count);
        return;
      }
      handler(msg, recv_utime);
    }
  };
  struct Raw : Sub {
    std::function<void(const uint8_t*, size_t, int64_t)> handler;
    static void onMessage(const lcm_recv_buf_t* rb, const char*, void* user);
    void deliver(const uint8_t* data, size_t n, int64_t recv_utime) override { handler(data, n, recv_utime); }
  };
  int drainLocal();
  /// A group's LCM, made at the first publish or subscription on it.
  struct Group {
    std::string url;
    std::vector<std::string> channels;
    std::unique_ptr<lcm::LCM> lcm;
    bool receiving = false;  ///< a subscription was made on it
  };
  /// The LCM that carries `channel` (a group's, else lcm_); null when a group's cannot be opened.
  lcm::LCM* lcmFor(const std::string& channel, bool subscribing);
  /// Dispatches one message of each LCM (the URL's, the groups') that has one
  /// waiting; how many, -1 on an LCM error.
  int drainLcm();
  std::vector<Group> groups_;
  bool gated_ = false;  ///< a spare's endpoint, not yet past its promotion
  /// LCM drops the 31st message queued for a subscription that has not been
  /// dispatched yet (silently, in user space); a process descheduled for a
  /// few ms on a loaded machine lost messages that way. The deeper queue
  /// stays within the duplicate filter's window, so that a late LCM copy of
  /// a message the local bus delivered is still recognised.
  static constexpr int kQueueCapacity = 256;
  static_assert(kQueueCapacity <= static_cast<int>(transport::DuplicateFilter::kDefaultWindow),
                "a queued LCM copy must stay within the duplicate filter's window");
  static void deepenQueue(lcm_subscription_t* sub) {
    if (sub) lcm_subscription_set_queue_capacity(sub, kQueueCapacity);
  }
  std::string url_;
  lcm::LCM lcm_;
  std::unique_ptr<transport::LocalBus> bus_;
  std::vector<uint8_t> buffer_;
  std::vector<std::unique_ptr<Sub>> subs_;
  uint64_t malformed_ = 0;
  std::unique_ptr<PublishCounts> counts_;  ///< lcm.publish_counts_dir set: what this endpoint published
};

/// STICKIES_HEARTBEAT at a fixed period, from the service's own loop.
/// This machine's host name (heartbeats, supervisor status, requests' source).
std::string hostName();

class Heartbeat {
 public:
  /// period_s < 0: the process default (heartbeat.period_s of the config,
  /// set by runService; 0.5 s otherwise).
  Heartbeat(LcmEndpoint& lcm, std::string channel, std::string service, double period_s = -1);
  ~Heartbeat();
  Heartbeat(const Heartbeat&) = delete;
  Heartbeat& operator=(const Heartbeat&) = delete;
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
  int statm_fd_ = -1;
  long page_kb_ = 4;
  int32_t residentKb() const;
};

}  // namespace stickies::support
