#pragma once
// The supervisor's two one-shot commands, for a person at a terminal:
//   stickies-supervisor --status   listen on STICKIES_SUPERVISOR, print each supervisor's table
//   stickies-supervisor --reinit   one MODE_INIT request to the owner of re-initialisation
//   stickies-supervisor --stop / --start / --restart NAME   one service of a running loop
#include <cstdint>
#include <string>

namespace stickies::supervisor {

/// 0 when a supervisor was heard within `listen_s`, 1 otherwise.
int printStatus(const std::string& url, const std::string& channel, double listen_s);
/// 0 when the request was published.
int requestReinit(const std::string& url, const std::string& channel);
/// Sends `action` (supervisor_request_t::ACTION_*) for `service` to the
/// supervisor that runs it (`host`: "" = whichever) and waits up to
/// `wait_s` for its status to show the result. 0 when it did; 1 when no
/// supervisor runs `service`, it refused, or nothing changed in time.
int requestService(const std::string& url, const std::string& status_channel, const std::string& request_channel,
                   const std::string& host, const std::string& service, int8_t action, double wait_s);

}  // namespace stickies::supervisor
