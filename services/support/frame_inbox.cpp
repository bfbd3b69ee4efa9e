#include "support/frame_inbox.h"

#include <algorithm>
#include <cstring>

#include <spdlog/spdlog.h>

#include "support/clock.h"

namespace stickies::support {

FrameInbox::FrameInbox(int max_width, int max_height, int capacity)
    : entries_(static_cast<size_t>(capacity < 1 ? 1 : capacity)), max_w_(max_width), max_h_(max_height) {
  for (Entry& e : entries_) e.meta.seq = -1;
}

FrameInbox::Entry* FrameInbox::entry(int64_t seq) {
  if (seq < 0) return nullptr;
  Entry& e = entries_[static_cast<size_t>(seq) % entries_.size()];
  return e.meta.seq == seq ? &e : nullptr;
}

const FrameMeta* FrameInbox::find(int64_t seq) const {
  if (seq < 0) return nullptr;
  const Entry& e = entries_[static_cast<size_t>(seq) % entries_.size()];
  return e.meta.seq == seq ? &e.meta : nullptr;
}

const FrameMeta* FrameInbox::latest() const {
  const FrameMeta* best = nullptr;
  for (const Entry& e : entries_)
    if (e.meta.seq >= 0 && (!best || e.meta.seq > best->seq)) best = &e.meta;
  return best;
}

bool FrameInbox::add(const frame_t& m, int64_t receive_utime) {
  auto bad = [&](const char* why) {
    ++malformed_;
    if (malformed_ < 10 || malformed_ % 1000 == 0) spdlog::warn("frame {}: {} (dropped)", m.seq, why);
    return false;
  };
  if (m.seq < 0) return bad("negative seq");
  if (m.width <= 0 || m.height <= 0 || m.width > max_w_ || m.height > max_h_) return bad("bad image size");
  Entry& e = entries_[static_cast<size_t>(m.seq) % entries_.size()];
  if (m.transport == frame_t::TRANSPORT_INLINE) {
    const bool roi_ok = m.roi_x >= 0 && m.roi_y >= 0 && m.roi_width > 0 && m.roi_height > 0 &&
                        m.roi_x + m.roi_width <= m.width && m.roi_y + m.roi_height <= m.height;
    if (!roi_ok) return bad("bad region of interest");
    if (static_cast<int64_t>(m.data_size) != static_cast<int64_t>(m.roi_width) * m.roi_height ||
        m.data.size() != static_cast<size_t>(m.data_size))
      return bad("data_size does not match the region of interest");
    if (e.pixels.rows < m.height || e.pixels.cols < m.width) allocate(e, m.width, m.height);
    cv::Mat full = e.pixels(cv::Rect(0, 0, m.width, m.height));
    if (m.roi_width != m.width || m.roi_height != m.height) full.setTo(0);
    for (int y = 0; y < m.roi_height; ++y)
      std::memcpy(full.ptr<uint8_t>(m.roi_y + y) + m.roi_x, m.data.data() + static_cast<size_t>(y) * m.roi_width,
                  static_cast<size_t>(m.roi_width));
  } else if (m.transport == frame_t::TRANSPORT_SHM) {
    if (m.slot < 0 || m.generation < 0) return bad("bad slot reference");
    if (m.ring.empty()) return bad("no ring name");
    if (!ensureRing(m.ring)) {
      ++dropped_;
      return false;
    }
  } else {
    return bad("unknown transport");
  }
  FrameMeta& f = e.meta;
  f.seq = m.seq;
  f.exposure_utime = m.exposure_utime;
  f.sim_time_us = m.sim_time_us;
  f.receive_utime = receive_utime;
  f.pattern = m.pattern;
  f.projector_cmd_seq = m.projector_cmd_seq;
  std::memcpy(f.projector_corners, m.projector_corners, sizeof f.projector_corners);
  f.width = m.width;
  f.height = m.height;
  f.transport = m.transport;
  f.ref = transport::SlotRef{m.slot, m.generation};
  f.carried = m.transport == frame_t::TRANSPORT_INLINE ? cv::Rect(m.roi_x, m.roi_y, m.roi_width, m.roi_height)
                                                        : cv::Rect(0, 0, m.width, m.height);
  return true;
}

void FrameInbox::allocate(Entry& landing, int width, int height) {
  if (!arena_) {
    const size_t slot = static_cast<size_t>(width) * static_cast<size_t>(height);
    arena_.emplace(slot * entries_.size());
    for (size_t i = 0; i < entries_.size(); ++i) entries_[i].pixels = cv::Mat(height, width, CV_8UC1, arena_->data() + i * slot);
    return;
  }
  landing.pixels.create(std::max(height, landing.pixels.rows), std::max(width, landing.pixels.cols), CV_8UC1);
}

size_t FrameInbox::bufferBytes() const {
  size_t n = 0;
  for (const Entry& e : entries_) n += e.pixels.total() * e.pixels.elemSize();
  return n;
}

bool FrameInbox::covers(int64_t seq, int x0, int y0, int width, int height) {
  const Entry* e = entry(seq);
  const cv::Rect want(x0, y0, width, height);
  if (e && (want & e->meta.carried) == want) return true;
  ++outside_crop_;
  return false;
}

bool FrameInbox::ensureRing(const std::string& name) {
  if (ring_ && name == ring_name_) return true;
  const int64_t now = monoUs();
  if (now - last_ring_attempt_us_ < 200000 && !ring_name_.empty() && name == ring_name_) return false;
  last_ring_attempt_us_ = now;
  ring_name_ = name;
  ring_ = transport::FrameRingReader::tryOpen(name);
  if (!ring_) spdlog::warn("frame ring '{}' not found yet", name);
  return ring_.has_value();
}

cv::Mat FrameInbox::acquire(int64_t seq) {
  Entry* e = entry(seq);
  if (!e) {
    ++dropped_;
    return {};
  }
  if (e->meta.transport == frame_t::TRANSPORT_INLINE) return e->pixels(cv::Rect(0, 0, e->meta.width, e->meta.height));
  if (!ring_) {
    ++dropped_;
    return {};
  }
  auto v = ring_->view(e->meta.ref);
  if (!v || v->info.width != e->meta.width || v->info.height != e->meta.height || v->info.seq != seq) {
    ++dropped_;
    return {};
  }
  return cv::Mat(v->info.height, v->info.width, CV_8UC1, const_cast<uint8_t*>(v->pixels),
                 static_cast<size_t>(v->info.stride));
}

bool FrameInbox::release(int64_t seq) {
  Entry* e = entry(seq);
  if (!e) return false;
  if (e->meta.transport == frame_t::TRANSPORT_INLINE) return true;
  if (!ring_ || !ring_->stillValid(e->meta.ref)) {
    ++dropped_;
    return false;
  }
  return true;
}

}  // namespace stickies::support
