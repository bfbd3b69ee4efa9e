// rig::LockstepOutage (common/rig/lockstep_outage.h): the outage's schedule
// on the simulated clock, which stage paces it, and a replacement heard
// before the takeover.
#include <gtest/gtest.h>

#include <stdexcept>

#include "rig/lockstep_outage.h"

namespace {

using namespace stickies::rig;
using Phase = LockstepOutage::Phase;

TEST(RigLockstepOutage, OffIsTheUsualGateOnEveryFrame) {
  const LockstepOutage o(OutageConfig{});
  EXPECT_FALSE(o.enabled());
  for (int64_t t : {0, 1, 400, 100000}) EXPECT_EQ(o.phase(t), Phase::kNormal);
}

TEST(RigLockstepOutage, ScheduleFreezeOutageTakeover) {
  LockstepOutage o(OutageConfig{"controller", 400, 8});
  EXPECT_EQ(o.phase(399), Phase::kNormal);
  EXPECT_EQ(o.phase(400), Phase::kFreeze);
  o.frozen(1234);
  for (int64_t t = 401; t < 408; ++t) EXPECT_EQ(o.phase(t), Phase::kOutage) << t;
  EXPECT_EQ(o.phase(408), Phase::kTakeover);
  EXPECT_EQ(o.phase(409), Phase::kNormal);
  EXPECT_EQ(o.drainSeq(), 399);
  // The outage's frames keep the gate's depth (t-2); the takeover waits for the last one (t-1).
  EXPECT_EQ(o.pacingSeq(403), 401);
  EXPECT_EQ(o.pacingSeq(408), 407);
  EXPECT_FALSE(o.answersOutageFrame(399));
  EXPECT_TRUE(o.answersOutageFrame(400));
  EXPECT_TRUE(o.answersOutageFrame(407));
  EXPECT_FALSE(o.answersOutageFrame(408));
  EXPECT_FALSE(LockstepOutage(OutageConfig{}).answersOutageFrame(400));
}

TEST(RigLockstepOutage, OneFrameOutage) {
  LockstepOutage o(OutageConfig{"projector", 10, 1});
  EXPECT_EQ(o.phase(10), Phase::kFreeze);
  o.frozen(1234);
  EXPECT_EQ(o.phase(11), Phase::kTakeover);
  EXPECT_EQ(o.phase(12), Phase::kNormal);
}

TEST(RigLockstepOutage, AVictimThatCouldNotBeStoppedLeavesTheGateOn) {
  const LockstepOutage o(OutageConfig{"controller", 400, 8});  // frozen() never called
  EXPECT_EQ(o.phase(400), Phase::kFreeze);
  EXPECT_EQ(o.phase(401), Phase::kNormal);
  EXPECT_EQ(o.phase(408), Phase::kNormal);
  EXPECT_FALSE(o.answersOutageFrame(401));
}

TEST(RigLockstepOutage, PacedByTheStageBeforeTheVictim) {
  EXPECT_FALSE(LockstepOutage(OutageConfig{"capture", 5, 3}).pacingStage().has_value());
  EXPECT_EQ(*LockstepOutage(OutageConfig{"surface_tracker", 5, 3}).pacingStage(), PipelineStage::kCapture);
  EXPECT_EQ(*LockstepOutage(OutageConfig{"fiducial_tracker", 5, 3}).pacingStage(), PipelineStage::kSurfaceTracker);
  EXPECT_EQ(*LockstepOutage(OutageConfig{"controller", 5, 3}).pacingStage(), PipelineStage::kFiducialTracker);
  EXPECT_EQ(*LockstepOutage(OutageConfig{"projector", 5, 3}).pacingStage(), PipelineStage::kController);
}

TEST(RigLockstepOutage, ServiceNamesRoundTrip) {
  for (PipelineStage s : {PipelineStage::kCapture, PipelineStage::kSurfaceTracker, PipelineStage::kFiducialTracker,
                          PipelineStage::kController, PipelineStage::kProjector})
    EXPECT_EQ(*stageOfService(serviceName(s)), s);
  EXPECT_FALSE(stageOfService("rig_sim").has_value());
  EXPECT_FALSE(stageOfService("").has_value());
}

TEST(RigLockstepOutage, RejectsWhatCannotBeScheduled) {
  EXPECT_THROW(LockstepOutage(OutageConfig{"rig_sim", 400, 8}), std::invalid_argument);
  EXPECT_THROW(LockstepOutage(OutageConfig{"controller", 0, 8}), std::invalid_argument);
  EXPECT_THROW(LockstepOutage(OutageConfig{"controller", 400, 0}), std::invalid_argument);
}

TEST(RigLockstepOutage, ReplacementWhileFrozenIsCountedNotAfterTheTakeover) {
  LockstepOutage o(OutageConfig{"surface_tracker", 400, 8});
  EXPECT_FALSE(o.onVictimHeartbeat(77));  // not frozen yet: its own heartbeats
  o.frozen(77);
  EXPECT_FALSE(o.onVictimHeartbeat(77));  // a heartbeat already on its way
  EXPECT_TRUE(o.onVictimHeartbeat(78));   // the supervisor replaced it within the outage
  EXPECT_EQ(o.earlyReplacements(), 1);
  o.takeoverBegun();
  EXPECT_FALSE(o.onVictimHeartbeat(79));  // the awaited replacement
  EXPECT_EQ(o.earlyReplacements(), 1);
}

}  // namespace
