// The sim backend: frames rendered by stickies-rig-sim, announced on
// STICKIES_SIM_CAMERA, pixels in the rig's shared-memory ring.
#include <optional>

#include <spdlog/spdlog.h>

#include "camera_backend.h"
#include "support/clock.h"
#include "transport/frame_ring.h"

namespace stickies::capture {
namespace {

class SimCamera final : public CameraBackend {
 public:
  SimCamera(support::LcmEndpoint& lcm, const Channels& ch) : lcm_(lcm), channel_(ch.sim_camera) {}

  void start(Sink sink) override {
    sink_ = std::move(sink);
    lcm_.subscribe<frame_t>(channel_, [this](const frame_t& m, int64_t) { onFrame(m); });
  }
  void spin(int timeout_ms) override { lcm_.handle(timeout_ms); }
  bool stillValid() override { return ring_ && ring_->stillValid(ref_); }
  std::string describe() const override { return "sim (" + channel_ + ")"; }
  uint64_t dropped() const override { return dropped_; }

 private:
  void onFrame(const frame_t& m) {
    if (m.transport != frame_t::TRANSPORT_SHM || m.ring.empty()) {
      ++dropped_;
      return;
    }
    if (!ring_ || ring_name_ != m.ring) {
      ring_name_ = m.ring;
      ring_ = transport::FrameRingReader::tryOpen(m.ring);
      if (!ring_) {
        if (dropped_++ % 400 == 0) spdlog::warn("capture: the sim camera ring '{}' is not there", m.ring);
        return;
      }
    }
    ref_ = transport::SlotRef{m.slot, m.generation};
    auto v = ring_->view(ref_);
    if (!v || v->info.seq != m.seq || v->info.width != m.width || v->info.height != m.height) {
      ++dropped_;
      return;
    }
    CapturedFrame f;
    f.meta = &m;
    f.pixels = v->pixels;
    f.width = v->info.width;
    f.height = v->info.height;
    f.stride = v->info.stride;
    sink_(f);
  }

  support::LcmEndpoint& lcm_;
  std::string channel_;
  Sink sink_;
  std::optional<transport::FrameRingReader> ring_;
  std::string ring_name_;
  transport::SlotRef ref_;
  uint64_t dropped_ = 0;
};

}  // namespace

std::unique_ptr<CameraBackend> makeSimCamera(const Config&, support::LcmEndpoint& lcm, const Channels& ch) {
  return std::make_unique<SimCamera>(lcm, ch);
}

}  // namespace stickies::capture
