#include "supervision/user_request.h"

namespace stickies::supervision {

const char* toString(UserAction a) {
  switch (a) {
    case UserAction::kStart: return "start";
    case UserAction::kStop: return "stop";
    case UserAction::kRestart: return "restart";
  }
  return "?";
}

UserDecision decideUserRequest(const ServiceSpec& service, ChildState state, UserAction action) {
  using Kind = UserDecision::Kind;
  if (service.main) return {Kind::kNothing, service.name + " is the main service: it ends the run (stop the supervisor instead)"};
  const bool live = state == ChildState::kStarting || state == ChildState::kRunning || state == ChildState::kStopping;
  const bool down = state == ChildState::kStopped || state == ChildState::kExited;
  switch (action) {
    case UserAction::kStop:
      if (live) return {Kind::kStop, "stopping " + service.name};
      if (state == ChildState::kBackoff) return {Kind::kStop, service.name + "'s pending restart cancelled"};
      return {Kind::kNothing, service.name + " is already stopped"};
    case UserAction::kStart:
      if (down) return {Kind::kStartNow, "starting " + service.name};
      return {Kind::kNothing, service.name + " is already " + toString(state)};
    case UserAction::kRestart:
      if (live) return {Kind::kStopThenStart, "restarting " + service.name};
      return {Kind::kStartNow, "starting " + service.name + " (it was " + toString(state) + ")"};
  }
  return {Kind::kNothing, "unknown action"};
}

}  // namespace stickies::supervision
