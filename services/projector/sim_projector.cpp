// The sim backend: accepted commands go to stickies-rig-sim on
// STICKIES_SIM_PROJECTOR (the virtual device's input).
#include "projector_backend.h"

namespace stickies::projector {
namespace {

class SimProjector final : public ProjectorBackend {
 public:
  SimProjector(support::LcmEndpoint& lcm, std::string channel) : lcm_(lcm), channel_(std::move(channel)) {}
  bool apply(const projector_cmd_t& cmd) override { return lcm_.publish(channel_, cmd); }
  std::string describe() const override { return "sim (" + channel_ + ")"; }

 private:
  support::LcmEndpoint& lcm_;
  std::string channel_;
};

}  // namespace

std::unique_ptr<ProjectorBackend> makeSimProjector(const Config&, support::LcmEndpoint& lcm, const Channels& ch) {
  return std::make_unique<SimProjector>(lcm, ch.sim_projector);
}

}  // namespace stickies::projector
