#include "support/publish_counts.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <spdlog/spdlog.h>

namespace stickies::support {
namespace {
constexpr size_t kUrlBytes = 256;
std::string g_dir, g_service;
std::atomic<int> g_next{0};
}  // namespace

void PublishCounts::setProcessDefaults(const std::string& dir, const std::string& service) {
  g_dir = dir;
  g_service = service;
}
const std::string& PublishCounts::processDir() { return g_dir; }
const std::string& PublishCounts::processService() { return g_service; }

PublishCounts::PublishCounts(const std::string& dir, const std::string& service, const std::string& url) {
  if (dir.empty()) return;
  const std::string path = dir + "/" + service + "." + std::to_string(getpid()) + "." +
                           std::to_string(g_next.fetch_add(1)) + ".counts";
  const size_t bytes = kUrlBytes + sizeof(Entry) * kMaxChannels;
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("lcm.publish_counts_dir: cannot create '" + path + "': " + std::strerror(errno));
  if (ftruncate(fd, static_cast<off_t>(bytes)) != 0) {
    close(fd);
    throw std::runtime_error("lcm.publish_counts_dir: cannot size '" + path + "': " + std::strerror(errno));
  }
  void* m = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (m == MAP_FAILED) throw std::runtime_error("lcm.publish_counts_dir: cannot map '" + path + "'");
  map_ = static_cast<uint8_t*>(m);
  std::strncpy(reinterpret_cast<char*>(map_), url.c_str(), kUrlBytes - 1);
  entries_ = reinterpret_cast<Entry*>(map_ + kUrlBytes);
}

PublishCounts::~PublishCounts() {
  if (map_) munmap(map_, kUrlBytes + sizeof(Entry) * kMaxChannels);
}

void PublishCounts::count(const std::string& channel) {
  if (!entries_) return;
  for (int i = 0; i < used_; ++i)
    if (channel == entries_[i].channel) {
      ++entries_[i].count;
      return;
    }
  if (used_ == kMaxChannels || channel.size() >= sizeof(entries_[0].channel)) {
    if (!warned_) spdlog::warn("publish counts: no room for channel '{}': not counted", channel);
    warned_ = true;
    return;
  }
  std::strncpy(entries_[used_].channel, channel.c_str(), sizeof(entries_[0].channel) - 1);
  entries_[used_].count = 1;
  ++used_;
}

std::vector<PublishCounts::Count> PublishCounts::readDir(const std::string& dir) {
  std::vector<Count> out;
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".counts") files.push_back(e.path());
  if (ec) throw std::runtime_error("publish counts: cannot list '" + dir + "': " + ec.message());
  std::sort(files.begin(), files.end());
  const size_t bytes = kUrlBytes + sizeof(Entry) * kMaxChannels;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::vector<char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (data.size() != bytes)
      throw std::runtime_error("publish counts: '" + f.string() + "' has " + std::to_string(data.size()) +
                               " bytes, expected " + std::to_string(bytes));
    const std::string url(data.data(), strnlen(data.data(), kUrlBytes));
    for (int i = 0; i < kMaxChannels; ++i) {
      Entry e;
      std::memcpy(&e, data.data() + kUrlBytes + i * sizeof(Entry), sizeof e);
      const size_t len = strnlen(e.channel, sizeof e.channel);
      if (len == 0) continue;
      out.push_back({url, std::string(e.channel, len), e.count});
    }
  }
  return out;
}

}  // namespace stickies::support
