// A person's start / stop / restart of a service (common/supervision/user_request.h)
// in every state the supervisor can have it in.
#include <gtest/gtest.h>

#include "supervision/user_request.h"

namespace stickies::supervision {
namespace {

using Kind = UserDecision::Kind;
constexpr ChildState kAll[] = {ChildState::kStopped, ChildState::kStarting, ChildState::kRunning,
                               ChildState::kStopping, ChildState::kBackoff, ChildState::kExited};

ServiceSpec service(bool main = false) {
  ServiceSpec s;
  s.name = "capture";
  s.main = main;
  return s;
}

TEST(UserRequest, StopStopsWhatLivesAndCancelsAPendingRestart) {
  for (ChildState s : kAll) {
    const Kind k = decideUserRequest(service(), s, UserAction::kStop).kind;
    if (s == ChildState::kStopped || s == ChildState::kExited) EXPECT_EQ(k, Kind::kNothing) << toString(s);
    else EXPECT_EQ(k, Kind::kStop) << toString(s);
  }
}

TEST(UserRequest, StartStartsOnlyWhatIsDown) {
  for (ChildState s : kAll) {
    const UserDecision d = decideUserRequest(service(), s, UserAction::kStart);
    if (s == ChildState::kStopped || s == ChildState::kExited) EXPECT_EQ(d.kind, Kind::kStartNow) << toString(s);
    else EXPECT_EQ(d.kind, Kind::kNothing) << toString(s);
  }
  EXPECT_EQ(decideUserRequest(service(), ChildState::kRunning, UserAction::kStart).why, "capture is already RUNNING");
}

TEST(UserRequest, RestartStopsThenStartsOrStartsAtOnce) {
  for (ChildState s : kAll) {
    const Kind k = decideUserRequest(service(), s, UserAction::kRestart).kind;
    const bool live = s == ChildState::kStarting || s == ChildState::kRunning || s == ChildState::kStopping;
    EXPECT_EQ(k, live ? Kind::kStopThenStart : Kind::kStartNow) << toString(s);
  }
}

TEST(UserRequest, TheMainServiceIsRefused) {
  for (UserAction a : {UserAction::kStart, UserAction::kStop, UserAction::kRestart}) {
    const UserDecision d = decideUserRequest(service(true), ChildState::kRunning, a);
    EXPECT_EQ(d.kind, Kind::kNothing);
    EXPECT_NE(d.why.find("main service"), std::string::npos);
  }
}

}  // namespace
}  // namespace stickies::supervision
