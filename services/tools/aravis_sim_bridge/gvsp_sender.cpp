#include "gvsp_sender.h"

#include <arpa/inet.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace stickies::aravis_bridge {
namespace {

// GVSP 1.x (the layout Aravis' fake camera sends, arvgvsp.c): a header of
// status (16), block id (16), content type (8) and packet id (24), big endian.
constexpr uint8_t kLeader = 1, kTrailer = 2, kPayload = 3;
constexpr uint16_t kPayloadTypeImage = 1;
constexpr size_t kHeader = 8;
constexpr size_t kLeaderData = 36;   // flags, payload type, time stamp, pixel format, size, offsets, padding
constexpr size_t kTrailerData = 8;   // payload type (32), size y
constexpr size_t kSlot = kHeader + kLeaderData;  // bytes kept per packet for its header
constexpr size_t kOverhead = 20 + 8 + kHeader;   // IP + UDP + GVSP
constexpr size_t kBatch = 64;                    // packets per sendmmsg

void put16(uint8_t* p, uint16_t v) {
  v = htons(v);
  std::memcpy(p, &v, 2);
}
void put32(uint8_t* p, uint32_t v) {
  v = htonl(v);
  std::memcpy(p, &v, 4);
}

void header(uint8_t* p, uint16_t block, uint8_t type, uint32_t packet_id) {
  put16(p, 0);  // status: success
  put16(p + 2, block);
  put32(p + 4, (static_cast<uint32_t>(type) << 24) | (packet_id & 0xffffff));
}

}  // namespace

GvspSender::GvspSender() {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("aravis_bridge: no UDP socket for GVSP: ") + std::strerror(errno));
  const int sndbuf = 4 << 20;  // a whole frame queued at once
  ::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
}

GvspSender::~GvspSender() {
  if (fd_ >= 0) ::close(fd_);
}

bool GvspSender::send(const GvspFrame& f, const sockaddr_in& to, uint32_t packet_size, std::string* error) {
  const size_t payload = f.bytes;
  const size_t per_packet = packet_size > kOverhead + 64 ? packet_size - kOverhead : 1400;
  const size_t n_data = (payload + per_packet - 1) / per_packet;
  const size_t n = n_data + 2;
  // Grown once, to the largest frame: nothing is allocated per frame after it.
  if (headers_.size() < n * kSlot) headers_.resize(n * kSlot);
  if (iov_.size() < 2 * n) iov_.resize(2 * n);
  if (msgs_.size() < n) msgs_.resize(n);
  std::vector<iovec>& iov = iov_;
  std::vector<mmsghdr>& msgs = msgs_;
  for (size_t i = 0; i < n; ++i) {
    uint8_t* h = headers_.data() + i * kSlot;
    mmsghdr& m = msgs[i];
    std::memset(&m, 0, sizeof m);
    m.msg_hdr.msg_name = const_cast<sockaddr_in*>(&to);
    m.msg_hdr.msg_namelen = sizeof to;
    m.msg_hdr.msg_iov = &iov[2 * i];
    iov[2 * i].iov_base = h;
    if (i == 0) {
      header(h, f.frame_id, kLeader, 0);
      uint8_t* d = h + kHeader;
      put16(d, 0);  // flags
      put16(d + 2, kPayloadTypeImage);
      put32(d + 4, static_cast<uint32_t>(f.timestamp >> 32));
      put32(d + 8, static_cast<uint32_t>(f.timestamp & 0xffffffffu));
      put32(d + 12, f.pixel_format);
      put32(d + 16, f.width);
      put32(d + 20, f.height);
      put32(d + 24, f.x_offset);
      put32(d + 28, f.y_offset);
      put16(d + 32, 0);  // padding x, y
      put16(d + 34, 0);
      iov[0].iov_len = kHeader + kLeaderData;
      m.msg_hdr.msg_iovlen = 1;
    } else if (i == n - 1) {
      header(h, f.frame_id, kTrailer, static_cast<uint32_t>(i));
      put32(h + kHeader, kPayloadTypeImage);
      put32(h + kHeader + 4, f.height);
      iov[2 * i].iov_len = kHeader + kTrailerData;
      m.msg_hdr.msg_iovlen = 1;
    } else {
      header(h, f.frame_id, kPayload, static_cast<uint32_t>(i));
      const size_t off = (i - 1) * per_packet;
      iov[2 * i].iov_len = kHeader;
      iov[2 * i + 1].iov_base = const_cast<uint8_t*>(f.pixels + off);
      iov[2 * i + 1].iov_len = std::min(per_packet, payload - off);
      m.msg_hdr.msg_iovlen = 2;
    }
  }
  for (size_t sent = 0; sent < n;) {
    const int k = ::sendmmsg(fd_, msgs.data() + sent, static_cast<unsigned>(std::min(kBatch, n - sent)), 0);
    if (k < 0) {
      if (errno == EINTR) continue;
      if (error) *error = std::string("sendmmsg: ") + std::strerror(errno);
      return false;
    }
    sent += static_cast<size_t>(k);
  }
  return true;
}

}  // namespace stickies::aravis_bridge
