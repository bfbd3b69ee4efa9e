// stickies-aravis-sim-bridge: rig_sim's virtual camera served as a GigE
// Vision camera, so that the loop runs through the real Aravis path
// (capture.backend: aravis).
//
// An in-process Aravis fake GigE camera (arv_gv_fake_camera_new) on
// aravis_bridge.interface answers GVCP like the stock arv-fake-gv-camera
// (features, registers, the client's stream address, heartbeats). Its
// stream is ours: each frame rig_sim announces on STICKIES_SIM_CAMERA is
// sent at once, from rig_sim's shm ring, as GVSP packets to the client's
// stream address (gvsp_sender.h). The rig's exposure is the trigger: the
// client must configure TriggerMode=On, TriggerSource=Software with no
// trigger of its own (capture.aravis.trigger: software,
// software_trigger_hz: 0); the fake's own streaming thread is never
// triggered, and looks for a trigger only every 100 ms, so it sleeps (it
// polls its GVCP socket meanwhile). The GigE frame id carries the rig's seq
// (simFrameId: seq mod 65535 + 1) and the device time stamp its exposure
// time, in ns of the host clock (the fake's tick frequency is 1 GHz).
//
// Why not the fake's own stream: it checks for a trigger only on a grid of
// 1 / trigger_frequency and busy-polls below 1 ms to do so, which cost one
// core of the two here and, with the copies into and out of its queue,
// most of the capture latency the loop measured (docs/camera.md).
//
// Heartbeats start once a client acquires, so rig_sim (rig.wait_for: ...,
// aravis_bridge) renders its first frame only when the camera path is up.
// Only rig frames are sent: no frame without a rig exposure (a client that
// counts frame ids, as the projector_state pattern source does, would be
// shifted by one).
#include <algorithm>
#include <optional>
#include <vector>

#include <arv.h>
#include <gio/gio.h>
#include <spdlog/spdlog.h>

#include "gvsp_sender.h"
#include "stickies/frame_t.hpp"
#include "support/clock.h"
#include "support/lcm_node.h"
#include "support/service_main.h"
#include "transport/frame_ring.h"
#include "util/channels.h"
#include "util/stats.h"

