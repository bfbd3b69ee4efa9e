// alignClocks (services/tools/analyze/clock_alignment.h): the stamps of the
// services on another host, moved into capture's host's clock by the
// supervisors' offset estimates; exposure times (copied from the frame) stay.
#include <gtest/gtest.h>

#include "clock_alignment.h"

namespace stickies::analyze {
namespace {

/// The vision host's clock 250 ms ahead: its trackers stamp 250 ms late.
RunRecords twoHosts() {
  RunRecords r;
  for (const char* s : {"rig_sim", "capture", "controller", "projector"}) r.service_hosts[s] = "rig";
  for (const char* s : {"surface_tracker", "fiducial_tracker"}) r.service_hosts[s] = "vision";
  FrameRecord& f = r.frames[7];
  f.capture = CaptureRecord{1000000, 1000100, -1, 0};
  f.surface = SurfaceRecord{};
  f.surface->input_utime = 1000300 + 250000;
  f.surface->publish_utime = 1000600 + 250000;
  f.fiducial = FiducialRecord{};
  f.fiducial->input_utime = 1000700 + 250000;
  f.fiducial->publish_utime = 1000900 + 250000;
  f.command = CommandRecord{1000000, 1001000, 1001100, 1001200};
  return r;
}

TEST(ClockAlignment, TheOtherHostsStampsMoveByTheReferencesEstimate) {
  RunRecords r = twoHosts();
  r.clock_offsets[{"rig", "vision"}] = ClockOffsetRecord{250040, 80, 16};
  const ClockAlignment a = alignClocks(r);
  EXPECT_EQ(a.reference_host, "rig");
  ASSERT_EQ(a.shift_us.count("vision"), 1u);
  EXPECT_EQ(a.shift_us.at("vision"), -250040);
  EXPECT_EQ(a.error_bound_us.at("vision"), 80);
  EXPECT_EQ(a.shift_us.count("rig"), 0u);
  const FrameRecord& f = r.frames.at(7);
  EXPECT_EQ(f.surface->input_utime, 1000300 - 40);  // capture published at 1000100: 160 us later, not 250 ms
  EXPECT_EQ(f.fiducial->publish_utime, 1000900 - 40);
  // The rig's own stamps are untouched.
  EXPECT_EQ(f.capture->publish_utime, 1000100);
  EXPECT_EQ(f.command->input_utime, 1001000);
  EXPECT_EQ(f.command->forward_utime, 1001200);
  EXPECT_EQ(f.command->exposure_utime, 1000000);
}

TEST(ClockAlignment, TheOtherHostsOwnEstimateIsNegated) {
  RunRecords r = twoHosts();
  r.clock_offsets[{"vision", "rig"}] = ClockOffsetRecord{-250000, 100, 16};  // the rig is 250 ms behind vision
  const ClockAlignment a = alignClocks(r);
  EXPECT_EQ(a.shift_us.at("vision"), -250000);
  EXPECT_EQ(r.frames.at(7).surface->input_utime, 1000300);
}

TEST(ClockAlignment, WithoutAnEstimateNothingMovesAndTheHostIsListed) {
  RunRecords r = twoHosts();
  const ClockAlignment a = alignClocks(r);
  EXPECT_TRUE(a.shift_us.empty());
  EXPECT_EQ(a.unknown_hosts, std::vector<std::string>{"vision"});
  EXPECT_EQ(r.frames.at(7).surface->input_utime, 1000300 + 250000);
  RunRecords one;  // no supervisor status at all (a log without it): no reference
  one.frames[1].surface = SurfaceRecord{};
  one.frames[1].surface->input_utime = 5;
  EXPECT_EQ(alignClocks(one).reference_host, "");
  EXPECT_EQ(one.frames.at(1).surface->input_utime, 5);
}

}  // namespace
}  // namespace stickies::analyze
