// Capture's predicted shown states (device/shown_prediction.h): what the
// device shows at a slot it has not reported yet, from the projector's
// forward log and the lock-step rules, and the check against the report.
#include <gtest/gtest.h>

#include <algorithm>

#include "device/exposure_map.h"
#include "device/shown_prediction.h"

namespace stickies::device {
namespace {

constexpr int kPer = 6;  // binary frames per slot

Quad quadAt(double x0) { return {Vec2(x0, 0), Vec2(x0 + 10, 0), Vec2(x0 + 10, 10), Vec2(x0, 10)}; }

ShownEntry track(int64_t seq, int64_t first_slot, int64_t start_slot) {
  ShownEntry e;
  e.mode = BoardMode::kTrack;
  e.cmd_seq = seq;
  e.first_binary_frame = first_slot * kPer;
  e.sequence_start_binary_frame = start_slot * kPer;
  e.fiducial = quadAt(static_cast<double>(seq));
  return e;
}

/// The lock-step device's reports up to slot `to`: TRACK from slot 2 (seq 0),
/// loop command s (TRACK, fiducial at x = s) shown from slot s + 2, minus the
/// seqs in `skip` (a device that did not apply them: the previous one stays).
ShownHistory reported(int64_t to, std::initializer_list<int64_t> skip = {}) {
  ShownHistory h;
  for (int64_t s = 0; s + 2 <= to; ++s) {
    if (std::find(skip.begin(), skip.end(), s) != skip.end()) continue;
    h.entries.push_back(track(s, s + 2, 2));
  }
  h.known_to = to * kPer + 1;
  return h;
}

ForwardedCommand loopTrack(int64_t index, int64_t seq) {
  ForwardedCommand f;
  f.index = index;
  f.seq = seq;
  f.mode = BoardMode::kTrack;
  f.fiducial = quadAt(static_cast<double>(seq));
  return f;
}

/// Loop TRACK commands 0..last, index = seq + 1.
ShownPredictor predictorWithCommands(int64_t last, PredictionConfig c = {}) {
  ShownPredictor p(c);
  for (int64_t s = 0; s <= last; ++s) p.onForwarded(loopTrack(s + 1, s));
  return p;
}

TEST(ShownPrediction, APredictionIsPublishedAndTheReportConfirmsIt) {
  ShownPredictor p = predictorWithCommands(20);
  const ShownHistory h = reported(19);  // slots <= 19 reported (known_to = 19 * 6 + 1)
  // Slot 20: command 18 (20 - 2) is in effect; 19 and 20 are not yet.
  const Prediction x = p.predict(h, 20);
  ASSERT_TRUE(x.certain) << toString(x.wait);
  EXPECT_EQ(x.entry.cmd_seq, 18);
  EXPECT_EQ(x.entry.mode, BoardMode::kTrack);
  EXPECT_EQ(x.entry.fiducial[0].x(), 18) << "the command's own corners";
  EXPECT_EQ(x.pattern, FramePattern::kF) << "TRACK: F on even slots of the counter";
  EXPECT_EQ(p.predict(h, 21).pattern, FramePattern::kNotF);
  EXPECT_EQ(p.predict(h, 21).entry.cmd_seq, 19);
  p.onPublished(x);
  EXPECT_EQ(p.unchecked(), 1u);
  EXPECT_EQ(p.check(h)[0], 0) << "slot 20 not reported yet";
  const std::array<int64_t, 3> n = p.check(reported(22));
  EXPECT_EQ(n[static_cast<size_t>(CheckOutcome::kConfirmed)], 1);
  EXPECT_EQ(p.confirmed(), 1);
  EXPECT_EQ(p.contradicted(), 0);
  EXPECT_EQ(p.unchecked(), 0u);
  // What the report maps agrees with what was predicted, pattern and all.
  const MapResult m = mapExposure(reported(22), Exposure{20, std::nullopt}, ExposureMapConfig{});
  EXPECT_EQ(m.entry.cmd_seq, x.entry.cmd_seq);
  EXPECT_EQ(m.pattern, x.pattern);
}

TEST(ShownPrediction, ADroppedCommandContradictsAndPredictionsStopForAWhile) {
  PredictionConfig c;
  c.fallback_slots = 10;
  ShownPredictor p = predictorWithCommands(40, c);
  const Prediction x = p.predict(reported(19), 20);
  ASSERT_TRUE(x.certain);
  p.onPublished(x);
  // The device never applied command 18: slot 20 still showed 17.
  const ShownHistory h = reported(21, {18});
  const std::array<int64_t, 3> n = p.check(h);
  EXPECT_EQ(n[static_cast<size_t>(CheckOutcome::kContradicted)], 1);
  EXPECT_EQ(p.contradicted(), 1);
  // Reports only until they are 10 slots past the contradiction.
  EXPECT_EQ(p.predict(h, 22).wait, WaitReason::kFallback);
  EXPECT_EQ(p.predict(reported(29), 30).wait, WaitReason::kFallback);
  const Prediction later = p.predict(reported(31), 32);
  EXPECT_TRUE(later.certain) << toString(later.wait);
}

TEST(ShownPrediction, ALateCommandContradicts) {
  ShownPredictor p = predictorWithCommands(30);
  const Prediction x = p.predict(reported(19), 20);
  ASSERT_TRUE(x.certain);
  p.onPublished(x);
  // Command 18 took effect one slot late (at 21, not 20).
  ShownHistory h = reported(18);
  h.entries.push_back(track(17, 19, 2));
  h.entries.push_back(track(18, 21, 2));
  h.known_to = 22 * kPer + 1;
  p.check(h);
  EXPECT_EQ(p.contradicted(), 1);
  EXPECT_EQ(p.confirmed(), 0);
}

TEST(ShownPrediction, ABoardThatLostAStatusCannotConfirmItAndStopsPredictions) {
  ShownPredictor p = predictorWithCommands(30);
  const Prediction x = p.predict(reported(19), 20);
  ASSERT_TRUE(x.certain);
  p.onPublished(x);
  // The board's statuses of slots 19..23 were lost: capture's merged history
  // holds an unreported stretch there (mergeShown), then new reports.
  ShownHistory h = reported(19);
  ShownEntry u;
  u.first_binary_frame = 19 * kPer + 1;
  u.unreported = true;
  h.entries.push_back(u);
  h.entries.push_back(track(22, 24, 2));
  h.known_to = 25 * kPer + 1;
  p.check(h);
  EXPECT_EQ(p.unconfirmable(), 1);
  EXPECT_EQ(p.confirmed(), 0);
  EXPECT_EQ(p.predict(h, 26).wait, WaitReason::kFallback);
  // The newest reported stretch itself unreported: never predicted from.
  ShownPredictor q = predictorWithCommands(30);
  ShownHistory lost = reported(19);
  lost.entries.push_back(u);
  EXPECT_EQ(q.predict(lost, 20).wait, WaitReason::kReportsLost);
}

TEST(ShownPrediction, ACommandSentTooCloseToTheExposureWaitsForTheReport) {
  // Slot 20 needs every loop command up to 18; the log has only up to 17.
  ShownPredictor p = predictorWithCommands(17);
  EXPECT_EQ(p.predict(reported(19), 20).wait, WaitReason::kCommandNotSeen);
  // Slot 19 is certain with it (command 17 in effect).
  EXPECT_TRUE(p.predict(reported(18), 19).certain);
  // One of the projector's own commands after the reported state: when the
  // device renders it is not known, so nothing after it is predicted.
  ShownPredictor own = predictorWithCommands(17);
  ForwardedCommand init;
  init.index = 19;
  init.seq = kLocalSeq;
  init.mode = BoardMode::kInit;
  own.onForwarded(init);
  own.onForwarded(loopTrack(20, 18));
  EXPECT_EQ(own.predict(reported(19), 20).wait, WaitReason::kLocalCommand);
  // ... unless a loop command before it is not in effect yet (in order: nor is it).
  EXPECT_TRUE(own.predict(reported(17), 18).certain) << "command 17 is not in effect at 18: neither is the INIT";
}

TEST(ShownPrediction, HoldsChangeNothingAndTheBaseMustBeInTheLog) {
  ShownPredictor p = predictorWithCommands(15);
  for (int64_t s = 16; s <= 20; ++s) {
    ForwardedCommand h = loopTrack(s + 1, s);
    h.mode = BoardMode::kHold;
    p.onForwarded(h);
  }
  const Prediction x = p.predict(reported(19, {16, 17}), 21);
  ASSERT_TRUE(x.certain) << toString(x.wait);
  EXPECT_EQ(x.entry.cmd_seq, 15) << "the HOLDs keep command 15 up";
  EXPECT_EQ(x.pattern, FramePattern::kNotF);
  // A reported state whose command the log no longer has: wait.
  ShownPredictor late;
  late.onForwarded(loopTrack(30, 29));
  late.onForwarded(loopTrack(31, 30));
  EXPECT_EQ(late.predict(reported(19), 20).wait, WaitReason::kBaseNotForwarded);
}

TEST(ShownPrediction, ALostPublicationIsAGapInTheLog) {
  ShownPredictor p;
  for (int64_t s = 0; s <= 16; ++s) p.onForwarded(loopTrack(s + 1, s));
  p.onForwarded(loopTrack(20, 19));  // indices 18, 19 (commands 17, 18) never arrived
  EXPECT_EQ(p.predict(reported(18), 19).wait, WaitReason::kLogGap);
  // Once the reports have moved past the gap the log serves again.
  p.onForwarded(loopTrack(21, 20));
  p.onForwarded(loopTrack(22, 21));
  EXPECT_TRUE(p.predict(reported(21), 22).certain) << "base 19, after the gap";
  // A loop command out of seq order (reordered on the way) counts as a gap.
  ShownPredictor r = predictorWithCommands(18);
  r.onForwarded(loopTrack(20, 17));
  EXPECT_EQ(r.predict(reported(19), 20).wait, WaitReason::kLogGap);
}

TEST(ShownPrediction, NeverFarBeyondTheLastReport) {
  ShownPredictor p = predictorWithCommands(60);
  EXPECT_TRUE(p.predict(reported(19), 22).certain);
  EXPECT_TRUE(p.predict(reported(19), 23).certain);
  EXPECT_EQ(p.predict(reported(19), 24).wait, WaitReason::kBeyondHorizon)
      << "a device that stopped reporting is not predicted for long";
  EXPECT_EQ(p.predict(ShownHistory{}, 3).wait, WaitReason::kNoReport);
}

TEST(ShownPrediction, AModeChangeStartsItsSequenceAsTheBoardDoes) {
  // INIT reported from slot 4 (the projector's own command, in the log once),
  // then the loop's first TRACK, command 9, shown from slot 11.
  ShownHistory h;
  ShownEntry init;
  init.mode = BoardMode::kInit;
  init.cmd_seq = kLocalSeq;
  init.first_binary_frame = 4 * kPer;
  init.sequence_start_binary_frame = 4 * kPer;
  h.entries.push_back(init);
  h.known_to = 9 * kPer + 1;
  ShownPredictor p;
  ForwardedCommand own;
  own.index = 1;
  own.seq = kLocalSeq;
  own.mode = BoardMode::kInit;
  p.onForwarded(own);
  for (int64_t s = 2; s <= 8; ++s) {
    ForwardedCommand hold = loopTrack(s, s);
    hold.mode = BoardMode::kHold;
    p.onForwarded(hold);
  }
  p.onForwarded(loopTrack(9, 9));
  const Prediction still = p.predict(h, 10);
  ASSERT_TRUE(still.certain) << toString(still.wait);
  EXPECT_EQ(still.entry.mode, BoardMode::kInit);
  EXPECT_EQ(still.pattern, FramePattern::kAruco) << "slot 10: the INIT cycle from slot 4";
  const Prediction x = p.predict(h, 11);
  ASSERT_TRUE(x.certain) << toString(x.wait);
  EXPECT_EQ(x.entry.mode, BoardMode::kTrack);
  EXPECT_EQ(x.entry.first_binary_frame, 11 * kPer);
  EXPECT_EQ(x.entry.sequence_start_binary_frame, 10 * kPer) << "TRACK starts on an even slot";
  EXPECT_EQ(x.pattern, FramePattern::kNotF);
}

TEST(ShownPrediction, ThePredictedSlotFollowsAWrappingFrameCounter) {
  // GigE Vision frame ids wrap 65535 -> 1: the slot from the id stays
  // anchored to the device's 64-bit counter, so predictions go on across it.
  constexpr int64_t kBase = 65530;  // slot of frame id 65531 (offset 0: id 1 = slot 0)
  ShownPredictor p;
  int64_t index = 1;
  for (int64_t s = kBase - 10; s <= kBase + 10; ++s) p.onForwarded(loopTrack(index++, s));
  ShownHistory h;
  h.entries.push_back(track(kBase - 10, kBase - 8, kBase - 8));
  for (int64_t s = kBase - 9; s + 2 <= kBase + 4; ++s) h.entries.push_back(track(s, s + 2, kBase - 8));
  h.known_to = (kBase + 4) * kPer + 1;
  const ExposureMapConfig mc;
  for (int64_t slot = kBase + 4; slot <= kBase + 6; ++slot) {
    const uint64_t id = static_cast<uint64_t>(slot % 65535) + 1;
    const std::optional<int64_t> k = slotFromFrameId(id, 0, h, mc);
    ASSERT_TRUE(k) << id;
    EXPECT_EQ(*k, slot) << "frame id " << id;
    const Prediction x = p.predict(h, *k);
    ASSERT_TRUE(x.certain) << toString(x.wait);
    EXPECT_EQ(x.entry.cmd_seq, slot - 2);
  }
  EXPECT_EQ(slotFromFrameId(1, 0, h, mc).value_or(-1), 65535) << "id 1 after the wrap";
}

TEST(ShownPrediction, AMissedTriggerIsUnknownBeforeAnyPrediction) {
  // slot_from both: the counter says slot 20, the time stamp slot 21 (a
  // trigger the camera missed): the mapping refuses it before prediction.
  ShownHistory h = reported(19);
  h.known_to_utime = 1000000;                              // binary frame 19 * 6 shown then
  const int64_t t21 = 1000000 + (21 * kPer - 19 * kPer) * 1000000 / 2400;
  const MapResult m = mapExposure(h, Exposure{20, t21}, ExposureMapConfig{});
  EXPECT_EQ(m.status, MapStatus::kUnknown);
  EXPECT_EQ(m.reason, UnknownReason::kCounterClockMismatch);
  // With the counter alone the slot is the counter's, as for a report; the
  // prediction of that slot is then what the report would have said.
  ShownPredictor p = predictorWithCommands(20);
  const Prediction x = p.predict(h, 20);
  ASSERT_TRUE(x.certain);
  p.onPublished(x);
  p.check(reported(22));
  EXPECT_EQ(p.confirmed(), 1);
}

}  // namespace
}  // namespace stickies::device
