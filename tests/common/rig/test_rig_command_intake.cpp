// rig::CommandIntake (common/rig/command_intake.h): when the virtual
// projector device applies each command by its origin (the seq conventions
// of common/device/command_origin.h), its refusal of non-finite geometry, and
// its real-time dead-man; time is injected.
#include <gtest/gtest.h>

#include <limits>

#include "rig/command_intake.h"
#include "device/command_origin.h"
#include "rig/projector_timeline.h"

namespace {

using namespace stickies;
using namespace stickies::rig;
using Taken = CommandIntake::Taken;

Quad square(double x, double y, double s = 100.0) {
  return {Vec2(x, y), Vec2(x + s, y), Vec2(x + s, y + s), Vec2(x, y + s)};
}

ProjectorCommand command(int64_t seq, ProjectorMode mode, double x = 100.0) {
  ProjectorCommand c;
  c.seq = seq;
  c.mode = mode;
  c.fiducial = square(x, 200.0);
  c.init_rect = square(x, 50.0);
  return c;
}

TEST(RigCommandOrigin, SeqConventions) {
  EXPECT_EQ(commandOrigin(0), CommandOrigin::kLoop);
  EXPECT_EQ(commandOrigin(12345), CommandOrigin::kLoop);
  EXPECT_EQ(commandOrigin(kStartupSeq), CommandOrigin::kStartup);
  EXPECT_EQ(commandOrigin(kLocalSeq), CommandOrigin::kLocal);
  EXPECT_EQ(commandOrigin(std::numeric_limits<int64_t>::min()), CommandOrigin::kLocal);
  EXPECT_EQ(kStartupSeq, -1) << "projector_cmd_t.seq and the device protocol's frame_seq use these values";
  EXPECT_EQ(kLocalSeq, -2);
}

TEST(RigCommandIntake, FirstStartupStateTakesEffectAtOnceAndItsRepeatsAreIgnored) {
  CommandIntake in(20.0);
  ProjectorTimeline tl(1.5);
  EXPECT_FALSE(in.startupSeen());
  EXPECT_EQ(in.take(command(kStartupSeq, ProjectorMode::kInit, 10), 0, 0, 99.0, tl), Taken::kScheduled);
  EXPECT_TRUE(in.startupSeen()) << "the projector is up";
  EXPECT_EQ(in.take(command(kStartupSeq, ProjectorMode::kInit, 20), 100, 0, 99.0, tl), Taken::kRepeatedStartup);
  const ShownState& s = tl.at(0);
  EXPECT_EQ(s.mode, ProjectorMode::kInit);
  EXPECT_EQ(s.init_rect[0], square(10, 50.0)[0]) << "the first start-up state, not its repeat";
  EXPECT_EQ(s.cmd_seq, kStartupSeq);
  EXPECT_EQ(s.mode_since, 0);
}

TEST(RigCommandIntake, LocalCommandsTakeEffectAtTheNextFrame) {
  CommandIntake in(20.0);
  ProjectorTimeline tl(1.5);
  in.take(command(0, ProjectorMode::kTrack), 0, 0, 1.5, tl);
  EXPECT_EQ(tl.at(2).mode, ProjectorMode::kTrack);
  in.take(command(kLocalSeq, ProjectorMode::kBlank), 0, 5, 99.0, tl);  // loop_effective is not used
  EXPECT_EQ(tl.at(4).mode, ProjectorMode::kTrack);
  EXPECT_EQ(tl.at(5).mode, ProjectorMode::kBlank);
  EXPECT_EQ(tl.at(5).cmd_seq, kLocalSeq);
}

TEST(RigCommandIntake, LoopCommandsTakeEffectWhenTheClockSays) {
  CommandIntake in(20.0);
  ProjectorTimeline tl(1.5);
  in.take(command(3, ProjectorMode::kTrack), 0, 2, 4.5, tl);
  EXPECT_EQ(tl.at(4).mode, ProjectorMode::kBlank);
  EXPECT_EQ(tl.at(5).mode, ProjectorMode::kTrack);
  EXPECT_EQ(tl.at(5).cmd_seq, 3);
  EXPECT_EQ(in.take(command(3, ProjectorMode::kInit), 0, 6, 7.0, tl), Taken::kDuplicate);
  EXPECT_EQ(tl.at(8).mode, ProjectorMode::kTrack) << "a seq is applied once";
}

TEST(RigCommandIntake, NonFiniteGeometryIsAHoldAndCountedRejected) {
  CommandIntake in(20.0);
  ProjectorTimeline tl(1.5);
  in.take(command(0, ProjectorMode::kTrack, 100), 0, 0, 1.5, tl);
  ProjectorCommand bad = command(1, ProjectorMode::kTrack, 500);
  bad.fiducial[2].x() = std::numeric_limits<double>::quiet_NaN();
  in.take(bad, 0, 1, 2.5, tl);
  ProjectorCommand bad_h = command(2, ProjectorMode::kInit);
  bad_h.content_h(0, 0) = std::numeric_limits<double>::infinity();
  in.take(bad_h, 0, 2, 3.5, tl);
  ProjectorCommand hold = command(3, ProjectorMode::kTrack, 700);
  hold.hold = true;
  in.take(hold, 0, 3, 4.5, tl);
  EXPECT_EQ(in.rejected(), 2) << "a controller's HOLD is not a rejection";
  const ShownState& s = tl.at(5);
  EXPECT_EQ(s.mode, ProjectorMode::kTrack);
  EXPECT_EQ(s.fiducial[0], square(100, 200)[0]) << "the last good command stays up";
  EXPECT_EQ(tl.received(), 4) << "each still answered its frame";
  EXPECT_TRUE(tl.ready(5));
}

TEST(RigCommandIntake, DeadmanHidesTheContentOncePerSilence) {
  CommandIntake in(20.0);
  ProjectorTimeline tl(1.5);
  EXPECT_FALSE(in.checkDeadman(1'000'000, 0, tl)) << "no command yet: nothing to hide";
  in.take(command(0, ProjectorMode::kTrack, 100), 0, 0, 0.0, tl);
  EXPECT_FALSE(in.checkDeadman(20'000, 1, tl)) << "exactly hide_after_ms is not yet silent";
  EXPECT_TRUE(in.checkDeadman(20'001, 1, tl));
  EXPECT_EQ(in.deviceHidden(), 1);
  const ShownState& s = tl.at(1);
  EXPECT_EQ(s.mode, ProjectorMode::kTrack);
  EXPECT_TRUE(s.content_hidden);
  EXPECT_EQ(s.fiducial[0], square(100, 200)[0]) << "the fiducial stays for the trackers";
  EXPECT_EQ(s.cmd_seq, kLocalSeq);
  EXPECT_FALSE(in.checkDeadman(500'000, 2, tl)) << "once per silence";
  // Commands are back, then silent again: it fires again.
  in.take(command(5, ProjectorMode::kTrack, 150), 600'000, 3, 3.0, tl);
  EXPECT_FALSE(tl.at(3).content_hidden);
  EXPECT_FALSE(in.checkDeadman(620'000, 4, tl));
  EXPECT_TRUE(in.checkDeadman(620'001, 4, tl));
  EXPECT_EQ(in.deviceHidden(), 2);
}

TEST(RigCommandIntake, AnyCommandRestartsTheSilenceButOnlyShownTrackContentIsHidden) {
  CommandIntake in(20.0);
  ProjectorTimeline tl(1.5);
  in.take(command(0, ProjectorMode::kTrack), 0, 0, 0.0, tl);
  ProjectorCommand hold = command(1, ProjectorMode::kTrack);
  hold.hold = true;
  in.take(hold, 15'000, 1, 2.5, tl);
  EXPECT_FALSE(in.checkDeadman(35'000, 2, tl)) << "the HOLD at 15 ms was a command";
  EXPECT_TRUE(in.checkDeadman(35'001, 2, tl));

  CommandIntake init(20.0);
  ProjectorTimeline init_tl(1.5);
  init.take(command(0, ProjectorMode::kInit), 0, 0, 0.0, init_tl);
  EXPECT_FALSE(init.checkDeadman(1'000'000, 1, init_tl)) << "init frames are not content";
  CommandIntake hidden(20.0);
  ProjectorTimeline hidden_tl(1.5);
  ProjectorCommand h = command(0, ProjectorMode::kTrack);
  h.content_hidden = true;
  hidden.take(h, 0, 0, 0.0, hidden_tl);
  EXPECT_FALSE(hidden.checkDeadman(1'000'000, 1, hidden_tl)) << "already hidden";
}

TEST(RigCommandIntake, DeadmanOff) {
  for (double ms : {0.0, -5.0}) {
    CommandIntake in(ms);
    ProjectorTimeline tl(1.5);
    in.take(command(0, ProjectorMode::kTrack), 0, 0, 0.0, tl);
    EXPECT_FALSE(in.checkDeadman(10'000'000, 1, tl)) << ms;
    EXPECT_EQ(in.deviceHidden(), 0);
  }
}

}  // namespace
