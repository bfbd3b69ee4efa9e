// stickies-capture: camera frames into the loop. Each exposure from the
// backend is copied once, into the frame ring (transport.mode: shm) or into
// the message (inline, for a reader on another host), and announced on
// STICKIES_FRAME with its seq, exposure time and what the projector showed.
// Inline frames go on the bulk URL and carry, while the surface is tracked,
// only the crop around the trackers' last quads (tracking/frame_crop.h,
// transport.crop); whole frames while initialising or re-acquiring.
// capture.record: also publish the pixels inline on the bulk URL
// (STICKIES_FRAME_RECORD) every `every` frames, for lcm-logger and
// stickies-replay; the bulk URL has its own port so that the control
// subscribers never receive that traffic.
#include <algorithm>
#include <cstring>
#include <optional>

#include <spdlog/spdlog.h>

#include "aravis_config.h"
#include "camera_backend.h"
#include "stickies/fiducial_t.hpp"
#include "stickies/mode_t.hpp"
#include "stickies/surface_t.hpp"
#include "support/clock.h"
#include "support/convert.h"
#include "support/frame_inbox.h"
#include "support/frame_source.h"
#include "support/lcm_node.h"
#include "support/service_main.h"
#include "support/stamped_publisher.h"
#include "support/tracker_config.h"
#include "tracking/frame_crop.h"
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
  bool crop = true;  ///< inline only: send the crop around the tracked quads
  CropSettings crop_settings;
};

