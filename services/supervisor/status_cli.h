#pragma once
// The supervisor's two one-shot commands, for a person at a terminal:
//   stickies-supervisor --status   listen on STICKIES_SUPERVISOR, print each supervisor's table
//   stickies-supervisor --reinit   one MODE_INIT request to the owner of re-initialisation
#include <string>

namespace stickies::supervisor {

/// 0 when a supervisor was heard within `listen_s`, 1 otherwise.
int printStatus(const std::string& url, const std::string& channel, double listen_s);
/// 0 when the request was published.
int requestReinit(const std::string& url, const std::string& channel);

}  // namespace stickies::supervisor
