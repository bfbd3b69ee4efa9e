#pragma once
// What a person's start / stop / restart of one service does, given the
// state the supervisor has it in (like procman's sheriff commands):
//
//   stop     STARTING, RUNNING, STOPPING  -> SIGTERM, then STOPPED; it stays
//            BACKOFF                      -> STOPPED (the pending restart is cancelled)
//            STOPPED, EXITED              -> nothing (already stopped)
//   start    STOPPED, EXITED              -> started now
//            otherwise                    -> nothing (already there or on its way)
//   restart  STARTING, RUNNING, STOPPING  -> SIGTERM, then started again at once
//            STOPPED, EXITED, BACKOFF     -> started now
//
// The main service is refused: it ends the run (stop the supervisor
// instead). A stopped service is left alone by restarts, rest_for_one and
// liveness until someone starts it.
#include <string>

#include "supervision/restart_policy.h"
#include "supervision/supervisor_config.h"

namespace stickies::supervision {

enum class UserAction : int8_t { kStart = 1, kStop = 2, kRestart = 3 };  ///< supervisor_request_t::ACTION_*
const char* toString(UserAction a);

struct UserDecision {
  enum class Kind : uint8_t { kNothing, kStartNow, kStop, kStopThenStart };
  Kind kind = Kind::kNothing;
  std::string why;  ///< for the log: what is done, or why nothing is
};

UserDecision decideUserRequest(const ServiceSpec& service, ChildState state, UserAction action);

}  // namespace stickies::supervision
