// The sim backend: accepted commands go to stickies-rig-sim on
// STICKIES_SIM_PROJECTOR (the virtual device's input); the virtual device's
// status comes back on STICKIES_SIM_PROJECTOR_STATUS, as a board's would.
#include <array>

#include <spdlog/spdlog.h>

#include "projector_backend.h"
#include "stickies/projector_device_status_t.hpp"
#include "support/clock.h"
#include "support/shown_msg.h"

namespace stickies::projector {
namespace {

class SimProjector final : public ProjectorBackend {
 public:
  SimProjector(support::LcmEndpoint& lcm, std::string channel, const std::string& status_channel)
      : lcm_(lcm), channel_(std::move(channel)) {
    lcm_.subscribe<projector_device_status_t>(status_channel, [this](const projector_device_status_t& m, int64_t) {
      device::DeviceReport r;
      if (!support::deviceReportOf(m, support::nowUtime(), r)) {
        if (bad_++ % 1000 == 0) spdlog::warn("projector: sim device status with mode {} ignored ({} so far)", m.mode, bad_);
        return;
      }
      binary_frame_ = m.binary_frame;
      if (count_ == kKeep) {  // the oldest goes
        head_ = (head_ + 1) % kKeep;
        --count_;
      }
      reports_[(head_ + count_) % kKeep] = r;
      ++count_;
    });
  }
  bool apply(const projector_cmd_t& cmd) override { return lcm_.publish(channel_, cmd); }
  int64_t binaryFrame() const override { return binary_frame_; }
  bool takeReport(device::DeviceReport& out) override {
    if (count_ == 0) return false;
    out = reports_[head_];
    head_ = (head_ + 1) % kKeep;
    --count_;
    return true;
  }
  std::string describe() const override { return "sim (" + channel_ + ")"; }

 private:
  static constexpr size_t kKeep = 256;
  support::LcmEndpoint& lcm_;
  std::string channel_;
  // A fixed ring, not a deque: a deque allocates a block every few reports
  // (one report a camera frame), and the projector allocates nothing per frame.
  std::array<device::DeviceReport, kKeep> reports_{};
  size_t head_ = 0, count_ = 0;
  int64_t binary_frame_ = -1;
  uint64_t bad_ = 0;
};

}  // namespace

std::unique_ptr<ProjectorBackend> makeSimProjector(const Config&, support::LcmEndpoint& lcm, const Channels& ch) {
  return std::make_unique<SimProjector>(lcm, ch.sim_projector, ch.sim_projector_status);
}

}  // namespace stickies::projector
