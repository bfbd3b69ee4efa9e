// stickies-aravis-sim-bridge: rig_sim's virtual camera served as a GigE
// Vision camera, so that the loop runs through the real Aravis path
// (capture.backend: aravis, pattern_source: sim).
//
// An in-process Aravis fake GigE camera (arv_gv_fake_camera_new) on
// aravis_bridge.interface answers GVCP like the stock arv-fake-gv-camera;
// its image callback copies the last frame rig_sim announced on
// STICKIES_SIM_CAMERA (pixels from rig_sim's shm ring). The rig's exposure
// is the trigger: each announced frame fires the fake's software trigger,
// so the client must configure TriggerMode=On, TriggerSource=Software with
// no trigger of its own (capture.aravis.trigger: software,
// software_trigger_hz: 0). The GigE frame id carries the rig's seq
// (simFrameId: seq mod 65535 + 1) and the device time stamp its exposure
// time, which is how the capture's sim pattern source matches each frame to
// rig_sim's metadata.
//
// Limits of the fake, not of the path: it looks for a trigger on a grid of
// 1 / trigger_frequency_hz and busy-polls below 1 ms (about one core at
// the default 5 kHz), and a second trigger before the first was served
// would merge with it: frames are queued and the trigger re-armed per frame.
//
// Heartbeats start once a client acquires, so rig_sim (rig.wait_for: ...,
// aravis_bridge) renders its first frame only when the camera path is up.
// Only rig frames are sent: no frame without a rig exposure (a client that
// counts frame ids, as the projector_state pattern source does, would be
// shifted by one).
#include <deque>
#include <mutex>
#include <optional>
#include <vector>

#include <arv.h>
#include <spdlog/spdlog.h>

#include "stickies/frame_t.hpp"
#include "support/clock.h"
#include "support/lcm_node.h"
#include "support/service_main.h"
#include "transport/frame_ring.h"
#include "util/channels.h"

namespace stickies {
namespace {

/// Frames waiting for the fake camera, oldest first. The fake's trigger is
/// a flag, not a counter: it is armed when a frame is queued into an empty
/// queue, and re-armed by the image callback while frames are left, both
/// under the lock, so no frame waits without a trigger pending.
struct Staged {
  struct Frame {
    std::vector<uint8_t> pixels;
    int width = 0, height = 0;
    int64_t seq = -1;
    int64_t exposure_utime = 0;
  };
  static constexpr size_t kMaxQueued = 8;
  std::mutex mu;
  ArvFakeCamera* fake = nullptr;
  std::deque<Frame> queue;
  std::vector<Frame> spare;  // pixel buffers for reuse: no allocation per frame
  int64_t served = 0;        // frames sent
  int64_t overflow = 0;      // frames dropped because the queue was full
  int64_t size_mismatch = 0;

  void arm() { arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_TRIGGER_SOFTWARE, 1); }
};

uint64_t simFrameId(int64_t seq) { return static_cast<uint64_t>(seq % 65535) + 1; }

/// The fake camera's image callback (its streaming thread, after it took a trigger).
void fill(ArvBuffer* buffer, void* data, guint32, guint32, ArvPixelFormat) {
  auto* st = static_cast<Staged*>(data);
  const int w = arv_buffer_get_image_width(buffer), h = arv_buffer_get_image_height(buffer);
  size_t ignored = 0;
  auto* dst = static_cast<uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, &ignored)));
  std::lock_guard<std::mutex> lk(st->mu);
  if (st->queue.empty() || !dst) return;
  Staged::Frame& f = st->queue.front();
  if (w != f.width || h != f.height) {
    // The client's region differs from the rig's camera: send black, count it.
    if (st->size_mismatch++ % 400 == 0)
      spdlog::warn("aravis_bridge: the client streams {}x{}, the rig renders {}x{}", w, h, f.width, f.height);
    std::fill(dst, dst + static_cast<size_t>(w) * h, uint8_t{0});
  } else {
    std::copy(f.pixels.begin(), f.pixels.end(), dst);
  }
  arv_buffer_set_frame_id(buffer, simFrameId(f.seq));
  arv_buffer_set_timestamp(buffer, static_cast<guint64>(f.exposure_utime) * 1000);
  st->spare.push_back(std::move(f));
  st->queue.pop_front();
  ++st->served;
  if (!st->queue.empty()) st->arm();
}

