// STICKIES_FRAME as the trackers receive it: decodeMessage (what every
// subscription runs), then FrameInbox::add (sizes, ROI, data_size, slot
// reference) and, for an accepted inline frame, acquire/release.
// Invariants: an accepted frame is found by its seq with the size it
// announced, inside the inbox's maximum; its pixels have that size.
#include "fuzz_support.h"
#include "stickies/frame_t.hpp"
#include "support/frame_inbox.h"
#include "support/lcm_decode.h"

namespace {
constexpr int kMaxW = 64, kMaxH = 48;  // small inbox: a fuzz input carries at most a few KB of pixels
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace stickies;
  fuzz::quietLogs();
  static support::FrameInbox inbox(kMaxW, kMaxH);  // kept across inputs, as a service keeps it
  static frame_t m;                             // reused, as a subscription reuses it
  const std::string bytes = fuzz::lcmBytes<frame_t>(data, size);
  if (support::decodeMessage(m, bytes.data(), bytes.size()) < 0) return 0;
  // (A count of 0 leaves the array of the previous message: lcm-gen does not clear it.)
  FUZZ_CHECK(m.data_size <= 0 || static_cast<size_t>(m.data_size) <= bytes.size());
  // Never open another process's shared memory: the ring name is not under test.
  if (m.transport == frame_t::TRANSPORT_SHM && !m.ring.empty()) m.ring = "/stk_fz_no_such_ring";
  if (!inbox.add(m, 1)) return 0;
  const support::FrameMeta* f = inbox.find(m.seq);
  FUZZ_CHECK(f != nullptr);
  FUZZ_CHECK(f->seq == m.seq && f->width == m.width && f->height == m.height);
  FUZZ_CHECK(f->width > 0 && f->height > 0 && f->width <= kMaxW && f->height <= kMaxH);
  cv::Mat px = inbox.acquire(m.seq);
  if (!px.empty()) FUZZ_CHECK(px.cols == m.width && px.rows == m.height && px.type() == CV_8UC1);
  (void)inbox.release(m.seq);
  return 0;
}

std::vector<std::string> stickies::fuzz::seeds() {
  std::vector<std::string> s;
  frame_t m{};
  m.seq = 5;
  m.pattern = frame_t::PATTERN_F;
  m.projector_cmd_seq = 4;
  m.width = 16;
  m.height = 12;
  m.transport = frame_t::TRANSPORT_INLINE;
  m.roi_x = 2;
  m.roi_y = 3;
  m.roi_width = 8;
  m.roi_height = 4;
  m.data_size = 32;
  m.data.assign(32, 0x80);
  s.push_back(lcmSeed(m));
  m.roi_x = m.roi_y = 0;
  m.roi_width = 16;
  m.roi_height = 12;
  m.data_size = 16 * 12;
  m.data.assign(16 * 12, 0x10);
  s.push_back(lcmSeed(m));
  frame_t r{};
  r.seq = 9;
  r.width = 640;
  r.height = 480;
  r.transport = frame_t::TRANSPORT_SHM;
  r.ring = "/stickies_sim_camera";
  r.slot = 3;
  r.generation = 42;
  s.push_back(lcmSeed(r));
  s.push_back(encoded(m).substr(0, 40));  // even first byte: a wrong fingerprint
  return s;
}
