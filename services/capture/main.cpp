// stickies-capture: camera frames into the loop. Each exposure from the
// backend is copied once, into the frame ring (transport.mode: shm) or into
// the message (inline, for a reader on another host), and announced on
// STICKIES_FRAME with its seq, exposure time and what the projector showed.
// capture.record: also publish the pixels inline on the bulk URL
// (STICKIES_FRAME_RECORD) every `every` frames, for lcm-logger and
// stickies-replay; the bulk URL has its own port so that the control
// subscribers never receive that traffic.
#include <cstring>
#include <optional>

#include <spdlog/spdlog.h>

#include "camera_backend.h"
#include "support/clock.h"
#include "support/lcm_node.h"
#include "support/service_main.h"
#include "support/stamped_publisher.h"
#include "transport/frame_ring.h"

namespace stickies {
namespace {

struct CaptureConfig {
  std::string transport = "shm";
  std::string ring = "/stickies_frames";
  int ring_slots = 16;
  int max_width = 2048, max_height = 2048;
  bool record = false;
  int record_every = 1;
};

CaptureConfig parseCaptureConfig(const Config& root) {
  CaptureConfig c;
  const Config t = root.sectionOr("transport");
  c.transport = t.get<std::string>("mode", c.transport);
  if (c.transport != "shm" && c.transport != "inline")
    throw ConfigError(t.where("mode") + ": expected shm or inline, got '" + c.transport + "'");
  c.ring = t.get<std::string>("ring", c.ring);
  if (c.ring.empty() || c.ring[0] != '/') throw ConfigError(t.where("ring") + ": a POSIX shm name starts with '/'");
  c.ring_slots = t.get<int>("slots", c.ring_slots);
  if (c.ring_slots < 4 || c.ring_slots > 1024) throw ConfigError(t.where("slots") + ": must be in [4, 1024]");
  const Config rec = root.sectionOr("capture").sectionOr("record");
  c.record = rec.get<bool>("enabled", c.record);
  c.record_every = rec.get<int>("every", c.record_every);
  if (c.record_every < 1) throw ConfigError(rec.where("every") + ": must be >= 1");
  return c;
}

/// Copies the frame's rows (stride may exceed the width) into `dst`, packed.
void copyRows(uint8_t* dst, const capture::CapturedFrame& f) {
  for (int y = 0; y < f.height; ++y)
    std::memcpy(dst + static_cast<size_t>(y) * f.width, f.pixels + static_cast<size_t>(y) * f.stride,
                static_cast<size_t>(f.width));
}

/// `m` = the frame's metadata with its whole image inline. `m`'s buffers are
/// reused, so a steady stream of one size allocates nothing.
void setInline(frame_t& m, const capture::CapturedFrame& f) {
  const size_t bytes = static_cast<size_t>(f.width) * f.height;
  m = *f.meta;
  m.ring.clear();
  m.transport = frame_t::TRANSPORT_INLINE;
  m.roi_x = m.roi_y = 0;
  m.roi_width = static_cast<int16_t>(f.width);
  m.roi_height = static_cast<int16_t>(f.height);
  m.data_size = static_cast<int32_t>(bytes);
  m.data.resize(bytes);
  copyRows(m.data.data(), f);
}

int runCapture(const support::ServiceContext& ctx) {
  const CaptureConfig cc = parseCaptureConfig(ctx.root);
  const Channels ch = parseChannels(ctx.root);
  const support::LcmUrls urls = support::parseLcmUrls(ctx.root);
  support::LcmEndpoint lcm(urls.control);
  std::optional<support::LcmEndpoint> record_lcm;
  std::optional<support::StampedPublisher<frame_t>> record_out;
  if (cc.record) record_out.emplace(record_lcm.emplace(urls.bulk), ch.frame_record);
  // Inline frames too: the trackers listen on the control URL.
  support::StampedPublisher<frame_t> frames_out(lcm, ch.frame);
  support::Heartbeat heartbeat(lcm, ch.heartbeat, ctx.name);
  auto camera = capture::makeCameraBackend(ctx.root.sectionOr("capture"), lcm, ch);

  std::optional<transport::FrameRingWriter> ring;
  frame_t out;  // reused: its buffers are allocated once
  frame_t rec;
  int64_t torn = 0;
  camera->start([&](const capture::CapturedFrame& f) {
    const size_t bytes = static_cast<size_t>(f.width) * f.height;
    out = *f.meta;  // metadata; pixel fields are set below
    out.data_size = 0;
    out.data.clear();
    out.ring.clear();
    if (cc.transport == "shm") {
      if (!ring) ring.emplace(transport::FrameRingWriter::create(cc.ring, cc.ring_slots, bytes));
      if (bytes > ring->slotBytes()) {
        spdlog::error("capture: frame of {} bytes does not fit the ring's {} byte slots", bytes, ring->slotBytes());
        return;
      }
      copyRows(ring->begin({f.meta->seq, f.width, f.height, f.width, static_cast<uint32_t>(bytes)}), f);
      const transport::SlotRef ref = ring->commit();
      if (!camera->stillValid()) {
        ++torn;  // the source was overwritten while copied: nobody gets this slot
        return;
      }
      out.transport = frame_t::TRANSPORT_SHM;
      out.ring = cc.ring;
      out.slot = ref.slot;
      out.generation = ref.generation;
    } else {
      setInline(out, f);
      if (!camera->stillValid()) {
        ++torn;
        return;
      }
    }
    frames_out.publish(out, f.meta->seq);
    if (record_out && f.meta->seq % cc.record_every == 0) {
      setInline(rec, f);
      record_out->publish(rec, f.meta->seq);
    }
  });
  spdlog::info("capture: camera {}, transport {}{}", camera->describe(), cc.transport,
               cc.record ? ", recording frames on the bulk URL" : "");
  while (!ctx.stopRequested()) {
    camera->spin(20);
    heartbeat.tick(frames_out.progress(), frames_out.lastSeq());
  }
  spdlog::info("capture: {} frames published, {} torn, {} dropped by the camera", frames_out.progress(), torn,
               camera->dropped());
  return 0;
}

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) { return stickies::support::runService("capture", argc, argv, stickies::runCapture); }