CaptureConfig parseCaptureConfig(const Config& root) {
  CaptureConfig c;
  const Config t = root.sectionOr("transport");
  c.transport = support::frameTransport(root);
  const Config crop = t.sectionOr("crop");
  crop.rejectUnknown({"enabled", "margin_px", "max_extra_px", "max_age_frames"});
  c.crop = crop.get<bool>("enabled", c.crop);
  c.crop_settings.margin_px = crop.get<int>("margin_px", c.crop_settings.margin_px);
  if (c.crop_settings.margin_px < 4 || c.crop_settings.margin_px > 1024)
    throw ConfigError(crop.where("margin_px") + ": must be in [4, 1024]");
  // A crop that does not hold the trackers' own ROI is refused by them on every frame.
  const int roi_margin = std::max(support::parseRoiMargin(root, "surface_tracker"),
                                  support::parseRoiMargin(root, "fiducial_tracker"));
  if (c.crop && c.transport == "inline" && c.crop_settings.margin_px <= roi_margin)
    throw ConfigError(crop.where("margin_px") + ": must exceed the trackers' roi_margin_px (" +
                      std::to_string(roi_margin) + ")");
  c.crop_settings.max_extra_px = crop.get<int>("max_extra_px", c.crop_settings.max_extra_px);
  if (c.crop_settings.max_extra_px < 0 || c.crop_settings.max_extra_px > 1024)
    throw ConfigError(crop.where("max_extra_px") + ": must be in [0, 1024]");
  c.crop_settings.max_age_frames = crop.get<int>("max_age_frames", static_cast<int>(c.crop_settings.max_age_frames));
  if (c.crop_settings.max_age_frames < 1 || c.crop_settings.max_age_frames > 10000)
    throw ConfigError(crop.where("max_age_frames") + ": must be in [1, 10000]");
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

/// `m` = the frame's metadata with the rectangle `r` of its image inline
/// (packed, stride = r.width). `m`'s buffers are reused, so a steady stream
/// allocates only when the crop grows past its largest size so far.
void setInline(frame_t& m, const capture::CapturedFrame& f, const CropRect& r) {
  const size_t bytes = static_cast<size_t>(r.width) * r.height;
  m = *f.meta;
  m.ring.clear();
  m.transport = frame_t::TRANSPORT_INLINE;
  m.roi_x = static_cast<int16_t>(r.x);
  m.roi_y = static_cast<int16_t>(r.y);
  m.roi_width = static_cast<int16_t>(r.width);
  m.roi_height = static_cast<int16_t>(r.height);
  m.data_size = static_cast<int32_t>(bytes);
  m.data.resize(bytes);
  for (int y = 0; y < r.height; ++y)
    std::memcpy(m.data.data() + static_cast<size_t>(y) * r.width,
                f.pixels + static_cast<size_t>(r.y + y) * f.stride + r.x, static_cast<size_t>(r.width));
}

CropRect wholeFrame(const capture::CapturedFrame& f) { return CropRect{0, 0, f.width, f.height, true}; }

int runCapture(const support::ServiceContext& ctx) {
  const CaptureConfig cc = parseCaptureConfig(ctx.root);
  const Channels ch = parseChannels(ctx.root);
  const support::LcmUrls urls = support::parseLcmUrls(ctx.root);
  support::LcmEndpoint lcm(urls.control);
  const bool inline_frames = cc.transport == "inline";
  std::optional<support::LcmEndpoint> bulk_lcm;
  if (cc.record || inline_frames) bulk_lcm.emplace(urls.bulk, support::kFramesLocalBus);
  std::optional<support::StampedPublisher<frame_t>> record_out;
  if (cc.record) record_out.emplace(*bulk_lcm, ch.frame_record);
  // Inline pixels on the bulk URL: the control subscribers never get them.
  support::StampedPublisher<frame_t> frames_out(inline_frames ? *bulk_lcm : lcm, ch.frame);
  // The trackers' answers say where the quads are, a re-initialisation
  // that whole frames are needed again.
  CropChooser crops(cc.crop_settings);
  int64_t latest_seq = -1, crop_bytes = 0, crop_frames = 0, full_frames = 0, missed = 0, crop_margin_sum = 0;
  if (inline_frames && cc.crop) {
    lcm.subscribe<surface_t>(ch.surface, [&](const surface_t& m, int64_t) {
      crops.onSurface(m.seq, m.status == surface_t::STATUS_TRACKED, support::toQuad(m.corners));
      if (m.status == surface_t::STATUS_FRAME_DROPPED && m.detail == support::kOutsideCropDetail) {
        crops.onMissed(m.seq);
        ++missed;
      }
    });
    lcm.subscribe<fiducial_t>(ch.fiducial, [&](const fiducial_t& m, int64_t) {
      crops.onFiducial(m.seq, m.status == fiducial_t::STATUS_TRACKED, support::toQuad(m.corners));
      if (m.status == fiducial_t::STATUS_FRAME_DROPPED && m.detail == support::kOutsideCropDetail) {
        crops.onMissed(m.seq);
        ++missed;
      }
    });
    lcm.subscribe<mode_t>(ch.mode, [&](const mode_t& m, int64_t) {
      if (m.mode == mode_t::MODE_INIT) crops.onInitRequest(latest_seq);
    });
  }
  support::Heartbeat heartbeat(lcm, ch.heartbeat, ctx.name);
  capture::requireLockstepForPrediction(ctx.root);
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
      const CropRect r = cc.crop ? crops.choose(f.meta->seq, f.width, f.height) : wholeFrame(f);
      setInline(out, f, r);
      if (!camera->stillValid()) {
        ++torn;
        return;
      }
      (r.full ? full_frames : crop_frames) += 1;
      crop_bytes += r.full ? 0 : r.bytes();
      crop_margin_sum += r.full ? 0 : crops.marginPx();
    }
    latest_seq = std::max(latest_seq, f.meta->seq);
    frames_out.publish(out, f.meta->seq);
    if (record_out && f.meta->seq % cc.record_every == 0) {
      setInline(rec, f, wholeFrame(f));
      record_out->publish(rec, f.meta->seq);
    }
  });
  spdlog::info("capture: camera {}, transport {}{}", camera->describe(), cc.transport,
               cc.record ? ", recording frames on the bulk URL" : "");
  while (!ctx.stopRequested()) {
    camera->spin(20);
    lcm.drain();  // the trackers' answers, for a backend whose spin() does not handle LCM
    heartbeat.tick(frames_out.progress(), frames_out.lastSeq());
  }
  spdlog::info("capture: {} frames published, {} torn, {} dropped by the camera", frames_out.progress(), torn,
               camera->dropped());
  if (inline_frames)
    spdlog::info("capture: inline on the bulk URL: {} whole frames, {} crops of {:.0f} bytes on average (margin "
                 "{:.1f} px on average), {} crops missed by a tracker",
                 full_frames, crop_frames,
                 crop_frames > 0 ? static_cast<double>(crop_bytes) / static_cast<double>(crop_frames) : 0.0,
                 crop_frames > 0 ? static_cast<double>(crop_margin_sum) / static_cast<double>(crop_frames) : 0.0, missed);
  return 0;
}

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) { return stickies::support::runService("capture", argc, argv, stickies::runCapture); }