int runBridge(const support::ServiceContext& ctx) {
  const Config sec = ctx.root.sectionOr("aravis_bridge");
  sec.rejectUnknown({"interface", "serial", "trigger_frequency_hz"});
  const std::string iface = sec.get<std::string>("interface", "127.0.0.1");
  const std::string serial = sec.get<std::string>("serial", "STKSIM0");
  const double trig_hz = sec.get<double>("trigger_frequency_hz", 5000.0);
  if (!(trig_hz > 0 && trig_hz <= 1e6)) throw ConfigError(sec.where("trigger_frequency_hz") + ": must be in (0, 1e6]");
  const Channels ch = parseChannels(ctx.root);
  support::LcmEndpoint lcm(support::parseLcmUrls(ctx.root).control);
  support::Heartbeat heartbeat(lcm, ch.heartbeat, ctx.name);

  ArvGvFakeCamera* gv = arv_gv_fake_camera_new(iface.c_str(), serial.c_str());
  if (!gv || !arv_gv_fake_camera_is_running(gv)) {
    if (gv) g_object_unref(gv);
    spdlog::error("aravis_bridge: no fake GigE camera on {} (GVCP port 3956 taken by another camera?)", iface);
    return 1;
  }
  ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(gv);
  arv_fake_camera_set_trigger_frequency(fake, trig_hz);
  Staged staged;
  staged.fake = fake;
  arv_fake_camera_set_fill_pattern(fake, &fill, &staged);
  spdlog::info("aravis_bridge: fake GigE camera serial {} on {}, trigger grid {} Hz", serial, iface, trig_hz);

  std::optional<transport::FrameRingReader> ring;
  std::string ring_name;
  int64_t announced = 0, unreadable = 0, not_software = 0;
  lcm.subscribe<frame_t>(ch.sim_camera, [&](const frame_t& m, int64_t) {
    ++announced;
    if (m.transport != frame_t::TRANSPORT_SHM) return;
    if (!ring || ring_name != m.ring) {
      ring_name = m.ring;
      ring = transport::FrameRingReader::tryOpen(m.ring);
      if (!ring) return void(++unreadable);
    }
    const transport::SlotRef ref{m.slot, m.generation};
    const auto v = ring->view(ref);
    if (!v || v->info.seq != m.seq) return void(++unreadable);
    if (!ring->stillValid(ref)) return void(++unreadable);  // checked again after the copy below
    if (!arv_fake_camera_is_in_software_trigger_mode(fake)) {
      if (not_software++ % 400 == 0)
        spdlog::warn("aravis_bridge: the client has not set TriggerMode=On, TriggerSource=Software: frame {} not sent",
                     m.seq);
      return;
    }
    std::lock_guard<std::mutex> lk(staged.mu);
    Staged::Frame f;
    if (!staged.spare.empty()) {
      f = std::move(staged.spare.back());
      staged.spare.pop_back();
    }
    f.width = v->info.width;
    f.height = v->info.height;
    f.pixels.resize(static_cast<size_t>(v->info.width) * v->info.height);
    for (int y = 0; y < v->info.height; ++y)
      std::copy_n(v->pixels + static_cast<size_t>(y) * v->info.stride, v->info.width,
                  f.pixels.data() + static_cast<size_t>(y) * v->info.width);
    if (!ring->stillValid(ref)) {
      staged.spare.push_back(std::move(f));
      return void(++unreadable);
    }
    f.seq = m.seq;
    f.exposure_utime = m.exposure_utime;
    if (staged.queue.size() >= Staged::kMaxQueued) {
      staged.spare.push_back(std::move(staged.queue.front()));
      staged.queue.pop_front();
      ++staged.overflow;
    }
    staged.queue.push_back(std::move(f));
    if (staged.queue.size() == 1) staged.arm();
  });

  // Every frame sent is one rig exposure, as a triggered camera sends one
  // frame per trigger: the client's frame ids count the rig's frames from 1.
  // (The client sizes its socket buffer before the first frame, so that
  // frame is not lost to the kernel's default buffer.)
  bool acquiring = false;
  while (!ctx.stopRequested()) {
    lcm.handle(20);
    const bool now_acquiring = arv_fake_camera_get_acquisition_status(fake) != 0;
    if (now_acquiring && !acquiring) spdlog::info("aravis_bridge: a client acquires");
    acquiring = now_acquiring;
    int64_t served;
    {
      std::lock_guard<std::mutex> lk(staged.mu);
      served = staged.served;
    }
    if (acquiring) heartbeat.tick(announced, served);
  }
  {
    std::lock_guard<std::mutex> lk(staged.mu);
    spdlog::info("aravis_bridge: {} rig frames announced, {} sent, {} dropped (queue full), {} unreadable, {} size "
                 "mismatches",
                 announced, staged.served, staged.overflow, unreadable, staged.size_mismatch);
  }
  g_object_unref(gv);
  return 0;
}

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) {
  return stickies::support::runService("aravis_bridge", argc, argv, stickies::runBridge);
}