namespace stickies {
namespace {

constexpr uint32_t kPacketSizeRegister = 0x0d04;  // GevSCPSPacketSize (GigE Vision bootstrap), low 16 bits
constexpr uint32_t kMono8 = 0x01080001;
constexpr double kFakeTriggerGridHz = 10;         // the fake's own trigger check: never triggered, so it sleeps

uint64_t simFrameId(int64_t seq) { return static_cast<uint64_t>(seq % 65535) + 1; }

/// The client's stream address as the fake camera holds it; false before the client set one.
bool streamAddress(ArvFakeCamera* fake, sockaddr_in& out) {
  GSocketAddress* a = arv_fake_camera_get_stream_address(fake);
  if (!a) return false;
  const bool ok = g_socket_address_to_native(a, &out, sizeof out, nullptr) && out.sin_port != 0;
  g_object_unref(a);
  return ok;
}

uint32_t reg(ArvFakeCamera* fake, uint32_t address) {
  guint32 v = 0;
  arv_fake_camera_read_register(fake, address, &v);
  return v;
}

int runBridge(const support::ServiceContext& ctx) {
  const Config sec = ctx.root.sectionOr("aravis_bridge");
  sec.rejectUnknown({"interface", "serial"});
  const std::string iface = sec.get<std::string>("interface", "127.0.0.1");
  const std::string serial = sec.get<std::string>("serial", "STKSIM0");
  // The fake camera's stream carries images only (Aravis' fake GigE camera
  // has no chunk data): a client reading the F/~F line from chunks would get
  // none on any frame.
  const Config client = ctx.root.sectionOr("capture").sectionOr("aravis");
  if (ctx.root.sectionOr("capture").get<std::string>("backend", "sim") == "aravis" &&
      client.get<std::string>("pattern_source", "projector_state") == "line_status")
    throw ConfigError(client.where("pattern_source") +
                      ": line_status needs the camera's chunk data (the line status), which the sim bridge's fake "
                      "GigE camera cannot send: use projector_state (docs/camera.md)");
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
  arv_fake_camera_set_trigger_frequency(fake, kFakeTriggerGridHz);
  aravis_bridge::GvspSender sender;
  spdlog::info("aravis_bridge: fake GigE camera serial {} on {}; frames sent as GVSP when the rig announces them",
               serial, iface);

  std::optional<transport::FrameRingReader> ring;
  std::string ring_name;
  int64_t announced = 0, sent = 0, unreadable = 0, torn = 0, not_software = 0, size_mismatch = 0, send_failed = 0;
  std::vector<uint8_t> black;  // sent instead of a frame of another size than the client's
  // Where the camera's time goes (us, the first kKept frames): the rig's
  // announcement to the bridge (LCM), and the bridge's sending of all packets.
  constexpr size_t kKept = 1 << 16;
  std::vector<double> announce_us, send_us;
  announce_us.reserve(kKept);
  send_us.reserve(kKept);
  lcm.subscribe<frame_t>(ch.sim_camera, [&](const frame_t& m, int64_t recv_utime) {
    ++announced;
    if (m.transport != frame_t::TRANSPORT_SHM) return;
    if (!ring || ring_name != m.ring) {
      ring_name = m.ring;
      ring = transport::FrameRingReader::tryOpen(m.ring);
      if (!ring) return void(++unreadable);
    }
    const transport::SlotRef ref{m.slot, m.generation};
    const auto v = ring->view(ref);
    if (!v || v->info.seq != m.seq || !ring->stillValid(ref)) return void(++unreadable);
    sockaddr_in to{};
    if (arv_fake_camera_get_acquisition_status(fake) == 0 || !streamAddress(fake, to)) return;
    if (!arv_fake_camera_is_in_software_trigger_mode(fake)) {
      if (not_software++ % 400 == 0)
        spdlog::warn("aravis_bridge: the client has not set TriggerMode=On, TriggerSource=Software: frame {} not sent",
                     m.seq);
      return;
    }
    aravis_bridge::GvspFrame f;
    f.frame_id = static_cast<uint16_t>(simFrameId(m.seq));
    f.timestamp = static_cast<uint64_t>(m.exposure_utime) * 1000;
    f.pixel_format = reg(fake, ARV_FAKE_CAMERA_REGISTER_PIXEL_FORMAT);
    f.width = reg(fake, ARV_FAKE_CAMERA_REGISTER_WIDTH);
    f.height = reg(fake, ARV_FAKE_CAMERA_REGISTER_HEIGHT);
    f.x_offset = reg(fake, ARV_FAKE_CAMERA_REGISTER_X_OFFSET);
    f.y_offset = reg(fake, ARV_FAKE_CAMERA_REGISTER_Y_OFFSET);
    const bool same = f.pixel_format == kMono8 && static_cast<int>(f.width) == v->info.width &&
                      static_cast<int>(f.height) == v->info.height && v->info.stride == v->info.width;
    if (same) {
      f.pixels = v->pixels;
      f.bytes = static_cast<size_t>(v->info.width) * v->info.height;
    } else {
      // The client's region or format differs from the rig's camera: black, counted.
      if (size_mismatch++ % 400 == 0)
        spdlog::warn("aravis_bridge: the client streams {}x{} (pixel format 0x{:08x}), the rig renders {}x{} Mono8",
                     f.width, f.height, f.pixel_format, v->info.width, v->info.height);
      black.assign(static_cast<size_t>(f.width) * f.height * ARV_PIXEL_FORMAT_BIT_PER_PIXEL(f.pixel_format) / 8, 0);
      f.pixels = black.data();
      f.bytes = black.size();
    }
    if (announce_us.size() < kKept) announce_us.push_back(static_cast<double>(recv_utime - m.exposure_utime));
    const int64_t t0 = support::nowUtime();
    std::string why;
    if (!sender.send(f, to, reg(fake, kPacketSizeRegister) & 0xffff, &why)) {
      if (send_failed++ % 400 == 0) spdlog::warn("aravis_bridge: frame {} not sent: {}", m.seq, why);
      return;
    }
    if (send_us.size() < kKept) send_us.push_back(static_cast<double>(support::nowUtime() - t0));
    // Sent straight from the ring: a slot the rig rewrote meanwhile went out torn.
    if (same && !ring->stillValid(ref)) ++torn;
    ++sent;
  });

  bool acquiring = false;
  while (!ctx.stopRequested()) {
    lcm.handle(20);
    const bool now_acquiring = arv_fake_camera_get_acquisition_status(fake) != 0;
    if (now_acquiring && !acquiring) spdlog::info("aravis_bridge: a client acquires");
    acquiring = now_acquiring;
    if (acquiring) heartbeat.tick(announced, sent);
  }
  spdlog::info("aravis_bridge: {} rig frames announced, {} sent, {} unreadable, {} sent torn, {} size mismatches, {} "
               "failed sends",
               announced, sent, unreadable, torn, size_mismatch, send_failed);
  if (!send_us.empty())
    spdlog::info("aravis_bridge: rig exposure -> bridge p50/p99 {:.0f}/{:.0f} us, sending a frame's packets p50/p99 "
                 "{:.0f}/{:.0f} us",
                 stats::percentile(announce_us, 0.5), stats::percentile(announce_us, 0.99),
                 stats::percentile(send_us, 0.5), stats::percentile(send_us, 0.99));
  g_object_unref(gv);
  return 0;
}

}  // namespace
}  // namespace stickies

int main(int argc, char** argv) {
  return stickies::support::runService("aravis_bridge", argc, argv, stickies::runBridge);
}
