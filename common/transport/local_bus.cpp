#include "transport/local_bus.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace stickies::transport {
namespace {

int64_t monoUs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

std::string errnoText(const std::string& what, const std::string& path) {
  return what + " '" + path + "': " + std::strerror(errno);
}

void makeDir(const std::string& path) {
  if (::mkdir(path.c_str(), 0770) != 0 && errno != EEXIST) throw std::runtime_error(errnoText("cannot create", path));
}

std::atomic<int> g_instance{0};

// The linux_dirent64 layout getdents64 fills (glibc 2.36 has no wrapper).
struct Dirent64 {
  uint64_t d_ino;
  int64_t d_off;
  unsigned short d_reclen;
  unsigned char d_type;
  char d_name[];
};

}  // namespace

uint64_t fnv1a64(const uint8_t* data, size_t n) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; ++i) {
    h ^= data[i];
    h *= 1099511628211ull;
  }
  return h;
}

bool LocalBus::validChannelName(const std::string& channel) {
  if (channel.empty() || channel.size() > 255) return false;
  for (char ch : channel) {
    const bool ok = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                    ch == '-' || ch == '.';
    if (!ok) return false;
  }
  return channel != "." && channel != "..";
}

LocalBus::LocalBus(const std::string& dir, int refresh_ms) : dir_(dir), refresh_us_(int64_t{refresh_ms} * 1000) {
  if (dir_.empty() || dir_[0] != '/') throw std::runtime_error("local bus directory must be an absolute path: '" + dir_ + "'");
  makeDir(dir_);
  makeDir(dir_ + "/sock");
  makeDir(dir_ + "/ch");
  self_name_ = std::to_string(::getpid()) + "." + std::to_string(g_instance.fetch_add(1));
  sock_path_ = dir_ + "/sock/" + self_name_;
  sockaddr_un addr{};
  if (sock_path_.size() >= sizeof addr.sun_path)
    throw std::runtime_error("local bus socket path too long (max " + std::to_string(sizeof addr.sun_path - 1) +
                             "): '" + sock_path_ + "'");
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(errnoText("cannot open a UNIX socket for", sock_path_));
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, sock_path_.c_str(), sock_path_.size() + 1);
  ::unlink(sock_path_.c_str());  // a dead process with our pid left it
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const std::string msg = errnoText("cannot bind", sock_path_);
    ::close(fd_);
    throw std::runtime_error(msg);
  }
  // Room for a burst: a tracker that is busy for a few frames must not make
  // its publishers' datagrams fail (they would still arrive over LCM).
  const int rcv = 4 << 20, snd = 2 << 20;
  if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &rcv, sizeof rcv) != 0)
    (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcv, sizeof rcv);
  if (::setsockopt(fd_, SOL_SOCKET, SO_SNDBUFFORCE, &snd, sizeof snd) != 0)
    (void)::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &snd, sizeof snd);
  send_buf_.resize(1 + 255 + kMaxPayload);
  recv_buf_.resize(1 + 255 + kMaxPayload + 1);
}

LocalBus::~LocalBus() {
  for (const std::string& link : joined_links_) ::unlink(link.c_str());
  for (auto& c : channels_)
    if (c->dir_fd >= 0) ::close(c->dir_fd);
  if (fd_ >= 0) ::close(fd_);
  ::unlink(sock_path_.c_str());
}

bool LocalBus::join(const std::string& channel) {
  if (!validChannelName(channel)) return false;
  const std::string cdir = dir_ + "/ch/" + channel;
  makeDir(cdir);
  const std::string link = cdir + "/" + self_name_;
  for (const std::string& l : joined_links_)
    if (l == link) return true;
  ::unlink(link.c_str());
  if (::symlink(sock_path_.c_str(), link.c_str()) != 0) throw std::runtime_error(errnoText("cannot create", link));
  joined_links_.push_back(link);
  return true;
}

LocalBus::Channel& LocalBus::channelFor(const std::string& name) {
  for (auto& c : channels_)
    if (c->name == name) return *c;
  auto c = std::make_unique<Channel>();
  c->name = name;
  c->dir = dir_ + "/ch/" + name;
  c->peers.reserve(kMaxPeers);
  channels_.push_back(std::move(c));
  return *channels_.back();
}

