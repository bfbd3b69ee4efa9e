#pragma once
// One image frame as GigE Vision stream (GVSP 1.x, standard ids) packets:
// a leader (frame id, time stamp, pixel format, size), the pixels in
// payload packets of the negotiated packet size, a trailer; sent to the
// client's stream address from a UDP socket of our own with sendmmsg, at
// once when called (no trigger grid, no polling thread). The pixels are
// not copied in user space (one iovec per packet points into them).
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/uio.h>

#include <cstdint>
#include <string>
#include <vector>

namespace stickies::aravis_bridge {

struct GvspFrame {
  uint16_t frame_id = 1;        ///< GigE Vision 1.x block id, 1..65535 (0 is invalid)
  uint64_t timestamp = 0;       ///< device ticks (the fake camera's tick frequency is 1 GHz: ns)
  uint32_t pixel_format = 0;    ///< PFNC code (Mono8 0x01080001)
  uint32_t width = 0, height = 0;
  uint32_t x_offset = 0, y_offset = 0;
  const uint8_t* pixels = nullptr;  ///< `bytes` of packed pixels
  size_t bytes = 0;                 ///< width x height x bytes per pixel
};

class GvspSender {
 public:
  /// Throws std::runtime_error when no UDP socket can be opened.
  GvspSender();
  ~GvspSender();
  GvspSender(const GvspSender&) = delete;
  GvspSender& operator=(const GvspSender&) = delete;

  /// Sends `f` to `to` in packets of `packet_size` bytes on the wire (IP and
  /// UDP headers included, as GevSCPSPacketSize counts them). False (and
  /// `error`) when the kernel refused a packet.
  bool send(const GvspFrame& f, const sockaddr_in& to, uint32_t packet_size, std::string* error = nullptr);

 private:
  int fd_ = -1;
  std::vector<uint8_t> headers_;  ///< per packet: GVSP header (+ leader / trailer data)
  std::vector<iovec> iov_;        ///< per packet: its header, its pixels
  std::vector<mmsghdr> msgs_;
};

}  // namespace stickies::aravis_bridge
