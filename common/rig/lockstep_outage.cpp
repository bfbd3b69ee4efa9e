#include "rig/lockstep_outage.h"

#include <array>
#include <stdexcept>

namespace stickies::rig {
namespace {

constexpr std::array<const char*, 5> kNames = {"capture", "surface_tracker", "fiducial_tracker", "controller",
                                               "projector"};

}  // namespace

const char* serviceName(PipelineStage s) { return kNames[static_cast<size_t>(s)]; }

std::optional<PipelineStage> stageOfService(const std::string& name) {
  for (size_t i = 0; i < kNames.size(); ++i)
    if (name == kNames[i]) return static_cast<PipelineStage>(i);
  return std::nullopt;
}

LockstepOutage::LockstepOutage(OutageConfig c) : c_(std::move(c)) {
  if (!c_.enabled()) return;
  const std::optional<PipelineStage> s = stageOfService(c_.service);
  if (!s)
    throw std::invalid_argument("'" + c_.service +
                                "' is not a pipeline service (capture, surface_tracker, fiducial_tracker, "
                                "controller, projector)");
  victim_ = *s;
  if (c_.at_frame < 1) throw std::invalid_argument("at_frame must be >= 1");
  if (c_.frames < 1) throw std::invalid_argument("frames must be >= 1");
}

std::optional<PipelineStage> LockstepOutage::pacingStage() const {
  if (victim_ == PipelineStage::kCapture) return std::nullopt;
  return static_cast<PipelineStage>(static_cast<int>(victim_) - 1);
}

LockstepOutage::Phase LockstepOutage::phase(int64_t frame) const {
  if (!enabled() || frame < c_.at_frame || frame > c_.at_frame + c_.frames) return Phase::kNormal;
  if (frame == c_.at_frame) return Phase::kFreeze;
  if (frozen_pid_ <= 0) return Phase::kNormal;  // the victim could not be stopped: no outage
  if (frame == c_.at_frame + c_.frames) return Phase::kTakeover;
  return Phase::kOutage;
}

int64_t LockstepOutage::pacingSeq(int64_t frame) const {
  return phase(frame) == Phase::kTakeover ? frame - 1 : frame - 2;
}

bool LockstepOutage::onVictimHeartbeat(int32_t pid) {
  if (!away_ || pid == frozen_pid_ || pid <= 0) return false;
  ++early_;
  return true;
}

}  // namespace stickies::rig