void LocalBus::refresh(Channel& c) {
  c.peers.clear();
  if (c.dir_fd < 0) {
    c.dir_fd = ::open(c.dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (c.dir_fd < 0) return;  // nobody joined yet
  }
  if (::lseek(c.dir_fd, 0, SEEK_SET) != 0) return;
  alignas(8) char buf[4096];
  const size_t dlen = 6 + c.name.size();  // "/ch/" + name + "/"
  for (;;) {
    const long n = ::syscall(SYS_getdents64, c.dir_fd, buf, sizeof buf);
    if (n <= 0) break;
    for (long off = 0; off < n;) {
      const auto* d = reinterpret_cast<const Dirent64*>(buf + off);
      off += d->d_reclen;
      const size_t len = std::strlen(d->d_name);
      if (d->d_name[0] == '.' || c.peers.size() >= kMaxPeers) continue;
      if (len == self_name_.size() && std::memcmp(d->d_name, self_name_.data(), len) == 0) continue;
      sockaddr_un a{};
      const size_t total = dir_.size() + dlen - 2 + len;
      if (total + 1 >= sizeof a.sun_path) continue;
      a.sun_family = AF_UNIX;
      char* p = a.sun_path;
      std::memcpy(p, dir_.data(), dir_.size());
      p += dir_.size();
      std::memcpy(p, "/ch/", 4);
      p += 4;
      std::memcpy(p, c.name.data(), c.name.size());
      p += c.name.size();
      *p++ = '/';
      std::memcpy(p, d->d_name, len);
      p[len] = 0;
      c.peers.push_back(a);
    }
  }
}

int LocalBus::publish(const std::string& channel, const uint8_t* data, size_t n) {
  if (n > kMaxPayload || channel.empty() || channel.size() > 255) return 0;
  Channel& c = channelFor(channel);
  const int64_t now = monoUs();
  if (now >= c.next_refresh_us) {
    refresh(c);
    c.next_refresh_us = now + refresh_us_;
  }
  if (c.peers.empty()) return 0;
  send_buf_[0] = static_cast<uint8_t>(channel.size());
  std::memcpy(send_buf_.data() + 1, channel.data(), channel.size());
  std::memcpy(send_buf_.data() + 1 + channel.size(), data, n);
  const size_t total = 1 + channel.size() + n;
  int reached = 0;
  for (size_t i = 0; i < c.peers.size();) {
    const sockaddr_un& a = c.peers[i];
    if (::sendto(fd_, send_buf_.data(), total, MSG_DONTWAIT | MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&a),
                 sizeof a) == static_cast<ssize_t>(total)) {
      ++reached;
      ++counters_.sent;
      ++i;
      continue;
    }
    if (errno == ECONNREFUSED || errno == ENOENT) {
      // The peer died without leaving (SIGKILL): remove its entry and socket
      // so that no publisher tries it again.
      char target[sizeof a.sun_path];
      const ssize_t tl = ::readlink(a.sun_path, target, sizeof target - 1);
      if (::unlink(a.sun_path) == 0) ++counters_.peers_removed;
      if (tl > 0) {
        target[tl] = 0;
        ::unlink(target);
      }
      c.peers[i] = c.peers.back();
      c.peers.pop_back();
      continue;
    }
    ++counters_.send_failures;  // EAGAIN (its buffer is full): LCM carries it
    ++i;
  }
  return reached;
}

bool LocalBus::receive(Datagram& out) {
  for (;;) {
    const ssize_t n = ::recv(fd_, recv_buf_.data(), recv_buf_.size(), MSG_DONTWAIT);
    if (n < 0) return false;
    const auto len = static_cast<size_t>(n);
    if (len < 2 || static_cast<size_t>(recv_buf_[0]) + 1 > len || recv_buf_[0] == 0 || len >= recv_buf_.size()) {
      ++counters_.malformed;
      continue;
    }
    const size_t cl = recv_buf_[0];
    out.channel = reinterpret_cast<const char*>(recv_buf_.data() + 1);
    out.channel_len = cl;
    out.data = recv_buf_.data() + 1 + cl;
    out.size = len - 1 - cl;
    ++counters_.received;
    return true;
  }
}

DuplicateFilter::DuplicateFilter(size_t window) : ring_(window ? window : 1) {}

bool DuplicateFilter::firstCopy(const uint8_t* data, size_t n, Path path) {
  const uint64_t h = fnv1a64(data, n);
  const auto size = static_cast<uint32_t>(n);
  for (Entry& e : ring_) {
    if (e.path != 0 && e.path != path && e.hash == h && e.size == size) {
      e.path = 0;  // matched once: a third identical copy is a new message
      ++dropped_;
      return false;
    }
  }
  ring_[next_] = Entry{h, size, static_cast<uint8_t>(path)};
  next_ = (next_ + 1) % ring_.size();
  return true;
}

}  // namespace stickies::transport
