#pragma once
// A same-host fast path for small LCM messages (docs/realtime.md, "The local
// bus"). LCM over UDP multicast costs two wake-ups per message on the
// receiver (LCM's receive thread, then the handle loop) and ~60-90 us per hop
// on these machines; a UNIX datagram to the receiving process itself costs
// one wake-up and ~15 us. So a co-located publisher sends each message twice:
// over LCM, which stays the contract (lcm-logger, lcm-spy, remote peers,
// replays), and as a datagram to every local process that joined the
// channel. The receiver keeps whichever copy arrives first (see
// DuplicateFilter) and drops the other.
//
// Discovery is a directory (on tmpfs, e.g. /dev/shm/stickies-bus-<id>):
//   sock/<pid>.<n>               the receiving socket of one bus instance
//   ch/<channel>/<pid>.<n>       a symlink to it, one per joined channel
// A publisher lists ch/<channel>/ at most every `refresh_ms` and sends to
// each entry; an entry whose socket is gone (the process died) is removed.
// Datagram: [1 byte channel length][channel][payload]. A message larger than
// kMaxPayload (or than the kernel allows), a full receive buffer or an
// unknown peer fall back to LCM alone; nothing is lost, only the fast path
// (and, for that one message, the order relative to the publisher's next
// ones: see kMaxPayload).
//
// No heap allocation per message after a channel's first use. Not
// thread-safe: one thread publishes and receives (the service's loop).
#include <sys/un.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace stickies::transport {

class LocalBus {
 public:
  /// Large enough for templates_t (~100 KB): a message that cannot go by
  /// the bus would be overtaken by the publisher's later small ones, and
  /// lock-step runs rely on one publisher's messages arriving in order. The
  /// kernel caps a datagram at the socket's send buffer: SO_SNDBUFFORCE
  /// when permitted, else 2 x net.core.wmem_max (~416 KB by default).
  static constexpr size_t kMaxPayload = 1024 * 1024;
  static constexpr size_t kMaxPeers = 32;

  /// Opens (creating `dir` if needed, mode 0770) and binds this instance's
  /// socket. Throws std::runtime_error naming the path on failure.
  LocalBus(const std::string& dir, int refresh_ms = 100);
  ~LocalBus();
  LocalBus(const LocalBus&) = delete;
  LocalBus& operator=(const LocalBus&) = delete;

  /// Receive socket, for poll(); readable when datagrams wait.
  int fd() const { return fd_; }
  const std::string& dir() const { return dir_; }

  /// Announces that this process wants `channel` (a plain name, 1-255
  /// characters of [A-Za-z0-9_.-]); false for other names (they stay
  /// LCM-only).
  bool join(const std::string& channel);

  /// Sends to every other local member of `channel`. Returns the number of
  /// peers reached; 0 when none, or the message is too large.
  int publish(const std::string& channel, const uint8_t* data, size_t n);

  struct Datagram {
    const char* channel = nullptr;
    size_t channel_len = 0;
    const uint8_t* data = nullptr;
    size_t size = 0;
  };
  /// Non-blocking; false when nothing waits. The views stay valid until the
  /// next call. Malformed datagrams are counted and skipped.
  bool receive(Datagram& out);

  struct Counters {
    uint64_t sent = 0, send_failures = 0, received = 0, malformed = 0, peers_removed = 0;
  };
  const Counters& counters() const { return counters_; }

  static bool validChannelName(const std::string& channel);

 private:
  struct Channel {
    std::string name, dir;  // dir: <bus>/ch/<name>, built once
    int dir_fd = -1;
    int64_t next_refresh_us = 0;
    std::vector<sockaddr_un> peers;  // capacity kMaxPeers, reserved once
  };
  Channel& channelFor(const std::string& name);
  void refresh(Channel& c);

  std::string dir_, self_name_, sock_path_;
  int fd_ = -1;
  int64_t refresh_us_;
  std::vector<std::unique_ptr<Channel>> channels_;
  std::vector<std::string> joined_links_;
  std::vector<uint8_t> send_buf_, recv_buf_;
  Counters counters_;
};

/// Remembers the last `window` messages of one channel (hash + length) with
/// the path each came by, so that the second copy of a message (the other
/// path) is recognised and dropped, while two identical messages that came
/// by the same path are both kept (a repeated command is not a duplicate).
class DuplicateFilter {
 public:
  enum Path : uint8_t { kLcm = 1, kLocal = 2 };
  static constexpr size_t kDefaultWindow = 256;
  explicit DuplicateFilter(size_t window = kDefaultWindow);
  /// True when this is the first copy (deliver it), false when the other
  /// path already delivered it (drop it).
  bool firstCopy(const uint8_t* data, size_t n, Path path);
  uint64_t dropped() const { return dropped_; }

 private:
  struct Entry {
    uint64_t hash = 0;
    uint32_t size = 0;
    uint8_t path = 0;  // 0 = empty or already matched
  };
  std::vector<Entry> ring_;
  size_t next_ = 0;
  uint64_t dropped_ = 0;
};

/// 64-bit FNV-1a, the filter's hash.
uint64_t fnv1a64(const uint8_t* data, size_t n);

}  // namespace stickies::transport
