#pragma once
// How many messages this process published, per LCM URL and channel, kept
// in a small memory-mapped file that survives kill -9 (the pages belong to
// the file, not to the process). scripts/soak compares the sums with what
// lcm-logger recorded (log completeness). Off unless lcm.publish_counts_dir
// is set; then LcmEndpoint::publish does a short linear search of at most
// kMaxChannels names and one increment per message.
//
// File DIR/<service>.<pid>.<n>.counts (n: the endpoint's number in the
// process), little-endian:
//   char url[256]                       NUL-padded
//   kMaxChannels x { char channel[56]; uint64_t count; }   channel "" = unused
#include <cstdint>
#include <string>
#include <vector>

namespace stickies::support {

class PublishCounts {
 public:
  static constexpr int kMaxChannels = 32;
  /// nullptr-like (disabled) when dir is empty; throws std::runtime_error naming the file.
  PublishCounts(const std::string& dir, const std::string& service, const std::string& url);
  ~PublishCounts();
  PublishCounts(const PublishCounts&) = delete;
  PublishCounts& operator=(const PublishCounts&) = delete;
  void count(const std::string& channel);

  /// One (URL, channel) total of one counts file.
  struct Count {
    std::string url, channel;
    uint64_t count = 0;
  };
  /// Every count in every DIR/*.counts file (the files of processes that
  /// were killed included); throws std::runtime_error naming a file that is
  /// not of the layout above.
  static std::vector<Count> readDir(const std::string& dir);

  /// lcm.publish_counts_dir and the service name, set once by runService.
  static void setProcessDefaults(const std::string& dir, const std::string& service);
  static const std::string& processDir();
  static const std::string& processService();

 private:
  struct Entry {
    char channel[56];
    uint64_t count;
  };
  uint8_t* map_ = nullptr;
  Entry* entries_ = nullptr;
  int used_ = 0;
  bool warned_ = false;
};

}  // namespace stickies::support
